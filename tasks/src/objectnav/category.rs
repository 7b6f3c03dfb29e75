//! The 12 RoboTHOR goal categories: names, where they stand, and their look built from
//! primitives (each category a distinct shape; size and colour vary per instance).

use std::f32::consts::FRAC_PI_2;

use glam::{Quat, Vec3};
use rand::Rng;
use serde::{Deserialize, Serialize};
use spp_benchmark::StreamRng;

use super::parts::Part;
use crate::sim::render::{Material, Pattern};

/// A goal category (RoboTHOR ObjectNav's 12).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Category {
    /// An alarm clock (on furniture).
    AlarmClock,
    /// An apple (on furniture).
    Apple,
    /// A baseball bat (lying on the floor).
    BaseballBat,
    /// A basketball (on the floor).
    Basketball,
    /// A bowl (on furniture).
    Bowl,
    /// A garbage can (on the floor).
    GarbageCan,
    /// A house plant in a pot (on the floor).
    HousePlant,
    /// A laptop (on furniture).
    Laptop,
    /// A mug (on furniture).
    Mug,
    /// A spray bottle (on furniture).
    SprayBottle,
    /// A television (on a TV stand or a table).
    Television,
    /// A vase (on furniture).
    Vase,
}

/// Where instances of a category stand.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Support {
    /// On the floor, against a wall (an obstacle to the robot).
    Floor,
    /// On a furniture surface (table, counter, shelf board, nightstand, TV stand).
    Surface,
}

/// Number of categories.
pub const CATEGORY_COUNT: usize = 12;

impl Category {
    /// Every category, in index order (the goal index is the position here).
    pub const ALL: [Category; CATEGORY_COUNT] = [
        Category::AlarmClock,
        Category::Apple,
        Category::BaseballBat,
        Category::Basketball,
        Category::Bowl,
        Category::GarbageCan,
        Category::HousePlant,
        Category::Laptop,
        Category::Mug,
        Category::SprayBottle,
        Category::Television,
        Category::Vase,
    ];

    /// Index in [`Category::ALL`].
    pub fn index(self) -> usize {
        self as usize
    }

    /// The category at `index`.
    pub fn from_index(index: usize) -> Option<Category> {
        Category::ALL.get(index).copied()
    }

