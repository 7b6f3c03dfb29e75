//! Geometric queries on a physics world: contacts, sensors, rays, distances and
//! would-be overlaps (how a task tells a blocked move before making it).

use glam::Vec3;
use rapier3d::parry::query;
use rapier3d::prelude::*;

use super::physics::{BodyId, Physics};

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
        let s = &self.state;
        s.bodies[body].colliders().iter().map(|&c| &s.colliders[c]).filter(|c| !c.is_sensor()).any(
            |c| {
                let local = c.position_wrt_parent().copied().unwrap_or(Pose::IDENTITY);
                let world = pose * local;
                others.iter().flat_map(|&o| s.bodies[o].colliders()).any(|&oc| {
                    let oc = &s.colliders[oc];
                    !oc.is_sensor()
                        && query::intersection_test(&world, c.shape(), oc.position(), oc.shape())
                            .is_ok_and(|r| r.intersecting)
                })
            },
        )
    }

    /// The deepest penetration (m) of a solid shape of `a` into one of `b`: 0 when they are
    /// apart or only touch.
    pub fn penetration(&self, a: BodyId, b: BodyId) -> f32 {
        let s = &self.state;
        let solid = |body: BodyId| {
            s.bodies[body].colliders().iter().map(|&c| &s.colliders[c]).filter(|c| !c.is_sensor())
        };
        let mut deepest = 0.0f32;
        for ca in solid(a) {
            for cb in solid(b) {
                if let Ok(Some(c)) =
                    query::contact(ca.position(), ca.shape(), cb.position(), cb.shape(), 0.0)
                {
                    deepest = deepest.max(-c.dist);
                }
            }
        }
        deepest
    }

    /// The deepest penetration (m) the solid shapes of `body` would have, were the body at
    /// `pose`, into a solid shape of any of `others` at their current poses (0 when apart or
    /// only touching): unlike [`Physics::would_overlap`] it tells a resting contact from a
    /// push into the surface.
    pub fn penetration_at(&self, body: BodyId, pose: Pose, others: &[BodyId]) -> f32 {
        let s = &self.state;
        let mut deepest = 0.0f32;
        for c in s.bodies[body].colliders().iter().map(|&c| &s.colliders[c]) {
            if c.is_sensor() {
                continue;
            }
            let world = pose * c.position_wrt_parent().copied().unwrap_or(Pose::IDENTITY);
            for oc in others.iter().flat_map(|&o| s.bodies[o].colliders()).map(|&c| &s.colliders[c])
            {
                if oc.is_sensor() {
                    continue;
                }
                if let Ok(Some(k)) =
                    query::contact(&world, c.shape(), oc.position(), oc.shape(), 0.0)
                {
                    deepest = deepest.max(-k.dist);
                }
            }
        }
        deepest
    }

    /// The smallest distance between the solid shapes of `body`, were it at `pose`, and those
    /// of `others` at their current poses (0 when they touch or overlap).
    pub fn distance_at(&self, body: BodyId, pose: Pose, others: &[BodyId]) -> f32 {
        let s = &self.state;
        let mut best = f32::INFINITY;
        for c in s.bodies[body].colliders().iter().map(|&c| &s.colliders[c]) {
            if c.is_sensor() {
                continue;
            }
            let world = pose * c.position_wrt_parent().copied().unwrap_or(Pose::IDENTITY);
            for oc in others.iter().flat_map(|&o| s.bodies[o].colliders()).map(|&c| &s.colliders[c])
            {
                if oc.is_sensor() {
                    continue;
                }
                if let Ok(d) = query::distance(&world, c.shape(), oc.position(), oc.shape()) {
                    best = best.min(d.distance);
                }
            }
        }
        best
    }

    /// The normal (from `body` toward `other`) of the deepest contact `body` would have with
    /// `other`, were it at `pose`; `None` when they would not overlap. Its direction is where
    /// the contact would push `other`.
    pub fn push_normal(&self, body: BodyId, pose: Pose, other: BodyId) -> Option<Vec3> {
        let s = &self.state;
        let mut best: Option<(f32, Vec3)> = None;
        for c in s.bodies[body].colliders().iter().map(|&c| &s.colliders[c]) {
            if c.is_sensor() {
                continue;
            }
            let world = pose * c.position_wrt_parent().copied().unwrap_or(Pose::IDENTITY);
            for oc in s.bodies[other].colliders().iter().map(|&c| &s.colliders[c]) {
                if oc.is_sensor() {
                    continue;
                }
                if let Ok(Some(k)) =
                    query::contact(&world, c.shape(), oc.position(), oc.shape(), 0.0)
                {
                    if k.dist < 0.0 && best.is_none_or(|(d, _)| k.dist < d) {
                        best = Some((k.dist, k.normal1));
                    }
                }
            }
        }
        best.map(|(_, n)| n)
    }
}
