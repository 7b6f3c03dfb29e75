//! The rerun recorder: one `.rrd` file per recording, written to a temporary file and
//! renamed at the end.

use std::path::{Path, PathBuf};

use rerun::{RecordingStream, RecordingStreamBuilder};

use super::layout::{Layout, RecordedEpisode, TIMELINE};
use crate::record::{publish, RecordError, RecordedStep, Recorder};
use crate::results::{EvalRecord, PhaseRecord};

/// A rerun SDK error as a recording error.
pub(super) fn err(e: impl std::fmt::Display) -> RecordError {
    RecordError(format!("rerun: {e}"))
}

/// Writes a `.rrd` file (to a temporary file, renamed by `finish`).
pub struct RerunRecorder {
    stream: RecordingStream,
    path: PathBuf,
    tmp: PathBuf,
    /// The finished recording could not be put at `path`: its temporary file is kept.
    keep_tmp: bool,
    episode: i64,
    prefix: String,
    last_prompt: String,
    /// The env steps of the checkpoint whose episodes are being recorded.
    checkpoint_steps: u64,
    /// Every recorded episode, for the layout.
    recorded: Vec<RecordedEpisode>,
    /// Whether any training phase carried measure values.
    measures: bool,
}

impl Drop for RerunRecorder {
    /// A recording that never finished (the run was refused or failed) leaves no temporary
    /// file behind; after `finish` the file has been renamed and there is nothing to remove.
    fn drop(&mut self) {
        if !self.keep_tmp {
            let _ = std::fs::remove_file(&self.tmp);
        }
    }
}

impl RerunRecorder {
    /// A recorder writing to `path`.
    pub fn create(path: &Path) -> Result<Self, RecordError> {
        let name = path.file_name().and_then(|n| n.to_str()).unwrap_or("recording.rrd");
        let tmp = path.with_file_name(format!(".{name}.tmp-{}", std::process::id()));
        let stream = RecordingStreamBuilder::new("spp-bench").save(&tmp).map_err(err)?;
        // Every task's world frame is z up (metres).
        stream.log_static("eval", &rerun::ViewCoordinates::RIGHT_HAND_Z_UP()).map_err(err)?;
        Ok(Self {
            stream,
            path: path.to_path_buf(),
            tmp,
            keep_tmp: false,
            episode: 0,
            prefix: String::new(),
            last_prompt: String::new(),
            checkpoint_steps: 0,
            recorded: Vec::new(),
            measures: false,
        })
    }

    fn scalar(&self, path: &str, value: f64) -> Result<(), RecordError> {
        self.stream.log(path, &rerun::Scalars::single(value)).map_err(err)
    }

    /// Puts the stream at `step` of the current episode on all three of its timelines.
    fn at_step(&self, step: u32) {
        self.stream.set_time_sequence(TIMELINE, (self.checkpoint_steps + u64::from(step)) as i64);
        self.stream.set_time_sequence("episode", self.episode);
        self.stream.set_time_sequence("step", i64::from(step));
    }
}

impl Recorder for RerunRecorder {
    fn checkpoint(&mut self, env_steps: u64) -> Result<(), RecordError> {
        self.checkpoint_steps = env_steps;
        Ok(())
    }

    fn begin_episode(&mut self, split: &str, index: u32, seed: u64) -> Result<(), RecordError> {
        self.episode += 1;
        self.prefix = format!("eval/{split}/{index:04}");
        self.last_prompt.clear();
        self.recorded.push(RecordedEpisode {
            prefix: self.prefix.clone(),
            cameras: Vec::new(),
            scene: false,
        });
        self.stream.reset_time();
        self.at_step(0);
        let text = format!(
            "episode {} of split {split}: task {index}, seed {seed}, at the checkpoint of {} env \
             steps",
            self.episode, self.checkpoint_steps
        );
        self.stream.log(format!("{}/events", self.prefix), &rerun::TextLog::new(text)).map_err(err)
    }

    fn step(&mut self, s: &RecordedStep<'_>) -> Result<(), RecordError> {
        self.at_step(s.step);
        let o = s.observation;
        if let Some(e) = self.recorded.last_mut() {
            e.scene |= !s.scene.is_empty();
            for name in o.images.keys() {
                if !e.cameras.contains(name) {
                    e.cameras.push(name.clone());
                }
            }
        }
        for (name, img) in &o.images {
            let image = rerun::Image::from_rgb24(img.rgb.clone(), [img.width, img.height]);
            self.stream.log(format!("{}/camera/{name}", self.prefix), &image).map_err(err)?;
        }
        let label = if o.prompt.is_empty() { "goal" } else { &o.prompt };
        super::scene::log_scene(&self.stream, &self.prefix, s.scene, label)?;
        self.scalar(&format!("{}/reward", self.prefix), f64::from(s.reward))?;
        self.scalar(&format!("{}/success", self.prefix), f64::from(u8::from(s.success)))?;
        for (i, g) in o.goal.iter().enumerate() {
            self.scalar(&format!("{}/goal/{i}", self.prefix), f64::from(*g))?;
        }
        if *o.prompt != *self.last_prompt {
            self.last_prompt = o.prompt.to_string();
            let text = rerun::TextLog::new(o.prompt.to_string());
            self.stream.log(format!("{}/prompt", self.prefix), &text).map_err(err)?;
        }
        Ok(())
    }

    fn end_episode(&mut self, success: bool, return_: f64, length: u32) -> Result<(), RecordError> {
        self.at_step(length);
        let text = format!("end: success {success}, return {return_:.3}, length {length}");
        self.stream.log(format!("{}/events", self.prefix), &rerun::TextLog::new(text)).map_err(err)
    }

    fn training_phase(&mut self, r: &PhaseRecord) -> Result<(), RecordError> {
        self.stream.reset_time();
        self.stream.set_time_sequence(TIMELINE, r.total_steps as i64);
        let kind = r.goal_kind.as_str();
        self.scalar(&format!("train/success/{kind}"), f64::from(u8::from(r.success)))?;
        self.scalar("train/resets", r.total_resets as f64)?;
        self.measures |= !r.measures.is_empty();
        for m in &r.measures {
            self.scalar(&format!("train/measures/{}", m.name), m.value)?;
        }
        if let Some(cause) = r.reset {
            let text = format!("env {} reset ({cause:?}) after phase {}", r.env, r.phase);
            self.stream.log("train/reset_events", &rerun::TextLog::new(text)).map_err(err)?;
        }
        Ok(())
    }

    fn evaluation(&mut self, r: &EvalRecord) -> Result<(), RecordError> {
        self.stream.reset_time();
        self.stream.set_time_sequence(TIMELINE, r.total_steps as i64);
        self.scalar(&format!("eval_success/{}", r.split), r.success_rate)
    }

    fn finish(&mut self) -> Result<(), RecordError> {
        // The layout, now that the recorded episodes and curves are known; made active and
        // the default, so the viewer opens on it.
        let blueprint = Layout::new(&self.recorded, self.measures).blueprint();
        let activation =
            rerun::blueprint::BlueprintActivation { make_active: true, make_default: true };
        blueprint.send(&self.stream, activation).map_err(err)?;
        self.stream.flush_blocking().map_err(err)?;
        // Dropping the last handle closes the file sink.
        let stream = std::mem::replace(&mut self.stream, RecordingStream::disabled());
        drop(stream);
        let published = publish::publish(&self.tmp, &self.path, publish::RRD_MAGIC);
        self.keep_tmp = published.is_err() && self.tmp.exists();
        published
    }
}
