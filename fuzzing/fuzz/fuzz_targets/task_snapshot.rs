#![no_main]
//! Fuzz target `task_snapshot`: see `spp_fuzzing::task_snapshot`.

libfuzzer_sys::fuzz_target!(|data: &[u8]| spp_fuzzing::task_snapshot(data));
