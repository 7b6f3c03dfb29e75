//! MCAP recording of episodes: JSON messages for episodes and steps, camera images as
//! `foxglove.CompressedImage` (PNG), so Foxglove Studio and the `mcap` tools read them.
//!
//! Topics: `/episode` (begin and end), `/step` (observation vectors, action, reward, success),
//! `/camera/<name>` (images), and for tasks with a 3-D scene `/poses` (every primitive: part
//! name, shape, position, rotation, colour) and `/scene` (the same as `foxglove.SceneUpdate`). Log time: episode number x 10^9 + step x 10^6 ns, so episodes
//! follow each other on the timeline.

use std::collections::BTreeMap;
use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};

use base64::Engine;
use serde_json::json;

use super::{RecordError, RecordedStep, Recorder};

const STEP_SCHEMA: &str = r#"{"type":"object","properties":{"episode":{"type":"integer"},"split":{"type":"string"},"index":{"type":"integer"},"step":{"type":"integer"},"action":{},"reward":{"type":"number"},"success":{"type":"boolean"},"proprio":{"type":"array"},"goal":{"type":"array"},"goal_kind":{"type":"string"},"prompt":{"type":"string"},"state":{"type":"array"}}}"#;
const EPISODE_SCHEMA: &str = r#"{"type":"object","properties":{"episode":{"type":"integer"},"event":{"type":"string"},"split":{"type":"string"},"index":{"type":"integer"},"seed":{"type":"integer"},"success":{"type":"boolean"},"return":{"type":"number"},"length":{"type":"integer"}}}"#;
const POSES_SCHEMA: &str = r#"{"type":"object","properties":{"episode":{"type":"integer"},"step":{"type":"integer"},"primitives":{"type":"array","items":{"type":"object","properties":{"name":{"type":"string"},"shape":{"type":"object"},"position":{"type":"array"},"rotation":{"type":"array"},"color":{"type":"array"}}}}}}"#;
const IMAGE_SCHEMA: &str = r#"{"type":"object","properties":{"timestamp":{"type":"object","properties":{"sec":{"type":"integer"},"nsec":{"type":"integer"}}},"frame_id":{"type":"string"},"format":{"type":"string"},"data":{"type":"string","contentEncoding":"base64"}}}"#;

fn err(e: impl std::fmt::Display) -> RecordError {
    RecordError(e.to_string())
}

/// Writes episodes to an MCAP file (written to a temporary file, renamed by `finish`).
pub struct McapRecorder {
    writer: mcap::Writer<BufWriter<File>>,
    path: PathBuf,
    tmp: PathBuf,
    /// The finished recording could not be put at `path`: its temporary file is kept.
    keep_tmp: bool,
    step_channel: u16,
    episode_channel: u16,
    poses_channel: u16,
    scene_channel: u16,
    image_schema: u16,
    cameras: BTreeMap<String, u16>,
    episode: u64,
    current: (String, u32),
    sequence: u32,
    /// Every (topic, payload) written, in order (for round-trip checks).
    pub written: Vec<(String, Vec<u8>)>,
    keep_written: bool,
}

impl Drop for McapRecorder {
    /// A recording that never finished (the run was refused or failed) leaves no temporary
    /// file behind; after `finish` the file has been renamed and there is nothing to remove.
    fn drop(&mut self) {
        if !self.keep_tmp {
            let _ = std::fs::remove_file(&self.tmp);
        }
    }
}

impl McapRecorder {
    /// A recorder writing to `path`; `keep_written` keeps a copy of every message in memory.
    pub fn create(path: &Path, keep_written: bool) -> Result<Self, RecordError> {
        let name = path.file_name().and_then(|n| n.to_str()).unwrap_or("recording.mcap");
        let tmp = path.with_file_name(format!(".{name}.tmp-{}", std::process::id()));
        let file = File::create(&tmp).map_err(|e| {
            RecordError(format!(
                "cannot create the recording {} (its temporary file {}): {e}",
                path.display(),
                tmp.display()
            ))
        })?;
        let opts = mcap::WriteOptions::new().compression(None).profile("spp-bench");
        let mut writer = opts.create(BufWriter::new(file)).map_err(err)?;
        let step_schema = writer
            .add_schema("spp_bench.Step", "jsonschema", STEP_SCHEMA.as_bytes())
            .map_err(err)?;
        let episode_schema = writer
            .add_schema("spp_bench.Episode", "jsonschema", EPISODE_SCHEMA.as_bytes())
            .map_err(err)?;
        let image_schema = writer
            .add_schema("foxglove.CompressedImage", "jsonschema", IMAGE_SCHEMA.as_bytes())
            .map_err(err)?;
        let poses_schema = writer
            .add_schema("spp_bench.Poses", "jsonschema", POSES_SCHEMA.as_bytes())
            .map_err(err)?;
        let scene_schema = writer
            .add_schema(
                "foxglove.SceneUpdate",
                "jsonschema",
                super::foxglove::SCENE_UPDATE_SCHEMA.as_bytes(),
            )
            .map_err(err)?;
        let none = BTreeMap::new();
        let poses_channel =
            writer.add_channel(poses_schema, "/poses", "json", &none).map_err(err)?;
        let scene_channel =
            writer.add_channel(scene_schema, "/scene", "json", &none).map_err(err)?;
        let step_channel = writer.add_channel(step_schema, "/step", "json", &none).map_err(err)?;
        let episode_channel =
            writer.add_channel(episode_schema, "/episode", "json", &none).map_err(err)?;
        Ok(Self {
            writer,
            path: path.to_path_buf(),
            tmp,
            keep_tmp: false,
            step_channel,
            episode_channel,
            poses_channel,
            scene_channel,
            image_schema,
            cameras: BTreeMap::new(),
            episode: 0,
            current: (String::new(), 0),
            sequence: 0,
            written: Vec::new(),
            keep_written,
        })
    }

