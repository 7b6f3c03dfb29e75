//! Dynamic time warping: the reference's state-to-state DTW and DTW between windows.

/// DTW distance of sequences of lengths `n` and `m` under `cost(i, j)`: the cheapest monotone
/// alignment from (0, 0) to (n-1, m-1) with steps (1,0), (0,1), (1,1). Two rows of memory.
pub fn dtw(n: usize, m: usize, cost: impl Fn(usize, usize) -> f64) -> f64 {
    if n == 0 || m == 0 {
        return if n == m { 0.0 } else { f64::INFINITY };
    }
    let mut prev = vec![f64::INFINITY; m];
    let mut row = vec![f64::INFINITY; m];
    for i in 0..n {
        for j in 0..m {
            let best = if i == 0 && j == 0 {
                0.0
            } else {
                let up = if i > 0 { prev[j] } else { f64::INFINITY };
                let left = if j > 0 { row[j - 1] } else { f64::INFINITY };
                let diag = if i > 0 && j > 0 { prev[j - 1] } else { f64::INFINITY };
                up.min(left).min(diag)
            };
            row[j] = cost(i, j) + best;
        }
        std::mem::swap(&mut prev, &mut row);
    }
    prev[m - 1]
}

/// The reference's `dtw`: DTW between the coordinate sequences of two single states (a 3-vector
/// against a 3-vector), cost `|a_i - b_j|`. Its thresholds were tuned on this definition.
pub fn dtw_coordinates(a: &[f32], b: &[f32]) -> f64 {
    const SMALL: usize = 8;
    if a.len() > SMALL || b.len() > SMALL || a.is_empty() || b.is_empty() {
        return dtw(a.len(), b.len(), |i, j| f64::from((a[i] - b[j]).abs()));
    }
    // The common case (3-vectors), checked 50,000 times per check: no allocation.
    let (n, m) = (a.len(), b.len());
    let mut d = [[f64::INFINITY; SMALL]; SMALL];
    for i in 0..n {
        for j in 0..m {
            let best = match (i, j) {
                (0, 0) => 0.0,
                (0, _) => d[0][j - 1],
                (_, 0) => d[i - 1][0],
                _ => d[i - 1][j].min(d[i][j - 1]).min(d[i - 1][j - 1]),
            };
            d[i][j] = f64::from((a[i] - b[j]).abs()) + best;
        }
    }
    d[n - 1][m - 1]
}

/// Euclidean distance of two points.
pub fn euclidean(a: &[f32], b: &[f32]) -> f64 {
    a.iter().zip(b).map(|(x, y)| f64::from(x - y).powi(2)).sum::<f64>().sqrt()
}

/// True DTW between two windows of states, Euclidean cost per pair of states.
pub fn dtw_windows(a: &[Vec<f32>], b: &[Vec<f32>]) -> f64 {
    dtw(a.len(), b.len(), |i, j| euclidean(&a[i], &b[j]))
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    fn brute(a: &[f32], b: &[f32], i: isize, j: isize) -> f64 {
        if i < 0 || j < 0 {
            return f64::INFINITY;
        }
        let c = f64::from((a[i as usize] - b[j as usize]).abs());
        if i == 0 && j == 0 {
            return c;
        }
        c + brute(a, b, i - 1, j).min(brute(a, b, i, j - 1)).min(brute(a, b, i - 1, j - 1))
    }

    #[test]
    fn dtw_equals_the_brute_force_recursion_on_1000_random_pairs() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(9);
        for _ in 0..1000 {
            let (n, m) = (rng.random_range(1..7), rng.random_range(1..7));
            let a: Vec<f32> = (0..n).map(|_| rng.random_range(-1.0..1.0)).collect();
            let b: Vec<f32> = (0..m).map(|_| rng.random_range(-1.0..1.0)).collect();
            let want = brute(&a, &b, n as isize - 1, m as isize - 1);
            assert!((dtw_coordinates(&a, &b) - want).abs() < 1e-9, "{a:?} {b:?}");
        }
    }

    #[test]
    fn identical_and_time_shifted_sequences_have_zero_distance() {
        assert_eq!(dtw_coordinates(&[0.1, 0.2, 0.3], &[0.1, 0.2, 0.3]), 0.0);
        let a: Vec<Vec<f32>> = [0.0, 1.0, 2.0, 3.0].iter().map(|&x| vec![x]).collect();
        let b: Vec<Vec<f32>> = [0.0, 0.0, 1.0, 2.0, 2.0, 3.0].iter().map(|&x| vec![x]).collect();
        assert_eq!(dtw_windows(&a, &b), 0.0);
        assert!(dtw_windows(&a, &b[..3]) > 0.0);
    }
}
