#![no_main]
//! Fuzz target `measure_jsonl`: see `spp_fuzzing::measure_jsonl`.

libfuzzer_sys::fuzz_target!(|data: &[u8]| spp_fuzzing::measure_jsonl(data));
