#![no_main]
//! Fuzz target `urdf`: see `spp_fuzzing::urdf`.

libfuzzer_sys::fuzz_target!(|data: &[u8]| spp_fuzzing::urdf(data));
