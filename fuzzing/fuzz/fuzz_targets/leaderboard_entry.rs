#![no_main]
//! Fuzz target `leaderboard_entry`: see `spp_fuzzing::leaderboard_entry`.

libfuzzer_sys::fuzz_target!(|data: &[u8]| spp_fuzzing::leaderboard_entry(data));
