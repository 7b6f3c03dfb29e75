//! A split's configuration of Sawyer-Peg (the `[config]` table of `splits/sawyer-peg/*.toml`):
//! the ranges a reset draws the box position, the hole offset and the peg spawn from.

use serde::{Deserialize, Serialize};
use spp_benchmark::TaskError;

use super::layout::{BOX_HALF, HOLE_HALF, HOLE_TARGET, TABLE_X, TABLE_Y};

/// One split's configuration; every field is an inclusive `[min, max]` range (equal ends fix
/// the value).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SawyerPegConfig {
    /// Box centre x.
    pub box_x: [f32; 2],
    /// Box centre y.
    pub box_y: [f32; 2],
    /// Horizontal (y) offset of the hole from the box's centre line.
    pub hole_dy: [f32; 2],
    /// Vertical offset of the hole from its training height.
    pub hole_dz: [f32; 2],
    /// Peg centre x at a reset.
    pub peg_x: [f32; 2],
    /// Peg centre y at a reset.
    pub peg_y: [f32; 2],
}

fn check_range(name: &str, r: [f32; 2], lo: f32, hi: f32) -> Result<(), TaskError> {
    if !(r[0].is_finite() && r[1].is_finite()) || r[0] > r[1] {
        return Err(TaskError::Config(format!(
            "`{name}` = {r:?} is not a range [min, max] of finite numbers with min <= max"
        )));
    }
    if r[0] < lo || r[1] > hi {
        return Err(TaskError::Config(format!(
            "`{name}` = {r:?} leaves the accepted range [{lo}, {hi}]"
        )));
    }
    Ok(())
}

impl SawyerPegConfig {
    /// Checks that every range is ordered and keeps the box on the table, the hole inside the
    /// box's face and the peg on the table.
    pub fn validate(&self) -> Result<(), TaskError> {
        let dy_max = BOX_HALF[1] - HOLE_HALF - 0.02;
        let dz_lo = HOLE_HALF + 0.02 - HOLE_TARGET[2];
        let dz_hi = 2.0 * BOX_HALF[2] - HOLE_HALF - 0.02 - HOLE_TARGET[2];
        check_range("box_x", self.box_x, TABLE_X[0] + 0.1, -0.15)?;
        check_range("box_y", self.box_y, TABLE_Y[0] + 0.2, TABLE_Y[1] - 0.2)?;
        check_range("hole_dy", self.hole_dy, -dy_max, dy_max)?;
        check_range("hole_dz", self.hole_dz, dz_lo, dz_hi)?;
        check_range("peg_x", self.peg_x, -0.1, 0.4)?;
        check_range("peg_y", self.peg_y, 0.35, 0.85)?;
        Ok(())
    }
}
