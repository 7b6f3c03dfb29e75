//! Drawing a reset's recipe: which object and container, where they stand, the looks and the
//! background furniture, with rejection sampling that gives up with a typed error.

use rand::Rng;
use spp_benchmark::StreamRng;
use thiserror::Error;

use super::config::{Placement, SppConfig};
use super::layout::{
    Region, COUNTERTOP_SPACE, MIN_SEPARATION, PLACEMENT_TRIES, REACHABLE_TABLE_AREA, TABLE_MAX,
    TABLE_MIN, TRAIN_CONTAINER_AT, WALLS,
};
use super::looks::Looks;
use super::scene::{Placed, Recipe};
use crate::sim::assets::Catalogue;

/// The robot's start configuration: base at x = 0, hand 0.25 m above the table top, arm
/// extended 0.1 m, wrist straight.
pub const START: [f64; 4] = [0.0, 0.75, 0.1, 0.0];

/// A reset that could not place its props.
#[derive(Clone, Debug, PartialEq, Error)]
#[error("SPP reset with seed {seed}: could not place {what} after {tries} tries")]
pub struct PlacementError {
    /// The reset seed.
    pub seed: u64,
    /// What could not be placed.
    pub what: String,
    /// Tries made.
    pub tries: u32,
}

fn uniform(rng: &mut StreamRng, r: &Region) -> [f32; 2] {
    [rng.random_range(r.min[0]..=r.max[0]), rng.random_range(r.min[1]..=r.max[1])]
}

fn on_table(at: [f32; 2], radius: f32) -> bool {
    let m = radius + 0.01;
    at[0] - m >= TABLE_MIN[0]
        && at[0] + m <= TABLE_MAX[0]
        && at[1] - m >= TABLE_MIN[1]
        && at[1] + m <= TABLE_MAX[1]
}

/// The area a split's resets draw the object (and a moving container) from.
pub fn placement_area(placement: Placement) -> &'static Region {
    match placement {
        Placement::Train | Placement::Countertop => &COUNTERTOP_SPACE,
        Placement::Wide => &REACHABLE_TABLE_AREA,
    }
}

/// Whether an object of footprint radius `ro` standing at `at` is where a reset could put
/// it, given a container of radius `rc` at `container_at`: inside `area`, at least
/// [`MIN_SEPARATION`] and a 2 cm gap from the container, fully on the table; every distance
/// tightened by `margin` (0 for the reset's own test; the backward oracle aims with a margin).
pub fn object_start_ok(
    area: &Region,
    at: [f32; 2],
    container_at: [f32; 2],
    ro: f32,
    rc: f32,
    margin: f32,
) -> bool {
    let d = (at[0] - container_at[0]).hypot(at[1] - container_at[1]) - margin;
    let inside = (0..2).all(|i| at[i] >= area.min[i] + margin && at[i] <= area.max[i] - margin);
    inside && d >= MIN_SEPARATION && d >= ro + rc + 0.02 && on_table(at, ro + margin)
}

fn pick<'a>(rng: &mut StreamRng, names: &'a [String]) -> &'a str {
    &names[rng.random_range(0..names.len())]
}

/// Draws the recipe of one reset of `config` under object budget `budget`.
pub fn draw_recipe(
    config: &SppConfig,
    budget: usize,
    catalogue: &Catalogue,
    rng: &mut StreamRng,
    seed: u64,
) -> Result<Recipe, PlacementError> {
    let (objects, containers) = config.pool(budget);
    let object_name = pick(rng, objects).to_string();
    let container_name = pick(rng, containers).to_string();
    let radius = |name: &str| catalogue.get(name).map_or(0.15, |p| p.footprint_radius());
    let (ro, rc) = (radius(&object_name), radius(&container_name));
    let fail = |what: &str| PlacementError { seed, what: what.into(), tries: PLACEMENT_TRIES };
    let area = placement_area(config.placement);
    let container_at = match config.placement {
        Placement::Train => TRAIN_CONTAINER_AT,
        Placement::Countertop | Placement::Wide => (0..PLACEMENT_TRIES)
            .map(|_| uniform(rng, area))
            .find(|&at| on_table(at, rc))
            .ok_or_else(|| fail(&container_name))?,
    };
    let object_at = (0..PLACEMENT_TRIES)
        .map(|_| uniform(rng, area))
        .find(|&at| object_start_ok(area, at, container_at, ro, rc, 0.0))
        .ok_or_else(|| fail(&object_name))?;
    let object_yaw = rng.random_range(0.0..std::f32::consts::TAU);
    // The container keeps its rotation (the reference sets none), but in `pos-ood-wide`.
    let container_yaw = match config.placement {
        Placement::Train | Placement::Countertop => 0.0,
        Placement::Wide => rng.random_range(0.0..std::f32::consts::TAU),
    };
    let looks = if config.random_looks { Looks::random(rng) } else { Looks::training() };
    let distractors = place_distractors(&config.distractors, rng);
    Ok(Recipe {
        object: Placed { name: object_name, at: object_at, yaw: object_yaw },
        container: Placed { name: container_name, at: container_at, yaw: container_yaw },
        distractors,
        looks,
        start: START,
    })
}

/// Background furniture along the far wall and in the far corners, behind the table and
/// beyond the arm's reach: a fridge on the left, shelves on the right, a plant between.
fn place_distractors(names: &[String], rng: &mut StreamRng) -> Vec<Placed> {
    let far = WALLS[2];
    names
        .iter()
        .enumerate()
        .map(|(i, name)| {
            let (x, y) = match i % 3 {
                0 => (rng.random_range(-1.4..=-1.0), far + 0.4),
                1 => (rng.random_range(0.9..=1.3), far + 0.2),
                _ => (rng.random_range(-0.5..=0.5), far + 0.35),
            };
            Placed { name: name.clone(), at: [x, y], yaw: 0.0 }
        })
        .collect()
}
