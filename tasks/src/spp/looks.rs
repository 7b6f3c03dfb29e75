//! How the SPP room looks: the fixed training looks and the Vis-OoD draws (random colours
//! U{0..255}^3 and one of five materials for table top, legs, walls and floor; a random light
//! colour and an intensity U(0.5, 2)).

use rand::Rng;
use serde::{Deserialize, Serialize};
use spp_benchmark::StreamRng;

use crate::sim::render::{Light, Material, Pattern};

/// The materials and light of one room.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Looks {
    /// Table top.
    pub table_top: Material,
    /// Table legs.
    pub legs: Material,
    /// Walls.
    pub walls: Material,
    /// Floor.
    pub floor: Material,
    /// Light colour, RGB in 0..1.
    pub light_color: [f32; 3],
    /// Light intensity (training: 1).
    pub light_intensity: f32,
}

impl Looks {
    /// The training room: a wooden table, light walls, a checkered floor, white light of
    /// intensity 1.
    pub fn training() -> Self {
        Self {
            table_top: Material::patterned([0.62, 0.45, 0.28], Pattern::Wood),
            legs: Material::plain([0.35, 0.25, 0.16]),
            walls: Material::plain([0.82, 0.8, 0.74]),
            floor: Material {
                pattern_scale: 2.0,
                ..Material::patterned([0.5, 0.5, 0.52], Pattern::Checker)
            },
            light_color: [1.0, 1.0, 1.0],
            light_intensity: 1.0,
        }
    }

    /// A Vis-OoD room drawn from `rng`.
    pub fn random(rng: &mut StreamRng) -> Self {
        let material = |rng: &mut StreamRng| {
            let color = [0; 3].map(|_: i32| f32::from(rng.random::<u8>()) / 255.0);
            let pattern = Pattern::ALL[rng.random_range(0..Pattern::ALL.len())];
            Material::patterned(color, pattern)
        };
        let table_top = material(rng);
        let legs = material(rng);
        let walls = material(rng);
        let floor = material(rng);
        let light_color = [0; 3].map(|_: i32| f32::from(rng.random::<u8>()) / 255.0);
        let light_intensity = rng.random_range(0.5..=2.0);
        Self { table_top, legs, walls, floor, light_color, light_intensity }
    }

    /// The room's lights: a sun-like directional light and a ceiling lamp, both of the room's
    /// colour and intensity.
    pub fn lights(&self) -> Vec<Light> {
        let c = self.light_color;
        vec![
            Light::Directional {
                direction: [0.3, 0.5, 1.0],
                color: c,
                intensity: 0.8 * self.light_intensity,
            },
            Light::Point {
                position: [0.0, -0.3, 2.3],
                color: c,
                intensity: 1.5 * self.light_intensity,
            },
        ]
    }
}
