//! rerun (`.rrd`) recording: evaluation episodes (camera images, the 3-D scene as primitives,
//! reward, success and the goal vector as scalar series, the prompt as text) and the training
//! run (per-phase success, resets, measure values and reset events on the `env_steps`
//! timeline; evaluation success per split). Open the file with `rerun FILE.rrd`.
//!
//! Entity paths: `eval/<split>/<index>/{camera/<name>, world/<part>, reward, success, goal/<i>,
//! prompt}` on timelines `episode` and `step`; `train/{success/<goal kind>, resets, measures/
//! <name>, reset_events}` and `eval_success/<split>` on `env_steps`.

use std::path::{Path, PathBuf};

use rerun::{RecordingStream, RecordingStreamBuilder};

use super::{RecordError, RecordedStep, Recorder};
use crate::results::{EvalRecord, PhaseRecord};
use crate::scene::{PrimitiveShape, ScenePrimitive};

fn err(e: impl std::fmt::Display) -> RecordError {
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
        Ok(Self {
            stream,
            path: path.to_path_buf(),
            tmp,
            keep_tmp: false,
            episode: 0,
            prefix: String::new(),
            last_prompt: String::new(),
        })
    }

    fn scalar(&self, path: &str, value: f64) -> Result<(), RecordError> {
        self.stream.log(path, &rerun::Scalars::single(value)).map_err(err)
    }

    fn log_scene(&self, scene: &[ScenePrimitive]) -> Result<(), RecordError> {
        let mut i = 0;
        while i < scene.len() {
            // Consecutive primitives of one part and shape kind go into one entity.
            let kind = std::mem::discriminant(&scene[i].shape);
            let mut j = i;
            while j < scene.len()
                && scene[j].name == scene[i].name
                && std::mem::discriminant(&scene[j].shape) == kind
            {
                j += 1;
            }
            let group = &scene[i..j];
            let path =
                format!("{}/world/{}/{}", self.prefix, scene[i].name, shape_name(&scene[i].shape));
            let centres: Vec<[f32; 3]> = group.iter().map(|p| p.position).collect();
            let quats: Vec<rerun::Quaternion> =
                group.iter().map(|p| rerun::Quaternion::from_xyzw(p.rotation)).collect();
            let colors: Vec<rerun::Color> = group
                .iter()
                .map(|p| rerun::Color::from_rgb(p.color[0], p.color[1], p.color[2]))
                .collect();
            let logged = match scene[i].shape {
                PrimitiveShape::Box { .. } => {
                    let half = group.iter().map(|p| match p.shape {
                        PrimitiveShape::Box { half_extents } => half_extents,
                        _ => [0.0; 3],
                    });
                    self.stream.log(
                        path,
                        &rerun::Boxes3D::from_half_sizes(half)
                            .with_centers(centres)
                            .with_quaternions(quats)
                            .with_colors(colors),
                    )
                }
                PrimitiveShape::Sphere { .. } => {
                    let radii = group.iter().map(|p| match p.shape {
                        PrimitiveShape::Sphere { radius } => radius,
                        _ => 0.0,
                    });
                    self.stream.log(
                        path,
                        &rerun::Ellipsoids3D::from_radii(radii)
                            .with_centers(centres)
                            .with_quaternions(quats)
                            .with_colors(colors),
                    )
                }
                PrimitiveShape::Cylinder { .. } | PrimitiveShape::Capsule { .. } => {
                    let (lengths, radii): (Vec<f32>, Vec<f32>) = group
                        .iter()
                        .map(|p| match p.shape {
                            PrimitiveShape::Cylinder { radius, half_length }
                            | PrimitiveShape::Capsule { radius, half_length } => {
                                (2.0 * half_length, radius)
                            }
                            _ => (0.0, 0.0),
                        })
                        .unzip();
                    if matches!(scene[i].shape, PrimitiveShape::Cylinder { .. }) {
                        self.stream.log(
                            path,
                            &rerun::Cylinders3D::from_lengths_and_radii(lengths, radii)
                                .with_centers(centres)
                                .with_quaternions(quats)
                                .with_colors(colors),
                        )
                    } else {
                        // rerun's capsules start at their translation; ours are centred.
                        let starts: Vec<[f32; 3]> = group
                            .iter()
                            .map(|p| {
                                let half = match p.shape {
                                    PrimitiveShape::Capsule { half_length, .. } => half_length,
                                    _ => 0.0,
                                };
                                let axis = rotate(p.rotation, [0.0, 0.0, 1.0]);
                                std::array::from_fn(|k| p.position[k] - axis[k] * half)
                            })
                            .collect();
                        self.stream.log(
                            path,
                            &rerun::Capsules3D::from_lengths_and_radii(lengths, radii)
                                .with_translations(starts)
                                .with_quaternions(quats)
                                .with_colors(colors),
                        )
                    }
                }
            };
            logged.map_err(err)?;
            i = j;
        }
        Ok(())
    }
}

