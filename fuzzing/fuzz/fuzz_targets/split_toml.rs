#![no_main]
//! Fuzz target `split_toml`: see `spp_fuzzing::split_toml`.

libfuzzer_sys::fuzz_target!(|data: &[u8]| spp_fuzzing::split_toml(data));
