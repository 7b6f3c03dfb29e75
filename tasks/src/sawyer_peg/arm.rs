//! The Sawyer of Sawyer-Peg: end-effector position control with the gripper pointing down
//! (damped least squares on three points of the hand, so position and orientation are held),
//! and the two fingers.

use glam::Vec3;
use nalgebra::{Isometry3, Point3, SMatrix, SVector, Vector3};
use spp_benchmark::TaskError;

use super::layout::{FINGER_OPEN, HAND_START, TCP_IN_HAND};
use crate::sim::robot::{robot, RobotModel};

/// Arm joints (the first seven dofs); dofs 7 and 8 are the fingers.
pub const ARM_DOFS: usize = 7;
/// Every dof: arm and fingers.
pub const DOFS: usize = 9;
/// Largest tool-centre error a solved move may leave (1 mm), and of the orientation points.
const POSITION_TOLERANCE: f64 = 1e-3;
/// Iterations of a warm-started solve (a 1 cm move converges in 2 to 4).
const STEP_ITERATIONS: usize = 12;
/// Offset of the two orientation points from the tool centre.
const LEVER: f64 = 0.1;

/// The three hand points IK places: the tool centre, a point along the finger-closing axis
/// (hand x) and one up the hand (hand -y).
fn hand_points() -> [Point3<f64>; 3] {
    let [x, y, z] = TCP_IN_HAND;
    [Point3::new(x, y, z), Point3::new(x + LEVER, y, z), Point3::new(x, y - LEVER, z)]
}

/// Where the three hand points go for a tool centre at `tcp`: the fingers point down (-z)
/// and close along world y, so a peg lying along x fits between them.
fn point_targets(tcp: &Vector3<f64>) -> [Vector3<f64>; 3] {
    [*tcp, tcp + Vector3::new(0.0, LEVER, 0.0), tcp + Vector3::new(0.0, 0.0, LEVER)]
}

/// The Sawyer model and the link indices the task uses.
#[derive(Clone)]
pub struct Arm {
    /// The URDF model.
    pub model: RobotModel,
    /// The base pose in the world.
    pub base: Isometry3<f64>,
    /// Link index of the hand (flange).
    pub hand: usize,
    /// Link indices of the left and right finger.
    pub fingers: [usize; 2],
    /// Link index of the wrist camera frame.
    pub camera: usize,
    limits: Vec<(f64, f64)>,
    /// The configuration of every reset: the tool centre at [`HAND_START`], fingers open.
    pub start: [f64; DOFS],
}

fn other(e: impl std::fmt::Display) -> TaskError {
    TaskError::Other(format!("sawyer: {e}"))
}

impl Arm {
    /// Loads the Sawyer and solves the start configuration.
    pub fn sawyer() -> Result<Self, TaskError> {
        let model = robot("sawyer").map_err(other)?;
        if model.dofs.len() != DOFS {
            return Err(other(format!("expected {DOFS} dofs, the URDF has {}", model.dofs.len())));
        }
        for (i, n) in
            ["right_gripper_l_finger_joint", "right_gripper_r_finger_joint"].iter().enumerate()
        {
            if model.dof(n).map_err(other)? != ARM_DOFS + i {
                return Err(other(format!("`{n}` is not dof {}", ARM_DOFS + i)));
            }
        }
        let link = |n: &str| {
            let i = model.link(n).map_err(other)?;
            if model.links[i].collisions.is_empty() {
                return Err(other(format!("link `{n}` has no collision geometry")));
            }
            Ok(i)
        };
        let mut arm = Self {
            hand: link("right_hand")?,
            fingers: [link("right_l_finger")?, link("right_r_finger")?],
            camera: model.link("right_hand_camera").map_err(other)?,
            limits: model.dof_limits(),
            base: Isometry3::identity(),
            start: [0.0; DOFS],
            model,
        };
        // Elbow up, wrist down, flange turned so the fingers close along y.
        let seed = [0.0, 0.3, 0.0, -1.0, 0.0, -0.87, -std::f64::consts::FRAC_PI_2, 0.0, 0.0];
        let target = Vector3::new(f64::from(HAND_START[0]), f64::from(HAND_START[1]), 0.2);
        let mut q = seed;
        for _ in 0..20 {
            if let Some(s) = arm.solve(&q, &target, 50) {
                q = s;
                break;
            }
            q = arm.iterate(&q, &target, 50).0;
        }
        arm.solve(&q, &target, 50).ok_or_else(|| other("the start pose is unreachable"))?;
        q[ARM_DOFS] = FINGER_OPEN;
        q[ARM_DOFS + 1] = FINGER_OPEN;
        arm.start = q;
        Ok(arm)
    }

