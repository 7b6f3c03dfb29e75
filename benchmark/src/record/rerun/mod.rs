//! rerun (`.rrd`) recording: evaluation episodes (camera images, the 3-D scene as primitives,
//! reward, success and the goal vector as scalar series, the prompt as text and as the goal's
//! label) and the training run (per-phase success, resets, measure values and reset events;
//! evaluation success per split), with a default layout that shows both at once
//! ([`layout`]). Open the file with `rerun FILE.rrd`.
//!
//! Entity paths: `eval/<split>/<index>/{camera/<name>, world/<part>, reward, success, goal/<i>,
//! prompt, events}`, on `env_steps` (the checkpoint's env steps plus the step) and on the
//! episode's own `episode` and `step` timelines; `train/{success/<goal kind>, resets,
//! measures/<name>, reset_events}` and `eval_success/<split>` on `env_steps`.

pub mod layout;
mod recorder;
mod scene;

pub use recorder::RerunRecorder;
