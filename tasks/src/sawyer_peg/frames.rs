//! Sawyer-Peg's state-mode vector: the reference's low-dim sensors (`tcp_center`, `tcp_dist`,
//! `obj_pos`, `target`), one frame per step, the last [`STACK`] frames stacked newest first,
//! as its low-dim experiment config (`projects/sawyer_peg/experiments/cfg/low_dim.yaml`) and
//! its frame-stacking sensor (`[o_t, o_t-1, o_t-2, o_t-3]`, the first frame repeated where
//! fewer exist). One departure: the reference never clears its stack (its Sawyer env is marked
//! reset-free), so frames from before a reset would leak into the next episode and make an
//! evaluation episode depend on the one before; here a reset clears it.

use super::layout::FINGER_OPEN;
pub use super::layout::{FRAME_LEN, STACK, STATE_LEN};
use super::world::SawyerPegTask;

impl SawyerPegTask {
    /// This step's frame: tool centre, finger opening, peg head and goal, world frame (the
    /// reference's `tcp_center`, `tcp_dist`, `obj_pos`, `target`; `tcp_dist` is Meta-World's
    /// finger gap scaled to 0 closed, 1 open, here the opening over its full travel).
    pub fn frame(&self) -> [f32; FRAME_LEN] {
        let (tcp, peg, goal) = (self.tcp(), self.peg_head(), self.goal_position());
        [
            tcp.x,
            tcp.y,
            tcp.z,
            (self.opening() / FINGER_OPEN).clamp(0.0, 1.0) as f32,
            peg.x,
            peg.y,
            peg.z,
            goal.x,
            goal.y,
            goal.z,
        ]
    }

    /// Keeps the frame the agent saw before this step (the step calls it first): the stack
    /// holds the last `STACK - 1` of them, newest first. A goal switch between phases is no
    /// reset: older frames keep the goal they showed.
    pub(super) fn remember_frame(&mut self) {
        let frame = self.frame();
        let frames = &mut self.state.frames;
        frames.truncate(STACK - 2);
        frames.insert(0, frame);
    }

    /// Writes the stacked state vector, the current frame first, then the older ones newest
    /// first; right after a reset, where fewer frames exist, the oldest one known fills the
    /// missing ones (all four are the first frame after a reset).
    pub(super) fn write_state_vector(&self, out: &mut Vec<f32>) {
        let current = self.frame();
        let frames = &self.state.frames;
        out.clear();
        out.extend_from_slice(&current);
        for f in frames {
            out.extend_from_slice(f);
        }
        let oldest = frames.last().unwrap_or(&current);
        for _ in frames.len()..STACK - 1 {
            out.extend_from_slice(oldest);
        }
    }
}
