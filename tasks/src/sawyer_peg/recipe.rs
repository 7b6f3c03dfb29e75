//! What a reset draws: the box position, the hole offset and the peg spawn (snapshots store
//! it; rebuilding from it gives the same world).

use rand::Rng;
use serde::{Deserialize, Serialize};
use spp_benchmark::StreamRng;

use super::config::SawyerPegConfig;
use super::layout::{BOX_HALF, HOLE_TARGET, PEG_BOX_CLEARANCE, PEG_HALF};

/// The box and its hole: what decides the static world (resets with the same layout reuse
/// the built world).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct BoxLayout {
    /// Box centre (x, y) on the table.
    pub at: [f32; 2],
    /// Hole offset (horizontal y, vertical z) from the training hole.
    pub hole: [f32; 2],
}

impl BoxLayout {
    /// The hole target: where the peg head must go (3 cm inside the hole).
    pub fn hole_target(&self) -> [f32; 3] {
        [
            self.at[0] + HOLE_TARGET[0],
            self.at[1] + HOLE_TARGET[1] + self.hole[0],
            HOLE_TARGET[2] + self.hole[1],
        ]
    }

    /// The x of the box's +x face (the hole's mouth).
    pub fn face_x(&self) -> f32 {
        self.at[0] + BOX_HALF[0]
    }
}

/// Everything one reset draws.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Recipe {
    /// The box and hole.
    pub layout: BoxLayout,
    /// Peg centre (x, y) on the table; the peg lies along x, head toward the box.
    pub peg: [f32; 2],
}

fn draw(rng: &mut StreamRng, r: [f32; 2]) -> f32 {
    if r[0] == r[1] {
        r[0]
    } else {
        rng.random_range(r[0]..=r[1])
    }
}

/// Draws a recipe: box and hole, then the peg at least [`PEG_BOX_CLEARANCE`] from the box
/// (resampled; validated splits always leave room).
pub fn draw_recipe(config: &SawyerPegConfig, rng: &mut StreamRng) -> Recipe {
    let layout = BoxLayout {
        at: [draw(rng, config.box_x), draw(rng, config.box_y)],
        hole: [draw(rng, config.hole_dy), draw(rng, config.hole_dz)],
    };
    let mut peg = [0.0; 2];
    for _ in 0..1000 {
        peg = [draw(rng, config.peg_x), draw(rng, config.peg_y)];
        if clearance(&layout, peg) >= PEG_BOX_CLEARANCE {
            break;
        }
    }
    Recipe { layout, peg }
}

/// Horizontal gap between the footprints of the peg (lying along x at `peg`) and the box.
pub fn clearance(layout: &BoxLayout, peg: [f32; 2]) -> f32 {
    let gap = |c0: f32, h0: f32, c1: f32, h1: f32| ((c0 - c1).abs() - h0 - h1).max(0.0);
    let gx = gap(peg[0], PEG_HALF[0], layout.at[0], BOX_HALF[0]);
    let gy = gap(peg[1], PEG_HALF[1], layout.at[1], BOX_HALF[1]);
    gx.hypot(gy)
}
