//! SPP's fixed description: spaces, phase budget, measure keys and thresholds, protocol
//! defaults.

use std::f32::consts::PI;

use spp_benchmark::{
    BoxSpace, CameraSpec, EntropyKey, KeyThreshold, LearnerDefaults, MeasureKey, MeasureThresholds,
    ObsMode, ObservationSpace, Space, TaskDefaults, TaskId, TaskSpec,
};

use super::action_space::ACTION_NAMES;
use super::layout::{ENTROPY_GRID, STATE_LEN};

/// The task ID; bump the version whenever a change could change a published number.
pub fn spp_id() -> TaskId {
    TaskId::new("spp", 2)
}

/// Wrist camera name, size and vertical field of view (the paper: 224 x 224, FOV 75).
pub const WRIST_CAMERA: (&str, u32, f32) = ("wrist", 224, 75.0);

/// The measures' keys and thresholds (DESIGN "Measures"; `dtw-window` from
/// `spp-bench calibrate --task spp`).
fn spp_measures() -> MeasureThresholds {
    let pair = |hand: f64, obj: f64| {
        vec![
            KeyThreshold { keys: vec!["hand".into()], threshold: hand },
            KeyThreshold { keys: vec!["obj".into()], threshold: obj },
        ]
    };
    let grid = |key: &str, threshold| EntropyKey {
        keys: vec![key.into()],
        low: ENTROPY_GRID.min.to_vec(),
        high: ENTROPY_GRID.max.to_vec(),
        bins: vec![40, 20, 20],
        threshold,
    };
    MeasureThresholds {
        std: pair(0.1, 0.02),
        ent: vec![grid("hand", 4.0), grid("obj", 0.5)],
        l2: pair(0.2, 0.005),
        dtw: pair(0.2, 0.015),
        dtw_window: pair(DTW_WINDOW_HAND, DTW_WINDOW_OBJ),
        // The reference counts low phases since the last success on this task.
        n_tol_mode: spp_benchmark::NTolMode::SinceSuccess,
    }
}

/// `dtw-window` threshold of the hand key. `spp-bench calibrate --task spp` (random agent,
/// 20k steps) puts the window measure on the scale of `dtw` (hand: p10 0.17, median 0.26 in
/// normal play), so it takes the `dtw` thresholds.
pub const DTW_WINDOW_HAND: f64 = 0.2;
/// `dtw-window` threshold of the object key (calibrated as [`DTW_WINDOW_HAND`]).
pub const DTW_WINDOW_OBJ: f64 = 0.015;

/// The spec of an SPP instance in `obs_mode` whose wrist camera renders `side` x `side`
/// pixels (the paper's: [`WRIST_CAMERA`]'s 224).
pub fn spp_spec(obs_mode: ObsMode, side: u32) -> TaskSpec {
    let (camera, _, _) = WRIST_CAMERA;
    let cameras = match obs_mode {
        ObsMode::Rgb => vec![CameraSpec { name: camera.into(), width: side, height: side }],
        ObsMode::State => Vec::new(),
    };
    // Hand to object and object to goal: differences of positions in the 3.6 x 2.8 m room.
    let state = (obs_mode == ObsMode::State).then(|| BoxSpace::uniform(STATE_LEN, -4.0, 4.0));
    TaskSpec {
        id: spp_id(),
        obs_mode,
        action_space: Space::Discrete { n: ACTION_NAMES.len() as u32 },
        action_names: ACTION_NAMES.iter().map(|s| s.to_string()).collect(),
        observation_space: ObservationSpace {
            cameras,
            // Lift, arm extension, wrist yaw, holding.
            proprio: BoxSpace { low: vec![0.0, 0.0, -1.75, 0.0], high: vec![1.1, 0.52, 4.0, 1.0] },
            goal: BoxSpace {
                low: vec![0.0, -PI, -1.0, 0.0, -PI, -1.0],
                high: vec![6.0, PI, 3.0, 6.0, PI, 3.0],
            },
            state,
        },
        phase_len: 300,
        measure_keys: vec![
            MeasureKey { name: "hand".into(), dim: 3 },
            MeasureKey { name: "obj".into(), dim: 3 },
        ],
        measures: spp_measures(),
        defaults: TaskDefaults {
            num_envs: 16,
            periodic_reset_steps: 10_000,
            fb_reset_steps: 25_000,
            lite_train_steps: 500_000,
            lite_eval_every: 12_500,
            eval_episode_len: 300,
            learner: LearnerDefaults::default(),
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spp::layout::RANDOM_TARGET_BOX;

    #[test]
    fn the_entropy_grid_covers_the_random_goal_box() {
        let m = spp_measures();
        for key in &m.ent {
            assert_eq!(key.low, RANDOM_TARGET_BOX.min.to_vec());
            assert_eq!(key.high, RANDOM_TARGET_BOX.max.to_vec());
        }
        assert_eq!(RANDOM_TARGET_BOX.min, [-0.4, -0.56, 0.64 + 0.05]);
        assert_eq!(RANDOM_TARGET_BOX.max, [0.4, -0.28, 0.64 + 0.35]);
    }
}