    /// The prompt word(s): `alarm clock`, `garbage can`...
    pub fn name(self) -> &'static str {
        match self {
            Category::AlarmClock => "alarm clock",
            Category::Apple => "apple",
            Category::BaseballBat => "baseball bat",
            Category::Basketball => "basketball",
            Category::Bowl => "bowl",
            Category::GarbageCan => "garbage can",
            Category::HousePlant => "house plant",
            Category::Laptop => "laptop",
            Category::Mug => "mug",
            Category::SprayBottle => "spray bottle",
            Category::Television => "television",
            Category::Vase => "vase",
        }
    }

    /// Where its instances stand.
    pub fn support(self) -> Support {
        match self {
            Category::BaseballBat
            | Category::Basketball
            | Category::GarbageCan
            | Category::HousePlant => Support::Floor,
            _ => Support::Surface,
        }
    }

    /// Footprint half extents (x, y) of the instance's local frame, for placement.
    pub fn footprint(self) -> [f32; 2] {
        match self {
            Category::AlarmClock => [0.04, 0.07],
            Category::Apple => [0.045, 0.045],
            Category::BaseballBat => [0.45, 0.04],
            Category::Basketball => [0.12, 0.12],
            Category::Bowl => [0.1, 0.1],
            Category::GarbageCan => [0.17, 0.17],
            Category::HousePlant => [0.26, 0.26],
            Category::Laptop => [0.13, 0.17],
            Category::Mug => [0.06, 0.05],
            Category::SprayBottle => [0.04, 0.04],
            Category::Television => [0.1, 0.5],
            Category::Vase => [0.08, 0.08],
        }
    }

    /// The instance's parts in its local frame: standing on z = 0, facing +x.
    pub fn build(self, rng: &mut StreamRng) -> Vec<Part> {
        let s = rng.random_range(0.9f32..1.1);
        let v = |rng: &mut StreamRng, c: [f32; 3]| vary(rng, c);
        match self {
            Category::AlarmClock => {
                let body = v(rng, [0.75, 0.12, 0.12]);
                vec![
                    Part::cuboid(
                        Vec3::new(0.0, 0.0, 0.05 * s),
                        Vec3::new(0.03, 0.06, 0.05) * s,
                        plain(body),
                    ),
                    Part::cylinder(
                        Vec3::new(0.031 * s, 0.0, 0.05 * s),
                        0.04 * s,
                        0.004,
                        plain([0.95, 0.95, 0.9]),
                    )
                    .rotated(Quat::from_rotation_y(FRAC_PI_2)),
                    Part::sphere(
                        Vec3::new(0.0, -0.035 * s, 0.105 * s),
                        0.018 * s,
                        metal([0.8, 0.75, 0.5]),
                    ),
                    Part::sphere(
                        Vec3::new(0.0, 0.035 * s, 0.105 * s),
                        0.018 * s,
                        metal([0.8, 0.75, 0.5]),
                    ),
                ]
            }
            Category::Apple => {
                let r = 0.042 * s;
                vec![
                    Part::sphere(Vec3::new(0.0, 0.0, r), r, plain(v(rng, [0.8, 0.08, 0.06]))),
                    Part::cylinder(
                        Vec3::new(0.0, 0.0, 2.0 * r + 0.008),
                        0.005,
                        0.012,
                        plain([0.35, 0.2, 0.08]),
                    ),
                ]
            }
            Category::BaseballBat => {
                let wood = Material {
                    pattern_scale: 30.0,
                    ..Material::patterned(v(rng, [0.78, 0.6, 0.38]), Pattern::Wood)
                };
                vec![
                    Part::cylinder(Vec3::new(0.05, 0.0, 0.032), 0.032, 0.33 * s, wood)
                        .rotated(Quat::from_rotation_y(FRAC_PI_2)),
                    Part::cylinder(Vec3::new(-0.33 * s, 0.0, 0.032), 0.016, 0.1, wood)
                        .rotated(Quat::from_rotation_y(FRAC_PI_2)),
                    Part::sphere(Vec3::new(-0.43 * s, 0.0, 0.032), 0.026, plain([0.15, 0.1, 0.08])),
                ]
            }
            Category::Basketball => {
                let r = 0.12 * s;
                let skin = Material {
                    pattern_scale: 8.0,
                    ..Material::patterned(v(rng, [0.9, 0.42, 0.1]), Pattern::Stripes)
                };
                vec![Part::sphere(Vec3::new(0.0, 0.0, r), r, skin)]
            }
            Category::Bowl => {
                let (r, h) = (0.09 * s, 0.035 * s);
                vec![
                    Part::cylinder(Vec3::new(0.0, 0.0, h), r, h, plain(v(rng, [0.2, 0.35, 0.75]))),
                    Part::cylinder(
                        Vec3::new(0.0, 0.0, 0.9 * h),
                        0.6 * r,
                        0.6 * h,
                        plain([0.1, 0.12, 0.2]),
                    ),
                    Part::cylinder(
                        Vec3::new(0.0, 0.0, 2.0 * h),
                        0.82 * r,
                        0.003,
                        plain([0.93, 0.9, 0.82]),
                    ),
                ]
            }
            Category::GarbageCan => {
                let (r, h) = (0.16 * s, 0.2 * s);
                vec![
                    Part::cylinder(Vec3::new(0.0, 0.0, h), r, h, metal(v(rng, [0.55, 0.58, 0.6]))),
                    Part::cylinder(
                        Vec3::new(0.0, 0.0, 2.0 * h + 0.01),
                        r + 0.008,
                        0.012,
                        plain([0.15, 0.15, 0.17]),
                    ),
                ]
            }
            Category::HousePlant => {
                let green = v(rng, [0.15, 0.5, 0.15]);
                vec![
                    Part::cylinder(
                        Vec3::new(0.0, 0.0, 0.14 * s),
                        0.13 * s,
                        0.14 * s,
                        plain([0.72, 0.36, 0.2]),
                    ),
                    Part::sphere(
                        Vec3::new(0.0, 0.0, 0.48 * s),
                        0.22 * s,
                        Material::patterned(green, Pattern::Fabric),
                    ),
                    Part::sphere(Vec3::new(0.07, 0.08, 0.66 * s), 0.13 * s, plain(green)),
                    Part::cylinder(
                        Vec3::new(0.0, 0.0, 0.28 * s),
                        0.02,
                        0.06,
                        plain([0.3, 0.2, 0.1]),
                    ),
                ]
            }
            Category::Laptop => {
                let shell = v(rng, [0.25, 0.26, 0.3]);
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
            Category::Mug => {
                let c = v(rng, [0.92, 0.9, 0.86]);
                vec![
                    Part::cylinder(Vec3::new(0.0, 0.0, 0.05 * s), 0.04 * s, 0.05 * s, plain(c)),
                    Part::cuboid(
                        Vec3::new(0.0, 0.05 * s, 0.05 * s),
                        Vec3::new(0.008, 0.012, 0.03 * s),
                        plain(c),
                    ),
                    Part::cylinder(
                        Vec3::new(0.0, 0.0, 0.1 * s),
                        0.034 * s,
                        0.002,
                        plain([0.3, 0.18, 0.1]),
                    ),
                ]
            }
            Category::SprayBottle => {
                let c = v(rng, [0.35, 0.7, 0.85]);
                vec![
                    Part::cylinder(Vec3::new(0.0, 0.0, 0.09 * s), 0.035 * s, 0.09 * s, plain(c)),
                    Part::cylinder(
                        Vec3::new(0.0, 0.0, 0.2 * s),
                        0.013,
                        0.022,
                        plain([0.95, 0.95, 0.95]),
                    ),
                    Part::cuboid(
                        Vec3::new(0.012, 0.0, 0.235 * s),
                        Vec3::new(0.035, 0.014, 0.016),
                        plain([0.95, 0.95, 0.95]),
                    ),
                ]
            }
            Category::Television => {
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
                        plain(v(rng, [0.12, 0.22, 0.4])),
                    ),
                ]
            }
            Category::Vase => {
                let c = v(rng, [0.2, 0.55, 0.6]);
                let glaze =
                    Material { pattern_scale: 40.0, ..Material::patterned(c, Pattern::Checker) };
                vec![
                    Part::sphere(Vec3::new(0.0, 0.0, 0.075 * s), 0.075 * s, glaze),
                    Part::cylinder(Vec3::new(0.0, 0.0, 0.16 * s), 0.035 * s, 0.06 * s, glaze),
                    Part::cylinder(Vec3::new(0.0, 0.0, 0.225 * s), 0.05 * s, 0.01, plain(c)),
                ]
            }
        }
    }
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
