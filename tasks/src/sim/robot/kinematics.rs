//! Forward kinematics, position Jacobians and inverse kinematics on a [`RobotModel`].
//!
//! IK for an end-effector position: exact in one least-squares step for chains of prismatic
//! joints (their forward kinematics is linear: Stretch), damped least squares with joint-limit
//! clamping and deterministic restarts otherwise (Sawyer).

use nalgebra::{DMatrix, DVector, Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use thiserror::Error;

use super::model::{JointKind, RobotModel};

/// Position tolerance IK aims for (0.1 mm).
pub const IK_TOLERANCE: f64 = 1e-4;

/// IK did not reach the target.
#[derive(Clone, Debug, PartialEq, Error)]
#[error("target unreachable: best configuration ends {distance:.4} m away")]
pub struct Unreachable {
    /// Remaining distance of the best configuration found.
    pub distance: f64,
    /// That configuration.
    pub best: Vec<f64>,
}

impl RobotModel {
    /// World poses of every link for configuration `q`, with the root at `base`.
    pub fn link_poses(&self, base: &Isometry3<f64>, q: &[f64]) -> Vec<Isometry3<f64>> {
        let mut poses = vec![*base; self.links.len()];
        let mut dof = 0;
        for j in &self.joints {
            let motion = match j.kind {
                JointKind::Fixed => Isometry3::identity(),
                JointKind::Revolute | JointKind::Continuous => {
                    dof += 1;
                    Isometry3::from_parts(
                        Translation3::identity(),
                        UnitQuaternion::from_axis_angle(&j.axis, q[dof - 1]),
                    )
                }
                JointKind::Prismatic => {
                    dof += 1;
                    Isometry3::from_parts(
                        Translation3::from(j.axis.into_inner() * q[dof - 1]),
                        UnitQuaternion::identity(),
                    )
                }
            };
            poses[j.child] = poses[j.parent] * j.origin * motion;
        }
        poses
    }

    /// Indices into `dofs` of the movable joints between the root and `link`.
    fn chain_dofs(&self, link: usize) -> Vec<usize> {
        let mut out = Vec::new();
        let mut l = link;
        while let Some(j) = self.joints.iter().position(|j| j.child == l) {
            if let Some(d) = self.dofs.iter().position(|&x| x == j) {
                out.push(d);
            }
            l = self.joints[j].parent;
        }
        out
    }

    /// World position of `point` (in `link`'s frame) and its 3 x dof Jacobian at `q`.
    pub fn position_jacobian(
        &self,
        base: &Isometry3<f64>,
        q: &[f64],
        link: usize,
        point: &Point3<f64>,
    ) -> (Vector3<f64>, DMatrix<f64>) {
        let poses = self.link_poses(base, q);
        let p = (poses[link] * point).coords;
        let mut jac = DMatrix::zeros(3, self.dofs.len());
        for d in self.chain_dofs(link) {
            let j = &self.joints[self.dofs[d]];
            let frame = poses[j.parent] * j.origin;
            let axis = frame.rotation * j.axis.into_inner();
            let col = match j.kind {
                JointKind::Prismatic => axis,
                _ => axis.cross(&(p - frame.translation.vector)),
            };
            jac.set_column(d, &col);
        }
        (p, jac)
    }

    fn clamp(&self, q: &mut [f64]) {
        for (v, (lo, hi)) in q.iter_mut().zip(self.dof_limits()) {
            *v = v.clamp(lo, hi);
        }
    }

    /// Joint positions that put `point` of `link` at `target`, starting from `q0`.
    pub fn inverse_kinematics(
        &self,
        base: &Isometry3<f64>,
        link: usize,
        point: &Point3<f64>,
        target: &Vector3<f64>,
        q0: &[f64],
    ) -> Result<Vec<f64>, Unreachable> {
        let chain = self.chain_dofs(link);
        let prismatic =
            chain.iter().all(|&d| self.joints[self.dofs[d]].kind == JointKind::Prismatic);
        let mut best = (f64::INFINITY, q0.to_vec());
        let starts = if prismatic { 1 } else { 8 };
        for start in 0..starts {
            let mut q = q0.to_vec();
            if start > 0 {
                // Deterministic restarts spread over the joint ranges.
                for (i, v) in q.iter_mut().enumerate() {
                    let (lo, hi) = self.dof_limits()[i];
                    let (lo, hi) = (lo.max(-std::f64::consts::PI), hi.min(std::f64::consts::PI));
                    let frac = ((start * 7 + i * 3) % 11) as f64 / 10.0;
                    *v = lo + (hi - lo) * frac;
                }
            }
            let iterations = if prismatic { 2 } else { 300 };
            for _ in 0..iterations {
                let (p, jac) = self.position_jacobian(base, &q, link, point);
                let err = target - p;
                let dist = err.norm();
                if dist < best.0 {
                    best = (dist, q.clone());
                }
                if dist < IK_TOLERANCE {
                    return Ok(q);
                }
                let lambda2 =
                    if prismatic { 0.0 } else { (0.05 * dist.min(0.2) / 0.2).powi(2) + 1e-6 };
                let jjt = &jac * jac.transpose() + DMatrix::identity(3, 3) * lambda2;
                let Some(inv) = jjt
                    .clone()
                    .try_inverse()
                    .or_else(|| (jjt + DMatrix::identity(3, 3) * 1e-6).try_inverse())
                else {
                    break;
                };
                let dq: DVector<f64> =
                    jac.transpose() * inv * DVector::from_column_slice(err.as_slice());
                let scale = if prismatic { 1.0 } else { (0.3 / dq.amax().max(1e-12)).min(1.0) };
                for (v, d) in q.iter_mut().zip(dq.iter()) {
                    *v += d * scale;
                }
                self.clamp(&mut q);
            }
        }
        let (p, _) = self.position_jacobian(base, &best.1, link, point);
        let distance = (target - p).norm();
        if distance < IK_TOLERANCE {
            Ok(best.1)
        } else {
            Err(Unreachable { distance, best: best.1 })
        }
    }
}
