//! Action spaces (discrete, multi-discrete, box) and the validation of actions against them.

use std::fmt;

use rand::Rng;
use serde::{Deserialize, Serialize};
use thiserror::Error;

/// A box of real vectors: `low[i] <= x[i] <= high[i]` for every coordinate.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct BoxSpace {
    /// Inclusive lower bound of each coordinate.
    pub low: Vec<f32>,
    /// Inclusive upper bound of each coordinate.
    pub high: Vec<f32>,
}

impl BoxSpace {
    /// A box with the same bounds on every one of `dim` coordinates.
    pub fn uniform(dim: usize, low: f32, high: f32) -> Self {
        Self { low: vec![low; dim], high: vec![high; dim] }
    }

    /// Number of coordinates.
    pub fn dim(&self) -> usize {
        self.low.len()
    }

    /// Checks that `values` has the box's dimension, is finite and lies inside the bounds.
    pub fn check(&self, values: &[f32]) -> Result<(), ActionError> {
        if values.len() != self.dim() {
            return Err(ActionError::WrongDimension { got: values.len(), expected: self.dim() });
        }
        for (i, &v) in values.iter().enumerate() {
            if !v.is_finite() {
                return Err(ActionError::NotFinite { index: i, value: v });
            }
            if v < self.low[i] || v > self.high[i] {
                return Err(ActionError::OutOfBox {
                    index: i,
                    value: v,
                    low: self.low[i],
                    high: self.high[i],
                });
            }
        }
        Ok(())
    }
}

/// The set of actions a task accepts.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "kebab-case")]
pub enum Space {
    /// One of `n` actions, `0..n`.
    Discrete {
        /// Number of actions.
        n: u32,
    },
    /// A vector of independent discrete choices, coordinate `i` in `0..nvec[i]`.
    MultiDiscrete {
        /// Number of choices per coordinate.
        nvec: Vec<u32>,
    },
    /// A real vector inside a box.
    Box(BoxSpace),
}

/// One action, of the kind its space expects.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Action {
    /// An index into a `Discrete` space.
    Discrete(u32),
    /// One index per coordinate of a `MultiDiscrete` space.
    MultiDiscrete(Vec<u32>),
    /// A point of a `Box` space.
    Continuous(Vec<f32>),
}

/// Why an action does not belong to its space.
#[derive(Clone, Debug, PartialEq, Error)]
pub enum ActionError {
    /// The action's kind differs from the space's (say, continuous for a discrete space).
    #[error("action {action:?} is not of the kind the space {space} accepts")]
    WrongKind {
        /// The offending action.
        action: Action,
        /// The space it was checked against.
        space: Space,
    },
    /// The action has the wrong number of coordinates.
    #[error("action has {got} coordinates, the space has {expected}")]
    WrongDimension {
        /// Coordinates given.
        got: usize,
        /// Coordinates expected.
        expected: usize,
    },
    /// A discrete index is outside `0..n`.
    #[error("action index {value} at coordinate {index} is out of range 0..{n}")]
    OutOfRange {
        /// Coordinate (0 for a discrete space).
        index: usize,
        /// The index given.
        value: u32,
        /// The number of choices.
        n: u32,
    },
    /// A continuous coordinate is NaN or infinite.
    #[error("action coordinate {index} is {value}, not a finite number")]
    NotFinite {
        /// Coordinate.
        index: usize,
        /// The value given.
        value: f32,
    },
    /// A continuous coordinate lies outside the box.
    #[error("action coordinate {index} = {value} is outside [{low}, {high}]")]
    OutOfBox {
        /// Coordinate.
        index: usize,
        /// The value given.
        value: f32,
        /// Lower bound.
        low: f32,
        /// Upper bound.
        high: f32,
    },
}

impl Space {
    /// Checks that `action` belongs to this space.
    pub fn validate(&self, action: &Action) -> Result<(), ActionError> {
        match (self, action) {
            (Space::Discrete { n }, Action::Discrete(a)) => {
                if a < n {
                    Ok(())
                } else {
                    Err(ActionError::OutOfRange { index: 0, value: *a, n: *n })
                }
            }
            (Space::MultiDiscrete { nvec }, Action::MultiDiscrete(a)) => {
                if a.len() != nvec.len() {
                    return Err(ActionError::WrongDimension { got: a.len(), expected: nvec.len() });
                }
                for (i, (&v, &n)) in a.iter().zip(nvec).enumerate() {
                    if v >= n {
                        return Err(ActionError::OutOfRange { index: i, value: v, n });
                    }
                }
                Ok(())
            }
            (Space::Box(b), Action::Continuous(a)) => b.check(a),
            _ => Err(ActionError::WrongKind { action: action.clone(), space: self.clone() }),
        }
    }

