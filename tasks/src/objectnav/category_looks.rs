//! How each goal category looks: its parts built from primitives in the instance's local frame
//! (standing on z = 0, facing +x), scaled by the instance's size factor `s`, with colours varied
//! per instance from the category's stream.

use std::f32::consts::FRAC_PI_2;

use glam::{Quat, Vec3};
use rand::Rng;
use spp_benchmark::StreamRng;

use super::parts::Part;
use crate::sim::render::{Material, Pattern};

/// AlarmClock's parts.
pub(super) fn alarm_clock(rng: &mut StreamRng, s: f32) -> Vec<Part> {
    let body = vary(rng, [0.75, 0.12, 0.12]);
    vec![
        Part::cuboid(Vec3::new(0.0, 0.0, 0.05 * s), Vec3::new(0.03, 0.06, 0.05) * s, plain(body)),
        Part::cylinder(
            Vec3::new(0.031 * s, 0.0, 0.05 * s),
            0.04 * s,
            0.004,
            plain([0.95, 0.95, 0.9]),
        )
        .rotated(Quat::from_rotation_y(FRAC_PI_2)),
        Part::sphere(Vec3::new(0.0, -0.035 * s, 0.105 * s), 0.018 * s, metal([0.8, 0.75, 0.5])),
        Part::sphere(Vec3::new(0.0, 0.035 * s, 0.105 * s), 0.018 * s, metal([0.8, 0.75, 0.5])),
    ]
}

/// Apple's parts.
pub(super) fn apple(rng: &mut StreamRng, s: f32) -> Vec<Part> {
    let r = 0.042 * s;
    vec![
        Part::sphere(Vec3::new(0.0, 0.0, r), r, plain(vary(rng, [0.8, 0.08, 0.06]))),
        Part::cylinder(
            Vec3::new(0.0, 0.0, 2.0 * r + 0.008),
            0.005,
            0.012,
            plain([0.35, 0.2, 0.08]),
        ),
    ]
}

/// BaseballBat's parts.
pub(super) fn baseball_bat(rng: &mut StreamRng, s: f32) -> Vec<Part> {
    let wood = Material {
        pattern_scale: 30.0,
        ..Material::patterned(vary(rng, [0.78, 0.6, 0.38]), Pattern::Wood)
    };
    vec![
        Part::cylinder(Vec3::new(0.05, 0.0, 0.032), 0.032, 0.33 * s, wood)
            .rotated(Quat::from_rotation_y(FRAC_PI_2)),
        Part::cylinder(Vec3::new(-0.33 * s, 0.0, 0.032), 0.016, 0.1, wood)
            .rotated(Quat::from_rotation_y(FRAC_PI_2)),
        Part::sphere(Vec3::new(-0.43 * s, 0.0, 0.032), 0.026, plain([0.15, 0.1, 0.08])),
    ]
}

/// Basketball's parts.
pub(super) fn basketball(rng: &mut StreamRng, s: f32) -> Vec<Part> {
    let r = 0.12 * s;
    let skin = Material {
        pattern_scale: 8.0,
        ..Material::patterned(vary(rng, [0.9, 0.42, 0.1]), Pattern::Stripes)
    };
    vec![Part::sphere(Vec3::new(0.0, 0.0, r), r, skin)]
}

/// Bowl's parts.
pub(super) fn bowl(rng: &mut StreamRng, s: f32) -> Vec<Part> {
    let (r, h) = (0.09 * s, 0.035 * s);
    vec![
        Part::cylinder(Vec3::new(0.0, 0.0, h), r, h, plain(vary(rng, [0.2, 0.35, 0.75]))),
        Part::cylinder(Vec3::new(0.0, 0.0, 0.9 * h), 0.6 * r, 0.6 * h, plain([0.1, 0.12, 0.2])),
        Part::cylinder(Vec3::new(0.0, 0.0, 2.0 * h), 0.82 * r, 0.003, plain([0.93, 0.9, 0.82])),
    ]
}

/// GarbageCan's parts.
pub(super) fn garbage_can(rng: &mut StreamRng, s: f32) -> Vec<Part> {
    let (r, h) = (0.16 * s, 0.2 * s);
    vec![
        Part::cylinder(Vec3::new(0.0, 0.0, h), r, h, metal(vary(rng, [0.55, 0.58, 0.6]))),
        Part::cylinder(
            Vec3::new(0.0, 0.0, 2.0 * h + 0.01),
            r + 0.008,
            0.012,
            plain([0.15, 0.15, 0.17]),
        ),
    ]
}

/// HousePlant's parts.
pub(super) fn house_plant(rng: &mut StreamRng, s: f32) -> Vec<Part> {
    let green = vary(rng, [0.15, 0.5, 0.15]);
    vec![
        Part::cylinder(Vec3::new(0.0, 0.0, 0.14 * s), 0.13 * s, 0.14 * s, plain([0.72, 0.36, 0.2])),
        Part::sphere(
            Vec3::new(0.0, 0.0, 0.48 * s),
            0.22 * s,
            Material::patterned(green, Pattern::Fabric),
        ),
        Part::sphere(Vec3::new(0.07, 0.08, 0.66 * s), 0.13 * s, plain(green)),
        Part::cylinder(Vec3::new(0.0, 0.0, 0.28 * s), 0.02, 0.06, plain([0.3, 0.2, 0.1])),
    ]
}

