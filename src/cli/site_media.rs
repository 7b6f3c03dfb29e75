//! The pictures of the site's task pages: for every split of a task with cameras, the scripted
//! oracle runs evaluation task 0 in rgb mode (the official evaluation's seed) through the
//! runner, a recorder keeps its camera frames, and they become the split's camera views (the
//! first frame, every camera, PNG) and an animated strip (GIF, the first camera).

use std::io::Cursor;
use std::sync::{Arc, Mutex};

use anyhow::{Context, Result};
use image::codecs::gif::{GifEncoder, Repeat};
use image::imageops::FilterType;
use image::{Delay, Frame, ImageFormat, RgbImage, RgbaImage};
use spp_benchmark::record::{RecordError, RecordedStep, Recorder};
use spp_benchmark::{Image, ObsMode, SplitDef, TaskFactory};
use spp_leaderboard::site::{Media, SplitInfo};
use spp_runner::{execute, Invocation, NewRun, Registry, RunPlan};

/// Most frames of a strip (the episode is sampled evenly, its last frame kept).
const STRIP_FRAMES: usize = 36;
/// A strip's frames are scaled down to at most this many pixels a side (page weight).
const STRIP_SIDE: u32 = 160;
/// Time each strip frame is shown.
const FRAME_MS: u32 = 120;
/// The last frame is held this long before the strip loops.
const HOLD_MS: u32 = 1500;

/// What the recorder saw of the episode.
#[derive(Default)]
struct Seen {
    frames: Vec<std::collections::BTreeMap<String, Image>>,
    prompt: Option<String>,
    outcome: Option<(bool, u32)>,
}

/// Keeps the camera images of the recorded episode.
struct FrameRecorder(Arc<Mutex<Seen>>);

impl Recorder for FrameRecorder {
    fn step(&mut self, step: &RecordedStep<'_>) -> Result<(), RecordError> {
        let mut seen = self.0.lock().map_err(|_| RecordError("frame buffer poisoned".into()))?;
        if seen.prompt.is_none() && !step.observation.prompt.is_empty() {
            seen.prompt = Some(step.observation.prompt.to_string());
        }
        seen.frames.push(step.observation.images.clone());
        Ok(())
    }

    fn end_episode(&mut self, success: bool, _return: f64, length: u32) -> Result<(), RecordError> {
        let mut seen = self.0.lock().map_err(|_| RecordError("frame buffer poisoned".into()))?;
        seen.outcome = Some((success, length));
        Ok(())
    }
}

fn rgb_image(img: &Image) -> Result<RgbImage> {
    RgbImage::from_raw(img.width, img.height, img.rgb.clone())
        .context("a camera image's bytes do not match its size")
}

fn png(img: &Image) -> Result<Vec<u8>> {
    let mut out = Cursor::new(Vec::new());
    rgb_image(img)?.write_to(&mut out, ImageFormat::Png)?;
    Ok(out.into_inner())
}

/// The frames at evenly spaced steps, the last one always among them.
fn sample<T>(frames: &[T], most: usize) -> Vec<&T> {
    if frames.len() <= most {
        return frames.iter().collect();
    }
    let last = frames.len() - 1;
    (0..most).map(|i| &frames[i * last / (most - 1)]).collect()
}

fn gif(frames: &[&Image]) -> Result<Vec<u8>> {
    let mut out = Vec::new();
    {
        let mut encoder = GifEncoder::new_with_speed(&mut out, 20);
        encoder.set_repeat(Repeat::Infinite)?;
        for (i, img) in frames.iter().enumerate() {
            let mut rgba: RgbaImage = image::DynamicImage::ImageRgb8(rgb_image(img)?).to_rgba8();
            let side = rgba.width().max(rgba.height());
            if side > STRIP_SIDE {
                let (w, h) = (rgba.width() * STRIP_SIDE / side, rgba.height() * STRIP_SIDE / side);
                rgba = image::imageops::resize(&rgba, w.max(1), h.max(1), FilterType::Triangle);
            }
            let ms = if i + 1 == frames.len() { HOLD_MS } else { FRAME_MS };
            encoder.encode_frame(Frame::from_parts(
                rgba,
                0,
                0,
                Delay::from_numer_denom_ms(ms, 1),
            ))?;
        }
    }
    Ok(out)
}

