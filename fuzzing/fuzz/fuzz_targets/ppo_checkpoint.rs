#![no_main]
//! Fuzz target `ppo_checkpoint`: see `spp_fuzzing::ppo_checkpoint`.

libfuzzer_sys::fuzz_target!(|data: &[u8]| spp_fuzzing::ppo_checkpoint(data));
