//! SPP's "back at the start" test (DESIGN "Backward oracles"): the object where a reset of
//! the instance's split could have put it, the robot in its start configuration.

use super::layout::TABLE_TOP;
use super::motion::{MOVE_STEP, REST_SPEED, YAW, YAW_STEP};
use super::placement::{object_start_ok, placement_area, START};
use super::world::SppTask;

/// How far the object's centre may stand from resting upright on the table top (its bounding
/// box's half height above it): a tipped-over object is not a start state.
pub const UPRIGHT_TOLERANCE: f32 = 0.015;

impl SppTask {
    /// The start-state test: the object released, at rest, upright on the table at a position
    /// the split's resets draw from (inside the split's placement area, at least 0.3 m from
    /// the container as it stands now, fully on the table), and the robot in its start
    /// configuration (each joint within half a step). The container is not tested: where a
    /// pushed container stands is the state the object is placed against.
    pub fn at_start_state(&self) -> bool {
        let q = self.configuration();
        let robot_home = (0..4).all(|i| {
            let step = if i == YAW { YAW_STEP } else { MOVE_STEP };
            (q[i] - START[i]).abs() <= step / 2.0
        });
        robot_home && self.object_at_start()
    }

    /// The object half of [`SppTask::at_start_state`].
    pub fn object_at_start(&self) -> bool {
        let obj = self.object();
        let half = self.room.object_prop.half_extents();
        let (v, w) = self.room.physics.velocity(self.room.object);
        let resting = !self.holding()
            && v.length() < REST_SPEED
            && w.length() < REST_SPEED * 10.0
            && (obj.z - (TABLE_TOP + half[2])).abs() <= UPRIGHT_TOLERANCE;
        let c = self.container_pose().translation;
        resting
            && object_start_ok(
                placement_area(self.config.placement),
                [obj.x, obj.y],
                [c.x, c.y],
                self.room.object_prop.footprint_radius(),
                self.room.container_prop.footprint_radius(),
                0.0,
            )
    }
}