/// Runs the oracle on evaluation task 0 of `split` in rgb mode and returns what it saw.
fn oracle_episode(
    registry: &Registry,
    factory: &dyn TaskFactory,
    split: &SplitDef,
) -> Result<Seen> {
    let scratch = tempfile::tempdir()?;
    let plan = RunPlan::New(Box::new(NewRun {
        task: Some(factory.id().name),
        splits: vec![split.name.clone()],
        agent: Some("oracle".into()),
        agent_config: None,
        agent_options: Vec::new(),
        regime: "episodic".into(),
        train_steps: Some(0),
        eval_every: None,
        split_eval_every: Vec::new(),
        episodes: Some(1),
        envs: None,
        seed: 1,
        obs_mode: ObsMode::Rgb,
        options: Vec::new(),
        greedy: false,
        out: scratch.path().to_path_buf(),
        run_id: Some("site-oracle".into()),
    }));
    let seen = Arc::new(Mutex::new(Seen::default()));
    let recorder: Box<dyn Recorder> = Box::new(FrameRecorder(seen.clone()));
    let invocation =
        Invocation { threads: 1, command_line: vec!["site".into()], ..Default::default() };
    execute(registry, plan, invocation, Some((vec![0], recorder)), &mut ())?;
    let seen = std::mem::take(&mut *seen.lock().map_err(|_| anyhow::anyhow!("frames poisoned"))?);
    Ok(seen)
}

/// The task page's splits of `factory`: with camera views and the oracle's strip when the task
/// renders cameras and `media` is set, else the split facts alone.
pub fn splits(
    registry: &Registry,
    factory: &dyn TaskFactory,
    media: bool,
) -> Result<Vec<SplitInfo>> {
    let id = factory.id().to_string();
    let cameras = media && factory.obs_modes().contains(&ObsMode::Rgb);
    let mut out = Vec::new();
    for split in factory.splits() {
        let mut info = SplitInfo {
            name: split.name.clone(),
            role: format!("{:?}", split.role).to_lowercase(),
            episodes: split.episodes,
            description: split.description.clone(),
            prompt: None,
            views: Vec::new(),
            strip: None,
            strip_caption: String::new(),
        };
        if cameras {
            let seen = oracle_episode(registry, factory, split)
                .with_context(|| format!("the oracle's episode on {id} split {}", split.name))?;
            info.prompt = seen.prompt.clone();
            if let Some(first) = seen.frames.first() {
                for (camera, img) in first {
                    info.views.push(Media {
                        file: format!("{id}/{}-{camera}.png", split.name),
                        alt: format!("{camera} camera at the start of evaluation task 0"),
                        bytes: png(img)?,
                    });
                }
            }
            let camera = seen.frames.first().and_then(|f| f.keys().next().cloned());
            if let Some(camera) = camera {
                let frames: Vec<&Image> =
                    seen.frames.iter().filter_map(|f| f.get(&camera)).collect();
                let picked: Vec<&Image> =
                    sample(&frames, STRIP_FRAMES).into_iter().copied().collect();
                let (success, length) = seen.outcome.unwrap_or((false, 0));
                info.strip_caption = format!(
                    "The scripted oracle on evaluation task 0 ({camera} camera): {} after {length} \
                     steps ({} frames shown)",
                    if success { "solved" } else { "not solved" },
                    picked.len()
                );
                info.strip = Some(Media {
                    file: format!("{id}/{}-oracle.gif", split.name),
                    alt: format!("the scripted oracle solving evaluation task 0 of {}", split.name),
                    bytes: gif(&picked)?,
                });
            }
        }
        out.push(info);
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_strip_samples_evenly_and_keeps_the_last_frame() {
        let frames: Vec<u32> = (0..100).collect();
        let picked: Vec<u32> = sample(&frames, 5).into_iter().copied().collect();
        assert_eq!(picked, [0, 24, 49, 74, 99]);
        assert_eq!(sample(&frames[..3], 5).len(), 3);
    }
}
