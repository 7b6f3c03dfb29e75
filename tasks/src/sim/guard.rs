//! The physics guard's findings: invalid states a task turns into counted faults.

use thiserror::Error;

// `Physics`'s `BodyId`, named from rapier so the guard and the world do not import each other.
use rapier3d::prelude::RigidBodyHandle as BodyId;

/// What the guard found after a step: an invalid state the task must turn into a counted fault.
#[derive(Clone, Debug, PartialEq, Error)]
pub enum GuardEvent {
    /// A body's pose or velocity is NaN or infinite.
    #[error("body with tag {tag} has a non-finite pose or velocity")]
    NonFinite {
        /// The body.
        body: BodyId,
        /// Its tag.
        tag: u32,
    },
    /// A body's centre left the scene bounds.
    #[error("body with tag {tag} escaped the scene to {position:?}")]
    Escaped {
        /// The body.
        body: BodyId,
        /// Its tag.
        tag: u32,
        /// Where it was.
        position: [f32; 3],
    },
}

impl GuardEvent {
    /// The body concerned.
    pub fn body(&self) -> BodyId {
        match self {
            GuardEvent::NonFinite { body, .. } | GuardEvent::Escaped { body, .. } => *body,
        }
    }

    /// The fault to report in the results.
    pub fn to_fault(&self) -> spp_benchmark::SimFault {
        let kind = match self {
            GuardEvent::NonFinite { .. } => "non-finite",
            GuardEvent::Escaped { .. } => "escaped",
        };
        spp_benchmark::SimFault { kind: kind.into(), detail: self.to_string() }
    }
}
