//! Solid parts of a house (boxes, cylinders, spheres with a pose and a material) and the
//! axis-aligned boxes that collision, line-of-sight and the navigation grid test against.

use glam::{Mat4, Quat, Vec3};

use crate::sim::render::Material;
use crate::sim::Shape;

/// One solid primitive placed in the world (z up, metres).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Part {
    /// The primitive, centred on its origin (cylinders along local z).
    pub shape: Shape,
    /// Rigid placement.
    pub pose: Mat4,
    /// Surface.
    pub material: Material,
}

/// An axis-aligned box.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Aabb {
    /// Lower corner.
    pub min: Vec3,
    /// Upper corner.
    pub max: Vec3,
}

impl Aabb {
    /// The box of `half` extents around `centre`.
    pub fn around(centre: Vec3, half: Vec3) -> Self {
        Self { min: centre - half, max: centre + half }
    }

    /// The smallest box holding both.
    pub fn union(self, other: Aabb) -> Aabb {
        Aabb { min: self.min.min(other.min), max: self.max.max(other.max) }
    }

    /// Centre.
    pub fn centre(&self) -> Vec3 {
        (self.min + self.max) * 0.5
    }

    /// The point of the box nearest to `p`.
    pub fn closest_point(&self, p: Vec3) -> Vec3 {
        p.clamp(self.min, self.max)
    }

    /// Distance from `p` to the box (0 inside).
    pub fn distance(&self, p: Vec3) -> f32 {
        self.closest_point(p).distance(p)
    }

    /// Horizontal distance from (x, y) to the box's footprint (0 inside).
    pub fn floor_distance(&self, x: f32, y: f32) -> f32 {
        let dx = (self.min.x - x).max(x - self.max.x).max(0.0);
        let dy = (self.min.y - y).max(y - self.max.y).max(0.0);
        (dx * dx + dy * dy).sqrt()
    }

    /// Whether the segment from `a` to `b` passes through the box (slab test).
    pub fn hits_segment(&self, a: Vec3, b: Vec3) -> bool {
        let d = b - a;
        let (mut t0, mut t1) = (0.0f32, 1.0f32);
        for axis in 0..3 {
            let (o, v, lo, hi) = (a[axis], d[axis], self.min[axis], self.max[axis]);
            if v.abs() < 1e-9 {
                if o < lo || o > hi {
                    return false;
                }
                continue;
            }
            let (mut near, mut far) = ((lo - o) / v, (hi - o) / v);
            if near > far {
                std::mem::swap(&mut near, &mut far);
            }
            t0 = t0.max(near);
            t1 = t1.min(far);
            if t0 > t1 {
                return false;
            }
        }
        true
    }
}

impl Part {
    /// A box of `half` extents centred at `centre`, axis-aligned in the local frame.
    pub fn cuboid(centre: Vec3, half: Vec3, material: Material) -> Self {
        Self {
            shape: Shape::Box { half: half.to_array() },
            pose: Mat4::from_translation(centre),
            material,
        }
    }

    /// A standing cylinder (along z) of `radius` and `half_length`, centred at `centre`.
    pub fn cylinder(centre: Vec3, radius: f32, half_length: f32, material: Material) -> Self {
        Self {
            shape: Shape::Cylinder { radius, half_length },
            pose: Mat4::from_translation(centre),
            material,
        }
    }

    /// A sphere.
    pub fn sphere(centre: Vec3, radius: f32, material: Material) -> Self {
        Self { shape: Shape::Sphere { radius }, pose: Mat4::from_translation(centre), material }
    }

    /// The same part rotated by `rotation` about its own centre.
    pub fn rotated(mut self, rotation: Quat) -> Self {
        let (_, r, t) = self.pose.to_scale_rotation_translation();
        self.pose = Mat4::from_rotation_translation(rotation * r, t);
        self
    }

    /// The part moved into a frame: `frame * pose`.
    pub fn placed(mut self, frame: Mat4) -> Self {
        self.pose = frame * self.pose;
        self
    }

    /// The world-axis-aligned box around the part.
    pub fn aabb(&self) -> Aabb {
        let half = Vec3::from(self.shape.half_extents());
        let m = glam::Mat3::from_mat4(self.pose);
        let abs = glam::Mat3::from_cols(m.x_axis.abs(), m.y_axis.abs(), m.z_axis.abs());
        Aabb::around(self.pose.w_axis.truncate(), abs * half)
    }
}

/// The box around every part (`None` for none).
pub fn bounds(parts: &[Part]) -> Option<Aabb> {
    parts.iter().map(Part::aabb).reduce(Aabb::union)
}

/// A placement frame on the floor or a support: translation plus a yaw about z.
pub fn frame(position: Vec3, yaw: f32) -> Mat4 {
    Mat4::from_rotation_translation(Quat::from_rotation_z(yaw), position)
}
