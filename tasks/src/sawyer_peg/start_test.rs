//! Sawyer-Peg's "back at the start" test (DESIGN "Backward oracles"): the peg lying where a
//! reset of the instance's split could have spawned it, the hand at its start.

use glam::Vec3;

use super::layout::{HAND_START, PEG_BOX_CLEARANCE, PEG_HALF, TABLE_TOP};
use super::recipe::clearance;
use super::world::SawyerPegTask;

/// How far the peg's centre may stand from lying flat on the table (its half height above it).
pub const FLAT_TOLERANCE: f32 = 0.005;
/// Largest angle (radians, about 10 degrees) between the peg's axis and the spawn direction
/// (along x, head toward the box at -x).
pub const AXIS_TOLERANCE: f32 = 0.175;
/// How far the tool centre may stand from its start position.
pub const HAND_TOLERANCE: f32 = 0.01;
/// Speeds under which the peg counts as at rest (m/s, rad/s).
const REST: (f32, f32) = (0.02, 0.2);

/// Whether a peg with centre `centre` and head `head` lies flat along the spawn direction,
/// its centre within `peg_x` x `peg_y` (widened by `slack`) and far enough from the box.
pub fn peg_lies_at_start(
    centre: Vec3,
    head: Vec3,
    peg_x: [f32; 2],
    peg_y: [f32; 2],
    layout: &super::recipe::BoxLayout,
    slack: f32,
) -> bool {
    let axis = (head - centre).normalize_or_zero();
    let flat = (centre.z - (TABLE_TOP + PEG_HALF[2])).abs() <= FLAT_TOLERANCE;
    let aligned = axis.dot(Vec3::NEG_X) >= AXIS_TOLERANCE.cos();
    let inside = (peg_x[0] - slack..=peg_x[1] + slack).contains(&centre.x)
        && (peg_y[0] - slack..=peg_y[1] + slack).contains(&centre.y);
    flat && aligned && inside && clearance(layout, [centre.x, centre.y]) >= PEG_BOX_CLEARANCE
}

impl SawyerPegTask {
    /// The start-state test: the peg released and at rest, lying flat on the table along x
    /// (head toward the box, within about 10 degrees) with its centre inside the split's
    /// spawn ranges and at least 0.1 m from the box, and the tool centre within 1 cm of its
    /// start. The finger opening is not tested (the hand opens as it releases).
    pub fn at_start_state(&self) -> bool {
        let (v, w) = self.bench.physics.velocity(self.bench.peg);
        let at_rest = v.length() < REST.0 && w.length() < REST.1;
        let hand_home = self.tcp().distance(Vec3::from(HAND_START)) <= HAND_TOLERANCE;
        !self.holding()
            && at_rest
            && hand_home
            && peg_lies_at_start(
                self.peg_centre(),
                self.peg_head(),
                self.config.peg_x,
                self.config.peg_y,
                &self.recipe.layout,
                0.0,
            )
    }
}
