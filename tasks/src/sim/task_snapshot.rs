//! A task's snapshot as bytes, the same for every task: its snapshot struct encoded with
//! bincode's standard configuration, decoded with [`SNAPSHOT_DECODING`](super::SNAPSHOT_DECODING)
//! (a bounded allocation, so corrupt bytes cannot ask for gigabytes).

use serde::de::DeserializeOwned;
use serde::Serialize;
use spp_benchmark::{TaskError, TaskSnapshot};

/// Encodes a task's snapshot struct.
pub fn encode_snapshot<T: Serialize>(value: &T) -> Result<TaskSnapshot, TaskError> {
    bincode::serde::encode_to_vec(value, bincode::config::standard())
        .map(TaskSnapshot)
        .map_err(|e| TaskError::Snapshot(e.to_string()))
}

/// Decodes the snapshot struct of task `task` (named in the error).
pub fn decode_snapshot<T: DeserializeOwned>(
    snapshot: &TaskSnapshot,
    task: &str,
) -> Result<T, TaskError> {
    let (value, _): (T, usize) =
        bincode::serde::decode_from_slice(&snapshot.0, super::SNAPSHOT_DECODING)
            .map_err(|e| TaskError::Snapshot(format!("{task}: {e}")))?;
    Ok(value)
}