fn shape_name(shape: &PrimitiveShape) -> &'static str {
    match shape {
        PrimitiveShape::Box { .. } => "boxes",
        PrimitiveShape::Sphere { .. } => "spheres",
        PrimitiveShape::Cylinder { .. } => "cylinders",
        PrimitiveShape::Capsule { .. } => "capsules",
    }
}

/// `v` rotated by the unit quaternion `q` (x, y, z, w).
fn rotate(q: [f32; 4], v: [f32; 3]) -> [f32; 3] {
    let (u, w) = ([q[0], q[1], q[2]], q[3]);
    let cross = |a: [f32; 3], b: [f32; 3]| {
        [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
    };
    let t = cross(u, v).map(|c| 2.0 * c);
    let ut = cross(u, t);
    std::array::from_fn(|k| v[k] + w * t[k] + ut[k])
}

impl Recorder for RerunRecorder {
    fn begin_episode(&mut self, split: &str, index: u32, seed: u64) -> Result<(), RecordError> {
        self.episode += 1;
        self.prefix = format!("eval/{split}/{index:04}");
        self.last_prompt.clear();
        self.stream.reset_time();
        self.stream.set_time_sequence("episode", self.episode);
        self.stream.set_time_sequence("step", 0);
        let text = format!("episode {} of split {split}: task {index}, seed {seed}", self.episode);
        self.stream.log(format!("{}/events", self.prefix), &rerun::TextLog::new(text)).map_err(err)
    }

    fn step(&mut self, s: &RecordedStep<'_>) -> Result<(), RecordError> {
        self.stream.set_time_sequence("step", i64::from(s.step));
        let o = s.observation;
        for (name, img) in &o.images {
            let image = rerun::Image::from_rgb24(img.rgb.clone(), [img.width, img.height]);
            self.stream.log(format!("{}/camera/{name}", self.prefix), &image).map_err(err)?;
        }
        self.log_scene(s.scene)?;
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
        self.stream.set_time_sequence("step", i64::from(length));
        let text = format!("end: success {success}, return {return_:.3}, length {length}");
        self.stream.log(format!("{}/events", self.prefix), &rerun::TextLog::new(text)).map_err(err)
    }

    fn training_phase(&mut self, r: &PhaseRecord) -> Result<(), RecordError> {
        self.stream.reset_time();
        self.stream.set_time_sequence("env_steps", r.total_steps as i64);
        let kind = r.goal_kind.as_str();
        self.scalar(&format!("train/success/{kind}"), f64::from(u8::from(r.success)))?;
        self.scalar("train/resets", r.total_resets as f64)?;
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
        self.stream.set_time_sequence("env_steps", r.total_steps as i64);
        self.scalar(&format!("eval_success/{}", r.split), r.success_rate)
    }

    fn finish(&mut self) -> Result<(), RecordError> {
        self.stream.flush_blocking().map_err(err)?;
        // Dropping the last handle closes the file sink.
        let stream = std::mem::replace(&mut self.stream, RecordingStream::disabled());
        drop(stream);
        let published = super::publish::publish(&self.tmp, &self.path, super::publish::RRD_MAGIC);
        self.keep_tmp = published.is_err() && self.tmp.exists();
        published
    }
}

#[cfg(test)]
mod tests {
    use super::rotate;

    #[test]
    fn quaternion_rotation_turns_z_into_x_about_y() {
        let h = std::f32::consts::FRAC_1_SQRT_2;
        let v = rotate([0.0, h, 0.0, h], [0.0, 0.0, 1.0]);
        assert!((v[0] - 1.0).abs() < 1e-6 && v[1].abs() < 1e-6 && v[2].abs() < 1e-6, "{v:?}");
    }
}
