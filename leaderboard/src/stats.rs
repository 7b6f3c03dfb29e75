//! Statistics over seeds: mean with min/max (the paper's style, fine for 3 seeds) and, from 5
//! seeds up, the interquartile mean with a 95 % bootstrap interval (the rliable method).

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Seeds from which the IQM and its bootstrap interval replace mean and min/max.
pub const IQM_MIN_SEEDS: usize = 5;
/// Bootstrap resamples.
pub const BOOTSTRAP_SAMPLES: usize = 2000;

/// A point estimate with an uncertainty band.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Estimate {
    /// Mean (fewer than 5 seeds) or IQM.
    pub value: f64,
    /// Lower edge: min over seeds, or the 2.5 % bootstrap quantile.
    pub low: f64,
    /// Upper edge: max over seeds, or the 97.5 % bootstrap quantile.
    pub high: f64,
    /// Seeds.
    pub n: usize,
    /// Whether `value` is an IQM with a bootstrap interval.
    pub iqm: bool,
}

/// Interquartile mean: the mean of the middle 50 % of the values, with fractional weights for
/// the values straddling the quartiles (scipy's `trim_mean(x, 0.25)` for multiples of 4).
pub fn iqm(values: &[f64]) -> f64 {
    let mut v = values.to_vec();
    v.sort_by(f64::total_cmp);
    let n = v.len() as f64;
    let (lo, hi) = (n * 0.25, n * 0.75);
    let mut total = 0.0;
    for (i, x) in v.iter().enumerate() {
        // The part of [i, i+1) that lies inside [lo, hi).
        let w = ((i as f64 + 1.0).min(hi) - (i as f64).max(lo)).max(0.0);
        total += w * x;
    }
    total / (hi - lo)
}

/// Mean and min/max, or IQM and a seeded 95 % percentile-bootstrap interval over the seeds.
pub fn estimate(values: &[f64], seed: u64) -> Option<Estimate> {
    if values.is_empty() {
        return None;
    }
    let n = values.len();
    if n < IQM_MIN_SEEDS {
        let mean = values.iter().sum::<f64>() / n as f64;
        let low = values.iter().copied().fold(f64::INFINITY, f64::min);
        let high = values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        return Some(Estimate { value: mean, low, high, n, iqm: false });
    }
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut boot: Vec<f64> = (0..BOOTSTRAP_SAMPLES)
        .map(|_| {
            let sample: Vec<f64> = (0..n).map(|_| values[rng.random_range(0..n)]).collect();
            iqm(&sample)
        })
        .collect();
    boot.sort_by(f64::total_cmp);
    let q = |p: f64| boot[((boot.len() - 1) as f64 * p).round() as usize];
    Some(Estimate { value: iqm(values), low: q(0.025), high: q(0.975), n, iqm: true })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn iqm_matches_hand_computed_values() {
        // 8 values: the middle four are 3, 4, 5, 6.
        assert!((iqm(&[1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 100.0]) - 4.5).abs() < 1e-12);
        // 5 values: quartiles at 1.25 and 3.75: 0.75*b + c + 0.75*d over 2.5.
        let v = [10.0, 1.0, 2.0, 3.0, 0.0];
        assert!((iqm(&v) - (0.75 * 1.0 + 2.0 + 0.75 * 3.0) / 2.5).abs() < 1e-12);
        assert_eq!(iqm(&[7.0; 6]), 7.0);
    }

    #[test]
    fn few_seeds_give_mean_and_range_many_give_a_seeded_bootstrap() {
        let e = estimate(&[0.2, 0.4, 0.9], 1).unwrap();
        assert!(!e.iqm && (e.value - 0.5).abs() < 1e-12 && e.low == 0.2 && e.high == 0.9);
        let v = [0.1, 0.2, 0.3, 0.4, 0.5, 0.6];
        let a = estimate(&v, 7).unwrap();
        assert_eq!(a, estimate(&v, 7).unwrap(), "seeded: the same inputs give the same band");
        assert!(a.iqm && a.low <= a.value && a.value <= a.high && a.low >= 0.1 && a.high <= 0.6);
        assert!(estimate(&[], 0).is_none());
    }
}
