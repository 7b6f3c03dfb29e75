//! Step counts as names spell them: `10k`, `2m`, `1500`, `inf` (regime names such as
//! `periodic-10k`, report labels such as `episodic [3m steps]`).

/// Formats a step count (`10000` -> `10k`, `3000000` -> `3m`, `u64::MAX` -> `inf`).
pub fn format_steps(n: u64) -> String {
    if n == u64::MAX {
        "inf".into()
    } else if n >= 1_000_000 && n.is_multiple_of(1_000_000) {
        format!("{}m", n / 1_000_000)
    } else if n >= 1000 && n.is_multiple_of(1000) {
        format!("{}k", n / 1000)
    } else {
        n.to_string()
    }
}
