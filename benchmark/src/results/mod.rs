//! Result records and the run folder they live in.

pub mod atomic;
pub mod error;
pub mod guard;
pub mod lock;
pub mod packed;
pub mod records;
pub mod run_dir;

pub use atomic::write_atomic;
pub use packed::{open_record, packed_copy, read_record_bytes};
pub use records::*;
pub use run_dir::{
    names, read_json, read_jsonl, read_run, write_json_atomic, MemoryOutput, ResultsError, RunDir,
    RunOutput,
};
