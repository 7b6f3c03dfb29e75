//! Sawyer-Peg's fixed description: spaces, phase budget, measure keys and thresholds,
//! protocol defaults.

use spp_benchmark::{
    BoxSpace, CameraSpec, EntropyKey, KeyThreshold, LearnerDefaults, MeasureKey, MeasureThresholds,
    ObsMode, ObservationSpace, Space, TaskDefaults, TaskId, TaskSpec,
};

use super::action_space::{ACTION_NAMES, BINS};
use super::layout::{
    ENTROPY_MAX, ENTROPY_MIN, FINGER_OPEN, FLOOR_Z, FRAME_LEN, HAND_MAX, HAND_MIN, STACK,
};

/// The task ID; bump the version whenever a change could change a published number.
pub fn sawyer_peg_id() -> TaskId {
    TaskId::new("sawyer-peg", 3)
}

/// The two cameras (name, side in pixels, vertical field of view in degrees): 84 x 84 each,
/// as the paper (after Hsu et al. 2022).
pub const CAMERAS: [(&str, u32, f32); 2] = [("third_person", 84, 50.0), ("wrist", 84, 80.0)];

/// `dtw-window` threshold of the merged `tcp` + `peg` key: `dtw`'s (0.05); see
/// docs/tasks/sawyer-peg.md for the calibration run.
pub const DTW_WINDOW: f64 = 0.05;

/// The measures' keys and thresholds (DESIGN "Measures"): std keeps `tcp` and `peg` apart,
/// ent / l2 / dtw merge them into one 6-d key.
fn measures() -> MeasureThresholds {
    let merged =
        |threshold| vec![KeyThreshold { keys: vec!["tcp".into(), "peg".into()], threshold }];
    let low = [ENTROPY_MIN, ENTROPY_MIN].concat();
    let high = [ENTROPY_MAX, ENTROPY_MAX].concat();
    MeasureThresholds {
        std: vec![
            KeyThreshold { keys: vec!["tcp".into()], threshold: 0.01 },
            KeyThreshold { keys: vec!["peg".into()], threshold: 0.001 },
        ],
        ent: vec![EntropyKey {
            keys: vec!["tcp".into(), "peg".into()],
            low,
            high,
            bins: vec![20, 20, 10, 20, 20, 10],
            threshold: 1.4,
        }],
        l2: merged(0.01),
        dtw: merged(0.05),
        dtw_window: merged(DTW_WINDOW),
        // The reference counts low phases since the last success on this task.
        n_tol_mode: spp_benchmark::NTolMode::SinceSuccess,
    }
}

/// Bounds of the state vector: per frame the hand box, the finger opening (0 to 1), the world box for
/// the peg head (it may fall to the floor) and the goal box, four frames.
fn stacked_frames(world: &BoxSpace) -> BoxSpace {
    let goal = goal_bounds();
    let mut frame = BoxSpace { low: HAND_MIN.to_vec(), high: HAND_MAX.to_vec() };
    frame.low.push(0.0);
    frame.high.push(1.0);
    frame.low.extend_from_slice(&world.low);
    frame.high.extend_from_slice(&world.high);
    frame.low.extend_from_slice(&goal.low);
    frame.high.extend_from_slice(&goal.high);
    debug_assert_eq!(frame.low.len(), FRAME_LEN);
    BoxSpace { low: frame.low.repeat(STACK), high: frame.high.repeat(STACK) }
}

/// Bounds of the goal vector.
fn goal_bounds() -> BoxSpace {
    BoxSpace { low: vec![-1.0, 0.0, -0.2], high: vec![1.0, 1.3, 0.5] }
}

/// The side, in pixels, both cameras render at in the paper's protocol.
pub const CAMERA_SIDE: u32 = CAMERAS[0].1;

/// The spec of a Sawyer-Peg instance in `obs_mode` whose cameras render `side` x `side`
/// pixels (the paper's: [`CAMERA_SIDE`], 84).
pub fn sawyer_peg_spec(obs_mode: ObsMode, side: u32) -> TaskSpec {
    let cameras = match obs_mode {
        ObsMode::Rgb => CAMERAS
            .iter()
            .map(|(name, _, _)| CameraSpec { name: (*name).into(), width: side, height: side })
            .collect(),
        ObsMode::State => Vec::new(),
    };
    let world = BoxSpace { low: vec![-3.0, -3.0, FLOOR_Z - 0.5], high: vec![3.0, 3.0, 2.0] };
    let mut proprio = BoxSpace { low: HAND_MIN.to_vec(), high: HAND_MAX.to_vec() };
    proprio.low.push(0.0);
    proprio.high.push(FINGER_OPEN as f32);
    TaskSpec {
        id: sawyer_peg_id(),
        obs_mode,
        action_space: Space::MultiDiscrete { nvec: vec![BINS; 4] },
        action_names: ACTION_NAMES.iter().map(|s| s.to_string()).collect(),
        observation_space: ObservationSpace {
            cameras,
            proprio,
            goal: goal_bounds(),
            state: (obs_mode == ObsMode::State).then(|| stacked_frames(&world)),
        },
        phase_len: 300,
        measure_keys: vec![
            MeasureKey { name: "tcp".into(), dim: 3 },
            MeasureKey { name: "peg".into(), dim: 3 },
        ],
        measures: measures(),
        defaults: TaskDefaults {
            num_envs: 8,
            periodic_reset_steps: 10_000,
            fb_reset_steps: 10_000,
            lite_train_steps: 300_000,
            lite_eval_every: 10_000,
            eval_episode_len: 300,
            // Sawyer-Peg: lr 5e-4, rollout 1024, 20 epochs, 1 minibatch, clip 0.2.
            learner: LearnerDefaults {
                lr: 5e-4,
                lr_end: 5e-4,
                rollout: 1024,
                epochs: 20,
                minibatches: 1,
                clip: 0.2,
                recurrent: 0,
            },
        },
    }
}
