//! Observations as numpy arrays: a batch of K observations is packed into one contiguous
//! buffer per field (while the GIL is released), then handed to numpy without a copy.

use numpy::{IntoPyArray, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use spp_benchmark::{GoalKind, Observation, TaskSpec};

/// The code of a goal kind in the `goal_kind` observation (`Discrete(3)`): its position in
/// `GoalKind::ALL` (Python reads the order from `goal_kinds()`).
pub fn goal_kind_code(kind: Option<GoalKind>) -> i64 {
    kind.map_or(0, |k| k.index() as i64)
}

/// The fields of the observation dict and their sizes.
#[derive(Clone, Debug)]
pub struct ObsLayout {
    cameras: Vec<(String, usize, usize)>,
    proprio: usize,
    goal: usize,
    state: Option<usize>,
}

impl ObsLayout {
    /// The layout of `spec`'s observations; `with_state` adds the task's state vector (state
    /// mode only).
    pub fn new(spec: &TaskSpec, with_state: bool) -> Self {
        let space = &spec.observation_space;
        Self {
            cameras: space
                .cameras
                .iter()
                .map(|c| (c.name.clone(), c.height as usize, c.width as usize))
                .collect(),
            proprio: space.proprio.dim(),
            goal: space.goal.dim(),
            state: if with_state { space.state.as_ref().map(|p| p.dim()) } else { None },
        }
    }
}

impl ObsLayout {
    /// Whether the state vector is part of the dict.
    pub fn has_state(&self) -> bool {
        self.state.is_some()
    }
}

/// K observations packed field by field.
pub struct PackedObs {
    n: usize,
    images: Vec<Vec<u8>>,
    proprio: Vec<f32>,
    goal: Vec<f32>,
    goal_kind: Vec<i64>,
    state: Option<Vec<f32>>,
}

fn put(dst: &mut Vec<f32>, src: &[f32], dim: usize) {
    let start = dst.len();
    dst.extend(src.iter().take(dim));
    dst.resize(start + dim, 0.0);
}

impl PackedObs {
    /// Packs `observations` (no Python object is touched: call it with the GIL released).
    pub fn pack<'a>(
        layout: &ObsLayout,
        observations: impl ExactSizeIterator<Item = &'a Observation>,
    ) -> Self {
        let n = observations.len();
        let mut images: Vec<Vec<u8>> =
            layout.cameras.iter().map(|(_, h, w)| Vec::with_capacity(n * h * w * 3)).collect();
        let mut proprio = Vec::with_capacity(n * layout.proprio);
        let mut goal = Vec::with_capacity(n * layout.goal);
        let mut goal_kind = Vec::with_capacity(n);
        let mut state = layout.state.map(|d| Vec::with_capacity(n * d));
        for obs in observations {
            for (buf, (name, h, w)) in images.iter_mut().zip(&layout.cameras) {
                let bytes = h * w * 3;
                let start = buf.len();
                if let Some(img) = obs.images.get(name) {
                    buf.extend(img.rgb.iter().take(bytes));
                }
                buf.resize(start + bytes, 0);
            }
            put(&mut proprio, &obs.proprio, layout.proprio);
            put(&mut goal, &obs.goal, layout.goal);
            goal_kind.push(goal_kind_code(obs.goal_kind));
            if let (Some(buf), Some(d)) = (state.as_mut(), layout.state) {
                put(buf, obs.state.as_deref().unwrap_or(&[]), d);
            }
        }
        Self { n, images, proprio, goal, goal_kind, state }
    }

    /// The observation dict with a leading batch axis (`batched`) or of one observation.
    pub fn into_dict<'py>(
        self,
        py: Python<'py>,
        layout: &ObsLayout,
        batched: bool,
    ) -> PyResult<Bound<'py, PyDict>> {
        let dict = PyDict::new(py);
        let lead: Vec<usize> = if batched { vec![self.n] } else { Vec::new() };
        let shape = |rest: &[usize]| -> Vec<usize> { lead.iter().chain(rest).copied().collect() };
        for (buf, (name, h, w)) in self.images.into_iter().zip(&layout.cameras) {
            dict.set_item(name, buf.into_pyarray(py).reshape(shape(&[*h, *w, 3]))?)?;
        }
        dict.set_item("proprio", self.proprio.into_pyarray(py).reshape(shape(&[layout.proprio]))?)?;
        dict.set_item("goal", self.goal.into_pyarray(py).reshape(shape(&[layout.goal]))?)?;
        let kinds = self.goal_kind.into_pyarray(py);
        if batched {
            dict.set_item("goal_kind", kinds)?;
        } else {
            dict.set_item("goal_kind", kinds.get_item(0)?)?;
        }
        if let (Some(buf), Some(d)) = (self.state, layout.state) {
            dict.set_item("state", buf.into_pyarray(py).reshape(shape(&[d]))?)?;
        }
        Ok(dict)
    }
}
