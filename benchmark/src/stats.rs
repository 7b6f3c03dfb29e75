//! Small statistics used by evaluation: the Wilson score interval of a success rate.

/// The 95 % Wilson score interval `(low, high)` of `successes` out of `n` (`(0, 1)` for n = 0).
///
/// Unlike the normal approximation it stays inside [0, 1] and is not degenerate at 0 or n
/// successes, which matters for the small success rates early in training.
pub fn wilson_interval(successes: u64, n: u64) -> (f64, f64) {
    if n == 0 {
        return (0.0, 1.0);
    }
    const Z: f64 = 1.959_963_984_540_054;
    let n = n as f64;
    let p = successes as f64 / n;
    let z2 = Z * Z;
    let denom = 1.0 + z2 / n;
    let centre = (p + z2 / (2.0 * n)) / denom;
    let half = Z * (p * (1.0 - p) / n + z2 / (4.0 * n * n)).sqrt() / denom;
    let low = if successes == 0 { 0.0 } else { (centre - half).max(0.0) };
    let high = if successes as f64 >= n { 1.0 } else { (centre + half).min(1.0) };
    (low, high)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wilson_matches_reference_values() {
        // Reference: 20/100 gives [0.1333, 0.2888] (Wilson 1927; any statistics package).
        let (lo, hi) = wilson_interval(20, 100);
        assert!((lo - 0.1333).abs() < 1e-3 && (hi - 0.2888).abs() < 1e-3, "{lo} {hi}");
        let (lo, hi) = wilson_interval(0, 200);
        assert_eq!(lo, 0.0);
        assert!(hi > 0.0 && hi < 0.03);
        let (lo, hi) = wilson_interval(200, 200);
        assert!(lo > 0.97 && (hi - 1.0).abs() < 1e-12);
    }
}
