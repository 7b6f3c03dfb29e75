#![no_main]
//! Fuzz target `agent_config`: see `spp_fuzzing::agent_config`.

libfuzzer_sys::fuzz_target!(|data: &[u8]| spp_fuzzing::agent_config(data));