    fn write(
        &mut self,
        channel: u16,
        topic: &str,
        time: u64,
        data: &[u8],
    ) -> Result<(), RecordError> {
        self.sequence += 1;
        let header = mcap::records::MessageHeader {
            channel_id: channel,
            sequence: self.sequence,
            log_time: time,
            publish_time: time,
        };
        self.writer.write_to_known_channel(&header, data).map_err(err)?;
        if self.keep_written {
            self.written.push((topic.to_string(), data.to_vec()));
        }
        Ok(())
    }

    fn time(&self, step: u32) -> u64 {
        self.episode * 1_000_000_000 + u64::from(step) * 1_000_000
    }
}

impl Recorder for McapRecorder {
    fn begin_episode(&mut self, split: &str, index: u32, seed: u64) -> Result<(), RecordError> {
        self.episode += 1;
        self.current = (split.to_string(), index);
        let msg = json!({ "episode": self.episode, "event": "begin", "split": split, "index": index, "seed": seed });
        let t = self.time(0);
        self.write(self.episode_channel, "/episode", t, msg.to_string().as_bytes())
    }

    fn step(&mut self, s: &RecordedStep<'_>) -> Result<(), RecordError> {
        let o = s.observation;
        let msg = json!({
            "episode": self.episode,
            "split": self.current.0,
            "index": self.current.1,
            "step": s.step,
            "action": s.action,
            "reward": s.reward,
            "success": s.success,
            "proprio": o.proprio,
            "goal": o.goal,
            "goal_kind": o.goal_kind.map(|k| k.as_str()),
            "prompt": &*o.prompt,
            "state": o.state,
        });
        let t = self.time(s.step);
        self.write(self.step_channel, "/step", t, msg.to_string().as_bytes())?;
        if !s.scene.is_empty() {
            let poses = json!({ "episode": self.episode, "step": s.step, "primitives": s.scene });
            self.write(self.poses_channel, "/poses", t, poses.to_string().as_bytes())?;
            let scene = super::foxglove::scene_update(s.scene, t);
            self.write(self.scene_channel, "/scene", t, scene.to_string().as_bytes())?;
        }
        for (name, img) in &o.images {
            let topic = format!("/camera/{name}");
            let channel = match self.cameras.get(name) {
                Some(&c) => c,
                None => {
                    let c = self
                        .writer
                        .add_channel(self.image_schema, &topic, "json", &BTreeMap::new())
                        .map_err(err)?;
                    self.cameras.insert(name.clone(), c);
                    c
                }
            };
            let mut png = Vec::new();
            image::ImageEncoder::write_image(
                image::codecs::png::PngEncoder::new(&mut png),
                &img.rgb,
                img.width,
                img.height,
                image::ExtendedColorType::Rgb8,
            )
            .map_err(err)?;
            let msg = json!({
                "timestamp": { "sec": t / 1_000_000_000, "nsec": t % 1_000_000_000 },
                "frame_id": name,
                "format": "png",
                "data": base64::engine::general_purpose::STANDARD.encode(&png),
            });
            self.write(channel, &topic, t, msg.to_string().as_bytes())?;
        }
        Ok(())
    }

    fn end_episode(&mut self, success: bool, return_: f64, length: u32) -> Result<(), RecordError> {
        let msg = json!({ "episode": self.episode, "event": "end", "success": success, "return": return_, "length": length });
        let t = self.time(length);
        self.write(self.episode_channel, "/episode", t, msg.to_string().as_bytes())
    }

    fn finish(&mut self) -> Result<(), RecordError> {
        self.writer.finish().map_err(err)?;
        let published = super::publish::publish(&self.tmp, &self.path, super::publish::MCAP_MAGIC);
        self.keep_tmp = published.is_err() && self.tmp.exists();
        published
    }
}
