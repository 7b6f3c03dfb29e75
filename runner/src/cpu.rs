//! The processor a run ran on, for its provenance: runs are bit-identical on one machine, and
//! two machines can differ in the last bits of float results (CPU-dispatched kernels in the
//! learner's matrix code and libm choose their code by the features found here), so a record
//! names its CPU (docs/protocol.md "Determinism").

/// What `RunRecord::cpus` holds for an invocation made before CPUs were recorded.
pub const NOT_RECORDED: &str = "not recorded";

/// The CPU's model name (`/proc/cpuinfo` on Linux, else `unknown`) and the SIMD features the
/// float kernels dispatch on, e.g. `AMD EPYC; sse4.2 avx avx2 fma f16c avx512f avx512bw avx512vl`.
pub fn cpu_description() -> String {
    let model = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|text| {
            text.lines().find_map(|l| {
                let value = l.strip_prefix("model name")?;
                Some(value.trim_start_matches([' ', '\t', ':']).trim().to_string())
            })
        })
        .unwrap_or_else(|| "unknown".to_string());
    let features = simd_features();
    if features.is_empty() {
        model
    } else {
        format!("{model}; {}", features.join(" "))
    }
}

#[cfg(target_arch = "x86_64")]
fn simd_features() -> Vec<&'static str> {
    let found = [
        ("sse4.2", std::arch::is_x86_feature_detected!("sse4.2")),
        ("avx", std::arch::is_x86_feature_detected!("avx")),
        ("avx2", std::arch::is_x86_feature_detected!("avx2")),
        ("fma", std::arch::is_x86_feature_detected!("fma")),
        ("f16c", std::arch::is_x86_feature_detected!("f16c")),
        ("avx512f", std::arch::is_x86_feature_detected!("avx512f")),
        ("avx512bw", std::arch::is_x86_feature_detected!("avx512bw")),
        ("avx512vl", std::arch::is_x86_feature_detected!("avx512vl")),
    ];
    found.iter().filter(|(_, on)| *on).map(|(name, _)| *name).collect()
}

#[cfg(target_arch = "aarch64")]
fn simd_features() -> Vec<&'static str> {
    let found = [
        ("neon", std::arch::is_aarch64_feature_detected!("neon")),
        ("fp16", std::arch::is_aarch64_feature_detected!("fp16")),
        ("sve", std::arch::is_aarch64_feature_detected!("sve")),
    ];
    found.iter().filter(|(_, on)| *on).map(|(name, _)| *name).collect()
}

#[cfg(not(any(target_arch = "x86_64", target_arch = "aarch64")))]
fn simd_features() -> Vec<&'static str> {
    Vec::new()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_description_names_a_model_and_no_empty_feature() {
        let d = cpu_description();
        assert!(!d.is_empty());
        assert!(!d.ends_with("; "), "{d}");
        #[cfg(all(target_arch = "x86_64", target_os = "linux"))]
        assert!(!d.starts_with("unknown"), "Linux has /proc/cpuinfo: {d}");
    }
}