    /// Draws an action uniformly from the space (bounded boxes only).
    pub fn sample<R: Rng + ?Sized>(&self, rng: &mut R) -> Action {
        match self {
            Space::Discrete { n } => Action::Discrete(rng.random_range(0..*n)),
            Space::MultiDiscrete { nvec } => {
                Action::MultiDiscrete(nvec.iter().map(|&n| rng.random_range(0..n)).collect())
            }
            Space::Box(b) => Action::Continuous(
                b.low.iter().zip(&b.high).map(|(&lo, &hi)| rng.random_range(lo..=hi)).collect(),
            ),
        }
    }

    /// Total number of discrete choices (`n`, or the sum of `nvec`); `None` for a box.
    pub fn num_choices(&self) -> Option<u32> {
        match self {
            Space::Discrete { n } => Some(*n),
            Space::MultiDiscrete { nvec } => Some(nvec.iter().sum()),
            Space::Box(_) => None,
        }
    }
}

impl fmt::Display for Space {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Space::Discrete { n } => write!(f, "Discrete({n})"),
            Space::MultiDiscrete { nvec } => write!(f, "MultiDiscrete({nvec:?})"),
            Space::Box(b) => write!(f, "Box(low={:?}, high={:?})", b.low, b.high),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn discrete_accepts_indices_below_n_and_rejects_the_rest() {
        let s = Space::Discrete { n: 3 };
        assert!(s.validate(&Action::Discrete(2)).is_ok());
        let err = s.validate(&Action::Discrete(3)).unwrap_err();
        assert_eq!(err, ActionError::OutOfRange { index: 0, value: 3, n: 3 });
        assert!(err.to_string().contains("0..3"));
    }

    #[test]
    fn wrong_kind_names_the_space() {
        let s = Space::Discrete { n: 3 };
        let err = s.validate(&Action::Continuous(vec![0.0])).unwrap_err();
        assert!(err.to_string().contains("Discrete(3)"), "{err}");
    }

    #[test]
    fn multi_discrete_checks_each_coordinate_and_dimension() {
        let s = Space::MultiDiscrete { nvec: vec![7, 7] };
        assert!(s.validate(&Action::MultiDiscrete(vec![6, 0])).is_ok());
        assert_eq!(
            s.validate(&Action::MultiDiscrete(vec![1, 7])).unwrap_err(),
            ActionError::OutOfRange { index: 1, value: 7, n: 7 }
        );
        assert_eq!(
            s.validate(&Action::MultiDiscrete(vec![1])).unwrap_err(),
            ActionError::WrongDimension { got: 1, expected: 2 }
        );
    }

    #[test]
    fn box_rejects_nan_and_out_of_bounds_values() {
        let s = Space::Box(BoxSpace::uniform(2, -1.0, 1.0));
        assert!(s.validate(&Action::Continuous(vec![0.5, -1.0])).is_ok());
        let nan = s.validate(&Action::Continuous(vec![f32::NAN, 0.0])).unwrap_err();
        assert!(matches!(nan, ActionError::NotFinite { index: 0, .. }));
        assert!(nan.to_string().contains("NaN"));
        let out = s.validate(&Action::Continuous(vec![0.0, 1.5])).unwrap_err();
        assert!(out.to_string().contains("1.5") && out.to_string().contains("[-1, 1]"), "{out}");
    }

    #[test]
    fn samples_always_lie_inside_their_space() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        let spaces = [
            Space::Discrete { n: 10 },
            Space::MultiDiscrete { nvec: vec![7, 7, 7, 7] },
            Space::Box(BoxSpace::uniform(3, -0.5, 2.0)),
        ];
        for s in &spaces {
            for _ in 0..200 {
                s.validate(&s.sample(&mut rng)).unwrap();
            }
        }
    }
}
