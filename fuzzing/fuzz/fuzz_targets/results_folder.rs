#![no_main]
//! Fuzz target `results_folder`: see `spp_fuzzing::results_folder`.

libfuzzer_sys::fuzz_target!(|data: &[u8]| spp_fuzzing::results_folder(data));
