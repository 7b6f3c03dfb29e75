//! RM-ObjectNav's fixed description: spaces, phase budget, measure key and threshold,
//! protocol defaults.

use spp_benchmark::{
    BoxSpace, CameraSpec, KeyThreshold, LearnerDefaults, MeasureKey, MeasureThresholds, ObsMode,
    ObservationSpace, Space, TaskDefaults, TaskId, TaskSpec,
};

use super::category::CATEGORY_COUNT;
use super::motion::{ACTION_NAMES, TILT_RANGE, TURN_DEG};

/// The task ID; bump the version whenever a change could change a published number.
pub fn objectnav_id() -> TaskId {
    TaskId::new("objectnav", 1)
}

/// The egocentric camera: name, side in pixels, vertical field of view (deg).
pub const CAMERA: (&str, u32, f32) = ("rgb", 224, 75.0);

/// Length of the privileged vector of state-mode observations: robot x, y, cos and sin of the
/// yaw, camera tilt (rad), geodesic distance to the goal (m, capped at 30), and the nearest
/// goal instance's centre in the robot frame (forward, left, up; m).
pub const PRIVILEGED_OBS_LEN: usize = 9;

/// The measures' keys and thresholds: std on `agent` (x, y) < 0.1 as the paper; the others
/// on the same key with thresholds on its scale (the paper ran only std on ObjectNav).
fn measures() -> MeasureThresholds {
    let agent = |threshold| vec![KeyThreshold { keys: vec!["agent".into()], threshold }];
    MeasureThresholds {
        std: agent(0.1),
        ent: vec![spp_benchmark::EntropyKey {
            keys: vec!["agent".into()],
            low: vec![0.0, 0.0],
            high: vec![10.0, 8.5],
            bins: vec![40, 34],
            threshold: 2.0,
        }],
        l2: agent(0.3),
        dtw: agent(0.3),
        dtw_window: agent(0.3),
        // The reference counts low phases consecutively on ObjectNav (robothor_task_samplers.py).
        n_tol_mode: spp_benchmark::NTolMode::Consecutive,
    }
}

/// The spec of an instance in `obs_mode`.
pub fn objectnav_spec(obs_mode: ObsMode) -> TaskSpec {
    let (name, side, _) = CAMERA;
    let cameras = match obs_mode {
        ObsMode::Rgb => vec![CameraSpec { name: name.into(), width: side, height: side }],
        ObsMode::State => Vec::new(),
    };
    let tilt = |t: i8| (f32::from(t) * TURN_DEG).to_radians();
    let privileged = BoxSpace {
        low: vec![-1.0, -1.0, -1.0, -1.0, tilt(TILT_RANGE.0), 0.0, -15.0, -15.0, -3.0],
        high: vec![12.0, 10.0, 1.0, 1.0, tilt(TILT_RANGE.1), 30.0, 15.0, 15.0, 3.0],
    };
    TaskSpec {
        id: objectnav_id(),
        obs_mode,
        action_space: Space::Discrete { n: ACTION_NAMES.len() as u32 },
        action_names: ACTION_NAMES.iter().map(|s| s.to_string()).collect(),
        observation_space: ObservationSpace {
            cameras,
            proprio: BoxSpace { low: vec![tilt(TILT_RANGE.0)], high: vec![tilt(TILT_RANGE.1)] },
            goal: BoxSpace { low: vec![0.0; CATEGORY_COUNT], high: vec![1.0; CATEGORY_COUNT] },
            state: (obs_mode == ObsMode::State).then_some(privileged),
        },
        phase_len: 300,
        measure_keys: vec![MeasureKey { name: "agent".into(), dim: 2 }],
        measures: measures(),
        defaults: TaskDefaults {
            num_envs: 60,
            periodic_reset_steps: 10_000,
            fb_reset_steps: 10_000,
            lite_train_steps: 10_000_000,
            lite_eval_every: 1_000_000,
            eval_episode_len: 500,
            // RM-ObjectNav: lr 3e-4, rollout 128, 4 epochs, 1 minibatch, clip 0.1, a 128-wide GRU.
            learner: LearnerDefaults {
                lr: 3e-4,
                lr_end: 3e-4,
                rollout: 128,
                epochs: 4,
                minibatches: 1,
                clip: 0.1,
                recurrent: 128,
            },
        },
    }
}
