//! Actions from numpy: one row per env, checked against the task's action space with errors
//! that name the bad value and what is accepted.

use numpy::{PyArrayDyn, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use spp_benchmark::{Action, Space};

fn shape_error(got: &[usize], expected: &str) -> PyErr {
    PyValueError::new_err(format!("actions have shape {got:?}, expected {expected}"))
}

fn index(value: i64, env: usize, coordinate: usize, n: u32) -> PyResult<u32> {
    u32::try_from(value).ok().filter(|v| *v < n).ok_or_else(|| {
        PyValueError::new_err(format!(
            "action {value} of env {env} (coordinate {coordinate}) is out of range; accepted: 0..{}",
            n.saturating_sub(1)
        ))
    })
}

/// Reads `num_envs` actions of `space` from `array` (int64 for discrete spaces, float32 for
/// boxes: the Python layer casts integer and float arrays to those dtypes).
pub fn read(array: &Bound<'_, PyAny>, space: &Space, num_envs: usize) -> PyResult<Vec<Action>> {
    match space {
        Space::Discrete { n } => {
            let a = array.cast::<PyArrayDyn<i64>>().map_err(|_| {
                PyTypeError::new_err("a discrete action space takes an integer array")
            })?;
            let ro = a.readonly();
            if ro.shape() != [num_envs] {
                return Err(shape_error(ro.shape(), &format!("({num_envs},)")));
            }
            let values = ro.as_array();
            values
                .iter()
                .enumerate()
                .map(|(i, &v)| Ok(Action::Discrete(index(v, i, 0, *n)?)))
                .collect()
        }
        Space::MultiDiscrete { nvec } => {
            let a = array.cast::<PyArrayDyn<i64>>().map_err(|_| {
                PyTypeError::new_err("a multi-discrete action space takes an integer array")
            })?;
            let ro = a.readonly();
            if ro.shape() != [num_envs, nvec.len()] {
                return Err(shape_error(ro.shape(), &format!("({num_envs}, {})", nvec.len())));
            }
            let values = ro.as_array();
            (0..num_envs)
                .map(|i| {
                    let row = nvec
                        .iter()
                        .enumerate()
                        .map(|(j, &n)| index(values[[i, j]], i, j, n))
                        .collect::<PyResult<Vec<u32>>>()?;
                    Ok(Action::MultiDiscrete(row))
                })
                .collect()
        }
        Space::Box(b) => {
            let a = array
                .cast::<PyArrayDyn<f32>>()
                .map_err(|_| PyTypeError::new_err("a box action space takes a float32 array"))?;
            let ro = a.readonly();
            if ro.shape() != [num_envs, b.dim()] {
                return Err(shape_error(ro.shape(), &format!("({num_envs}, {})", b.dim())));
            }
            let values = ro.as_array();
            (0..num_envs)
                .map(|i| {
                    let row: Vec<f32> = (0..b.dim()).map(|j| values[[i, j]]).collect();
                    b.check(&row).map_err(|e| {
                        PyValueError::new_err(format!(
                            "action of env {i}: {e}; accepted: the box low={:?} high={:?}",
                            b.low, b.high
                        ))
                    })?;
                    Ok(Action::Continuous(row))
                })
                .collect()
        }
    }
}

/// `actions` as a numpy array of the dtype and shape `read` accepts.
pub fn write<'py>(
    py: Python<'py>,
    actions: &[Action],
    space: &Space,
) -> PyResult<Bound<'py, PyAny>> {
    use numpy::IntoPyArray;
    let n = actions.len();
    Ok(match space {
        Space::Discrete { .. } => {
            let v: Vec<i64> = actions
                .iter()
                .map(|a| if let Action::Discrete(x) = a { i64::from(*x) } else { 0 })
                .collect();
            v.into_pyarray(py).into_any()
        }
        Space::MultiDiscrete { nvec } => {
            let v: Vec<i64> = actions
                .iter()
                .flat_map(|a| match a {
                    Action::MultiDiscrete(x) => x.iter().map(|&c| i64::from(c)).collect(),
                    _ => vec![0; nvec.len()],
                })
                .collect();
            v.into_pyarray(py).reshape([n, nvec.len()])?.into_any()
        }
        Space::Box(b) => {
            let v: Vec<f32> = actions
                .iter()
                .flat_map(|a| match a {
                    Action::Continuous(x) => x.clone(),
                    _ => vec![0.0; b.dim()],
                })
                .collect();
            v.into_pyarray(py).reshape([n, b.dim()])?.into_any()
        }
    })
}