/// Laptop's parts.
pub(super) fn laptop(rng: &mut StreamRng, s: f32) -> Vec<Part> {
    let shell = vary(rng, [0.25, 0.26, 0.3]);
    let lid = Quat::from_rotation_y(-0.25);
    vec![
        Part::cuboid(
            Vec3::new(0.0, 0.0, 0.01),
            Vec3::new(0.12, 0.16, 0.01) * Vec3::new(s, s, 1.0),
            metal(shell),
        ),
        Part::cuboid(
            Vec3::new(-0.12 * s - 0.02, 0.0, 0.12),
            Vec3::new(0.008, 0.16 * s, 0.11),
            metal(shell),
        )
        .rotated(lid),
        Part::cuboid(
            Vec3::new(-0.12 * s - 0.011, 0.0, 0.12),
            Vec3::new(0.002, 0.145 * s, 0.095),
            plain([0.1, 0.2, 0.45]),
        )
        .rotated(lid),
    ]
}

/// Mug's parts.
pub(super) fn mug(rng: &mut StreamRng, s: f32) -> Vec<Part> {
    let c = vary(rng, [0.92, 0.9, 0.86]);
    vec![
        Part::cylinder(Vec3::new(0.0, 0.0, 0.05 * s), 0.04 * s, 0.05 * s, plain(c)),
        Part::cuboid(
            Vec3::new(0.0, 0.05 * s, 0.05 * s),
            Vec3::new(0.008, 0.012, 0.03 * s),
            plain(c),
        ),
        Part::cylinder(Vec3::new(0.0, 0.0, 0.1 * s), 0.034 * s, 0.002, plain([0.3, 0.18, 0.1])),
    ]
}

/// SprayBottle's parts.
pub(super) fn spray_bottle(rng: &mut StreamRng, s: f32) -> Vec<Part> {
    let c = vary(rng, [0.35, 0.7, 0.85]);
    vec![
        Part::cylinder(Vec3::new(0.0, 0.0, 0.09 * s), 0.035 * s, 0.09 * s, plain(c)),
        Part::cylinder(Vec3::new(0.0, 0.0, 0.2 * s), 0.013, 0.022, plain([0.95, 0.95, 0.95])),
        Part::cuboid(
            Vec3::new(0.012, 0.0, 0.235 * s),
            Vec3::new(0.035, 0.014, 0.016),
            plain([0.95, 0.95, 0.95]),
        ),
    ]
}

/// Television's parts.
pub(super) fn television(rng: &mut StreamRng, s: f32) -> Vec<Part> {
    let (w, h) = (0.48 * s, 0.29 * s);
    vec![
        Part::cuboid(
            Vec3::new(0.0, 0.0, 0.015),
            Vec3::new(0.09, 0.16, 0.015),
            plain([0.08, 0.08, 0.09]),
        ),
        Part::cuboid(
            Vec3::new(-0.01, 0.0, 0.07),
            Vec3::new(0.015, 0.03, 0.05),
            plain([0.08, 0.08, 0.09]),
        ),
        Part::cuboid(
            Vec3::new(-0.01, 0.0, 0.11 + h),
            Vec3::new(0.025, w, h),
            plain([0.05, 0.05, 0.06]),
        ),
        Part::cuboid(
            Vec3::new(0.016, 0.0, 0.11 + h),
            Vec3::new(0.002, w - 0.02, h - 0.02),
            plain(vary(rng, [0.12, 0.22, 0.4])),
        ),
    ]
}

/// Vase's parts.
pub(super) fn vase(rng: &mut StreamRng, s: f32) -> Vec<Part> {
    let c = vary(rng, [0.2, 0.55, 0.6]);
    let glaze = Material { pattern_scale: 40.0, ..Material::patterned(c, Pattern::Checker) };
    vec![
        Part::sphere(Vec3::new(0.0, 0.0, 0.075 * s), 0.075 * s, glaze),
        Part::cylinder(Vec3::new(0.0, 0.0, 0.16 * s), 0.035 * s, 0.06 * s, glaze),
        Part::cylinder(Vec3::new(0.0, 0.0, 0.225 * s), 0.05 * s, 0.01, plain(c)),
    ]
}

fn plain(c: [f32; 3]) -> Material {
    Material::plain(c)
}

fn metal(c: [f32; 3]) -> Material {
    Material::patterned(c, Pattern::Metal)
}

/// `c` with each channel moved by up to +-0.08 (instances of a category look alike).
pub(super) fn vary(rng: &mut StreamRng, c: [f32; 3]) -> [f32; 3] {
    c.map(|x| (x + rng.random_range(-0.08f32..0.08)).clamp(0.0, 1.0))
}