    /// Every link's world pose at `q`.
    pub fn poses(&self, q: &[f64; DOFS]) -> Vec<Isometry3<f64>> {
        self.model.link_poses(&self.base, q)
    }

    /// The tool centre for link poses `poses`.
    pub fn tcp(&self, poses: &[Isometry3<f64>]) -> Vec3 {
        let [x, y, z] = TCP_IN_HAND;
        let p = poses[self.hand] * Point3::new(x, y, z);
        Vec3::new(p.x as f32, p.y as f32, p.z as f32)
    }

    /// Damped least-squares iterations toward a tool centre at `tcp` (gripper down) from `q`;
    /// returns the configuration and its largest point error.
    fn iterate(&self, q: &[f64; DOFS], tcp: &Vector3<f64>, n: usize) -> ([f64; DOFS], f64) {
        let points = hand_points();
        let targets = point_targets(tcp);
        let mut q = *q;
        let mut err = f64::INFINITY;
        for _ in 0..=n {
            let poses = self.poses(&q);
            let hand = poses[self.hand];
            let mut e = SVector::<f64, 9>::zeros();
            let world: Vec<Vector3<f64>> = points.iter().map(|p| (hand * p).coords).collect();
            for (k, (w, t)) in world.iter().zip(&targets).enumerate() {
                e.fixed_rows_mut::<3>(3 * k).copy_from(&(t - w));
            }
            err = (0..3).map(|k| e.fixed_rows::<3>(3 * k).norm()).fold(0.0, f64::max);
            if err < POSITION_TOLERANCE * 0.2 {
                break;
            }
            let mut jac = SMatrix::<f64, 9, ARM_DOFS>::zeros();
            for (dof, &ji) in self.model.dofs.iter().take(ARM_DOFS).enumerate() {
                let j = &self.model.joints[ji];
                let frame = poses[j.parent] * j.origin;
                let axis = frame.rotation * j.axis.into_inner();
                for (k, w) in world.iter().enumerate() {
                    let col = axis.cross(&(w - frame.translation.vector));
                    jac.fixed_view_mut::<3, 1>(3 * k, dof).copy_from(&col);
                }
            }
            let lambda2 = (0.02 * err.min(0.1) / 0.1).powi(2) + 1e-6;
            let jtj =
                jac.transpose() * jac + SMatrix::<f64, ARM_DOFS, ARM_DOFS>::identity() * lambda2;
            let Some(chol) = jtj.cholesky() else { break };
            let dq = chol.solve(&(jac.transpose() * e));
            for i in 0..ARM_DOFS {
                let (lo, hi) = self.limits[i];
                q[i] = (q[i] + dq[i]).clamp(lo, hi);
            }
        }
        (q, err)
    }

    /// The arm configuration that puts the tool centre at `tcp` with the gripper down,
    /// warm-started from `q` (fingers kept); `None` when the pose is out of reach.
    pub fn solve(&self, q: &[f64; DOFS], tcp: &Vector3<f64>, n: usize) -> Option<[f64; DOFS]> {
        let (s, err) = self.iterate(q, tcp, n);
        (err <= POSITION_TOLERANCE).then_some(s)
    }

    /// The arm configuration for a move of the tool centre to `tcp` from `q`.
    pub fn step_to(&self, q: &[f64; DOFS], tcp: Vec3) -> Option<[f64; DOFS]> {
        let t = Vector3::new(f64::from(tcp.x), f64::from(tcp.y), f64::from(tcp.z));
        self.solve(q, &t, STEP_ITERATIONS)
    }
}
