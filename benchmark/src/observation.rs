//! Observations and the observation space they must lie in.

use std::collections::BTreeMap;
use std::fmt;
use std::str::FromStr;
use std::sync::Arc;

use serde::{Deserialize, Serialize};
use thiserror::Error;

use crate::goal::GoalKind;
use crate::space::{ActionError, BoxSpace};

/// Which observations a task produces.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum ObsMode {
    /// Low-dimensional vectors plus the task's state vector (egocentric, what the camera would
    /// show: no absolute poses for SPP and Sawyer-Peg); no images (fast CPU experiments).
    #[default]
    State,
    /// Camera images plus the low-dimensional vectors; no state vector.
    Rgb,
}

impl ObsMode {
    /// Accepted names, for error messages.
    pub const NAMES: [&'static str; 2] = ["state", "rgb"];

    /// Stable name.
    pub fn as_str(self) -> &'static str {
        match self {
            ObsMode::State => "state",
            ObsMode::Rgb => "rgb",
        }
    }
}

impl fmt::Display for ObsMode {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

impl FromStr for ObsMode {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "state" => Ok(ObsMode::State),
            "rgb" => Ok(ObsMode::Rgb),
            other => Err(format!("unknown observation mode `{other}`; accepted: state, rgb")),
        }
    }
}

/// An 8-bit RGB image, rows top to bottom, 3 bytes per pixel.
#[derive(Clone, Debug, PartialEq, Eq, Default)]
pub struct Image {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// `width * height * 3` bytes.
    pub rgb: Vec<u8>,
}

impl Image {
    /// The RGB value at pixel (x, y).
    pub fn pixel(&self, x: u32, y: u32) -> [u8; 3] {
        let i = ((y * self.width + x) * 3) as usize;
        [self.rgb[i], self.rgb[i + 1], self.rgb[i + 2]]
    }
}

/// What an agent sees at one step of one env.
#[derive(Clone, Debug, Default)]
pub struct Observation {
    /// Camera images by camera name (empty in `state` mode).
    pub images: BTreeMap<String, Image>,
    /// Proprioception (joint positions and the like).
    pub proprio: Vec<f32>,
    /// The goal vector (for SPP the polar (hand, goal) vector).
    pub goal: Vec<f32>,
    /// The current goal's kind, so an agent can keep one policy per kind.
    pub goal_kind: Option<GoalKind>,
    /// The natural-language instruction.
    pub prompt: Arc<str>,
    /// The task's state vector, only in `state` mode: the low-dimensional stand-in for the
    /// cameras (docs/python.md "Observations" lists each task's). Not the oracle channel
    /// ([`crate::Task::privileged_state`]).
    pub state: Option<Vec<f32>>,
}

fn bits_eq(a: &[f32], b: &[f32]) -> bool {
    a.len() == b.len() && a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits())
}

impl Observation {
    /// Bit-for-bit equality (NaN-safe; `-0.0` differs from `0.0`): what determinism means.
    pub fn bit_eq(&self, other: &Observation) -> bool {
        self.images == other.images
            && bits_eq(&self.proprio, &other.proprio)
            && bits_eq(&self.goal, &other.goal)
            && self.goal_kind == other.goal_kind
            && self.prompt == other.prompt
            && match (&self.state, &other.state) {
                (Some(a), Some(b)) => bits_eq(a, b),
                (None, None) => true,
                _ => false,
            }
    }
}

/// One camera of a task.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CameraSpec {
    /// Camera name, the key of its image in [`Observation::images`].
    pub name: String,
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
}

/// The shape and bounds every observation of a task respects.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ObservationSpace {
    /// Cameras (empty in `state` mode).
    pub cameras: Vec<CameraSpec>,
    /// Bounds of the proprioception vector.
    pub proprio: BoxSpace,
    /// Bounds of the goal vector.
    pub goal: BoxSpace,
    /// Bounds of the state vector, present in `state` mode only.
    pub state: Option<BoxSpace>,
}

/// Why an observation lies outside its space.
#[derive(Clone, Debug, PartialEq, Error)]
pub enum ObservationError {
    /// A camera image is missing or has the wrong size.
    #[error("camera `{camera}`: {problem}")]
    Camera {
        /// Camera name.
        camera: String,
        /// What is wrong.
        problem: String,
    },
    /// An image is present that the space does not declare.
    #[error("image `{0}` is not a camera of the observation space")]
    UnknownImage(String),
    /// A vector field is out of bounds, has the wrong size, or is not finite.
    #[error("observation field `{field}`: {error}")]
    Field {
        /// Field name.
        field: &'static str,
        /// The violation.
        error: ActionError,
    },
    /// The state vector is present when it must not be, or missing.
    #[error("state vector {0}")]
    StateVector(&'static str),
    /// The goal kind is not set.
    #[error("observation carries no goal kind")]
    NoGoalKind,
}

impl ObservationSpace {
    /// Checks that `obs` has every declared camera at its size and every vector inside its box.
    pub fn check(&self, obs: &Observation) -> Result<(), ObservationError> {
        for cam in &self.cameras {
            let img = obs.images.get(&cam.name).ok_or_else(|| ObservationError::Camera {
                camera: cam.name.clone(),
                problem: "missing".into(),
            })?;
            let bytes = (cam.width * cam.height * 3) as usize;
            if img.width != cam.width || img.height != cam.height || img.rgb.len() != bytes {
                return Err(ObservationError::Camera {
                    camera: cam.name.clone(),
                    problem: format!(
                        "image is {}x{} with {} bytes, expected {}x{} with {bytes}",
                        img.width,
                        img.height,
                        img.rgb.len(),
                        cam.width,
                        cam.height
                    ),
                });
            }
        }
        if let Some(extra) = obs.images.keys().find(|k| !self.cameras.iter().any(|c| &c.name == *k))
        {
            return Err(ObservationError::UnknownImage(extra.clone()));
        }
        let field = |field, error| ObservationError::Field { field, error };
        self.proprio.check(&obs.proprio).map_err(|e| field("proprio", e))?;
        self.goal.check(&obs.goal).map_err(|e| field("goal", e))?;
        match (&self.state, &obs.state) {
            (Some(space), Some(v)) => space.check(v).map_err(|e| field("state", e))?,
            (None, None) => {}
            (Some(_), None) => return Err(ObservationError::StateVector("is missing")),
            (None, Some(_)) => {
                return Err(ObservationError::StateVector("is present outside state mode"))
            }
        }
        if obs.goal_kind.is_none() {
            return Err(ObservationError::NoGoalKind);
        }
        Ok(())
    }
}
