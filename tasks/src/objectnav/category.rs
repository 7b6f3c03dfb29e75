//! The 12 RoboTHOR goal categories: names, where they stand, and their look built from
//! primitives (each category a distinct shape; size and colour vary per instance).

use rand::Rng;
use serde::{Deserialize, Serialize};
use spp_benchmark::StreamRng;

pub(super) use super::category_looks::vary;
use super::category_looks::{
    alarm_clock, apple, baseball_bat, basketball, bowl, garbage_can, house_plant, laptop, mug,
    spray_bottle, television, vase,
};
use super::parts::Part;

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
        match self {
            Category::AlarmClock => alarm_clock(rng, s),
            Category::Apple => apple(rng, s),
            Category::BaseballBat => baseball_bat(rng, s),
            Category::Basketball => basketball(rng, s),
            Category::Bowl => bowl(rng, s),
            Category::GarbageCan => garbage_can(rng, s),
            Category::HousePlant => house_plant(rng, s),
            Category::Laptop => laptop(rng, s),
            Category::Mug => mug(rng, s),
            Category::SprayBottle => spray_bottle(rng, s),
            Category::Television => television(rng, s),
            Category::Vase => vase(rng, s),
        }
    }
}
