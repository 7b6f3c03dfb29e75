//! Geometric queries on a physics world: contacts, sensors, rays, distances and
//! would-be overlaps (how a task tells a blocked move before making it).

use glam::Vec3;
use rapier3d::parry::query;
use rapier3d::prelude::*;

use super::physics::{BodyId, Physics};

/// How far (m) bounding boxes are loosened before the near-pair test: far above their rounding
/// error, so a pair whose shapes touch is never skipped.
const NEAR_MARGIN: f32 = 1e-3;

impl Physics {
    /// Bodies touching `body` with at least one active contact.
    pub fn touching(&self, body: BodyId) -> Vec<BodyId> {
        let s = &self.state;
        let mut out = Vec::new();
        for &c in s.bodies[body].colliders() {
            for pair in s.narrow_phase.contact_pairs_with(c) {
                if !pair.has_any_active_contact() {
                    continue;
                }
                let other = if pair.collider1 == c { pair.collider2 } else { pair.collider1 };
                if let Some(p) = s.colliders[other].parent() {
                    if !out.contains(&p) {
                        out.push(p);
                    }
                }
            }
        }
        out
    }

    /// Bodies overlapping the sensor shapes of `sensor`.
    pub fn in_sensor(&self, sensor: BodyId) -> Vec<BodyId> {
        let s = &self.state;
        let mut out = Vec::new();
        for &c in s.bodies[sensor].colliders() {
            for (c1, c2, intersecting) in s.narrow_phase.intersection_pairs_with(c) {
                let other = if c1 == c { c2 } else { c1 };
                if let (true, Some(p)) = (intersecting, s.colliders[other].parent()) {
                    if !out.contains(&p) {
                        out.push(p);
                    }
                }
            }
        }
        out
    }

    /// The first body hit by the ray from `origin` along `dir` within `max_dist` (solid shapes,
    /// sensors ignored), with the distance.
    pub fn cast_ray(&self, origin: Vec3, dir: Vec3, max_dist: f32) -> Option<(BodyId, f32)> {
        let s = &self.state;
        let dir = dir.normalize_or_zero();
        let pipeline = s.broad_phase.as_query_pipeline(
            s.narrow_phase.query_dispatcher(),
            &s.bodies,
            &s.colliders,
            QueryFilter::default().exclude_sensors(),
        );
        let (c, toi) = pipeline.cast_ray(&Ray::new(origin, dir), max_dist, true)?;
        Some((s.colliders[c].parent()?, toi))
    }

    /// The smallest distance between the solid shapes of bodies `a` and `b` (0 when they touch
    /// or overlap).
    pub fn distance_between(&self, a: BodyId, b: BodyId) -> f32 {
        let s = &self.state;
        let mut best = f32::INFINITY;
        for &ca in s.bodies[a].colliders() {
            let ca = &s.colliders[ca];
            if ca.is_sensor() {
                continue;
            }
            for &cb in s.bodies[b].colliders() {
                let cb = &s.colliders[cb];
                if cb.is_sensor() {
                    continue;
                }
                if let Ok(d) = query::distance(ca.position(), ca.shape(), cb.position(), cb.shape())
                {
                    best = best.min(d.distance);
                }
            }
        }
        best
    }

    /// Whether the solid shapes of `body`, were the body at `pose`, would overlap a solid shape
    /// of any of `others` at their current poses.
    pub fn would_overlap(&self, body: BodyId, pose: Pose, others: &[BodyId]) -> bool {
        self.near_pairs(body, pose, others).any(|(w, c, oc)| {
            query::intersection_test(&w, c.shape(), oc.position(), oc.shape())
                .is_ok_and(|r| r.intersecting)
        })
    }

    /// Every pair (solid shape of `body` placed as if the body were at `pose`, its world pose,
    /// solid collider of `others`): what the pose queries below test.
    fn solid_pairs<'a>(
        &'a self,
        body: BodyId,
        pose: Pose,
        others: &'a [BodyId],
    ) -> impl Iterator<Item = (Pose, &'a Collider, &'a Collider)> + 'a {
        let s = &self.state;
        let solid = move |b: BodyId| {
            s.bodies[b].colliders().iter().map(|&c| &s.colliders[c]).filter(|c| !c.is_sensor())
        };
        solid(body).flat_map(move |c| {
            let world = pose * c.position_wrt_parent().copied().unwrap_or(Pose::IDENTITY);
            others.iter().flat_map(move |&o| solid(o)).map(move |oc| (world, c, oc))
        })
    }

    /// The pairs of [`Physics::solid_pairs`] whose bounding boxes, loosened by
    /// [`NEAR_MARGIN`], meet: the only ones that can overlap or touch. The overlap and contact
    /// queries skip the others, which could only answer "apart" (the answers do not change).
    fn near_pairs<'a>(
        &'a self,
        body: BodyId,
        pose: Pose,
        others: &'a [BodyId],
    ) -> impl Iterator<Item = (Pose, &'a Collider, &'a Collider)> + 'a {
        self.solid_pairs(body, pose, others).filter(|(w, c, oc)| {
            let a = c.shape().compute_aabb(w).loosened(NEAR_MARGIN);
            a.intersects(&oc.compute_aabb().loosened(NEAR_MARGIN))
        })
    }

    /// The deepest penetration (m) of a solid shape of `a` into one of `b`: 0 when they are
    /// apart or only touch.
    pub fn penetration(&self, a: BodyId, b: BodyId) -> f32 {
        self.penetration_at(a, self.pose(a), &[b])
    }

    /// The deepest penetration (m) the solid shapes of `body` would have, were the body at
    /// `pose`, into a solid shape of any of `others` at their current poses (0 when apart or
    /// only touching): unlike [`Physics::would_overlap`] it tells a resting contact from a
    /// push into the surface.
    pub fn penetration_at(&self, body: BodyId, pose: Pose, others: &[BodyId]) -> f32 {
        self.near_pairs(body, pose, others)
            .filter_map(|(w, c, oc)| {
                query::contact(&w, c.shape(), oc.position(), oc.shape(), 0.0).ok().flatten()
            })
            .fold(0.0, |deepest, k| deepest.max(-k.dist))
    }

    /// The smallest distance between the solid shapes of `body`, were it at `pose`, and those
    /// of `others` at their current poses (0 when they touch or overlap).
    pub fn distance_at(&self, body: BodyId, pose: Pose, others: &[BodyId]) -> f32 {
        self.solid_pairs(body, pose, others)
            .filter_map(|(w, c, oc)| query::distance(&w, c.shape(), oc.position(), oc.shape()).ok())
            .fold(f32::INFINITY, |best, d| best.min(d.distance))
    }

    /// The normal (from `body` toward `other`) of the deepest contact `body` would have with
    /// `other`, were it at `pose`; `None` when they would not overlap. Its direction is where
    /// the contact would push `other`.
    pub fn push_normal(&self, body: BodyId, pose: Pose, other: BodyId) -> Option<Vec3> {
        self.near_pairs(body, pose, &[other])
            .filter_map(|(w, c, oc)| {
                query::contact(&w, c.shape(), oc.position(), oc.shape(), 0.0).ok().flatten()
            })
            .filter(|k| k.dist < 0.0)
            .min_by(|a, b| a.dist.total_cmp(&b.dist))
            .map(|k| k.normal1)
    }
}
