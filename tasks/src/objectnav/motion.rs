//! The robot's pose and the six actions: MoveAhead 0.25 m, RotateLeft/Right 30 deg,
//! LookUp/LookDown 30 deg, End. A move whose path would overlap a wall, furniture or a floor
//! object leaves the robot where it stands (a failed action), as a tilt past its limits does.

use serde::{Deserialize, Serialize};

use super::navgrid::NavGrid;

/// Metres per MoveAhead.
pub const STEP: f32 = 0.25;
/// Headings per turn (30 deg each).
pub const HEADINGS: u8 = 12;
/// Camera tilt limits in 30 deg steps (positive looks down): 30 deg up to 60 deg down, as
/// RoboTHOR's horizon range.
pub const TILT_RANGE: (i8, i8) = (-1, 2);
/// Degrees per rotation or tilt step.
pub const TURN_DEG: f32 = 30.0;

/// Action names, by index.
pub const ACTION_NAMES: [&str; 6] =
    ["move-ahead", "rotate-left", "rotate-right", "look-up", "look-down", "end"];

/// An action.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum NavAction {
    /// 0.25 m forward.
    MoveAhead,
    /// Turn 30 deg counter-clockwise.
    RotateLeft,
    /// Turn 30 deg clockwise.
    RotateRight,
    /// Tilt the camera 30 deg up.
    LookUp,
    /// Tilt the camera 30 deg down.
    LookDown,
    /// Declare the goal found.
    End,
}

impl NavAction {
    /// Every action, by index.
    pub const ALL: [NavAction; 6] = [
        NavAction::MoveAhead,
        NavAction::RotateLeft,
        NavAction::RotateRight,
        NavAction::LookUp,
        NavAction::LookDown,
        NavAction::End,
    ];

    /// Its index in the action space.
    pub fn index(self) -> usize {
        self as usize
    }
}

/// Where the robot stands and looks.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Pose {
    /// Base centre x (m).
    pub x: f32,
    /// Base centre y (m).
    pub y: f32,
    /// Heading in 30 deg steps counter-clockwise from +x (0..12).
    pub heading: u8,
    /// Camera tilt in 30 deg steps, positive down.
    pub tilt: i8,
}

/// `(cos, sin)` of each heading, exact for the axis headings.
fn direction(heading: u8) -> (f32, f32) {
    const C30: f32 = 0.866_025_4;
    const TABLE: [(f32, f32); 12] = [
        (1.0, 0.0),
        (C30, 0.5),
        (0.5, C30),
        (0.0, 1.0),
        (-0.5, C30),
        (-C30, 0.5),
        (-1.0, 0.0),
        (-C30, -0.5),
        (-0.5, -C30),
        (0.0, -1.0),
        (0.5, -C30),
        (C30, -0.5),
    ];
    TABLE[heading as usize % 12]
}

impl Pose {
    /// Yaw in radians.
    pub fn yaw(&self) -> f32 {
        (f32::from(self.heading) * TURN_DEG).to_radians()
    }

    /// Camera tilt in radians (positive down).
    pub fn tilt_rad(&self) -> f32 {
        (f32::from(self.tilt) * TURN_DEG).to_radians()
    }

    /// Unit vector of the heading.
    pub fn forward(&self) -> (f32, f32) {
        direction(self.heading)
    }

    /// Whether the pose is one the robot can take: finite position, heading in 0..HEADINGS,
    /// tilt within the camera's range (checked on restored snapshots).
    pub fn is_valid(&self) -> bool {
        self.x.is_finite()
            && self.y.is_finite()
            && self.heading < HEADINGS
            && (TILT_RANGE.0..=TILT_RANGE.1).contains(&self.tilt)
    }

    /// The pose after `action` (no collision test; End and refused tilts leave it as it is).
    /// Returns whether the action changed anything.
    pub fn apply(&self, action: NavAction, nav: &NavGrid) -> Option<Pose> {
        let mut p = *self;
        match action {
            NavAction::MoveAhead => {
                let (c, s) = self.forward();
                let (mx, my) = (self.x + 0.5 * STEP * c, self.y + 0.5 * STEP * s);
                p.x = self.x + STEP * c;
                p.y = self.y + STEP * s;
                if !(nav.robot_fits(mx, my) && nav.robot_fits(p.x, p.y)) {
                    return None;
                }
            }
            NavAction::RotateLeft => p.heading = (self.heading + 1) % HEADINGS,
            NavAction::RotateRight => p.heading = (self.heading + HEADINGS - 1) % HEADINGS,
            NavAction::LookUp if self.tilt > TILT_RANGE.0 => p.tilt -= 1,
            NavAction::LookDown if self.tilt < TILT_RANGE.1 => p.tilt += 1,
            NavAction::LookUp | NavAction::LookDown | NavAction::End => return None,
        }
        Some(p)
    }
}
