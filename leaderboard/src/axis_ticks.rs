//! Tick positions and labels of the success plots' x axes, shared by the PNG/SVG figures of
//! `report` and the site's curves: whole decades of resets (with 2x and 5x over a short range),
//! labelled as whole numbers, and round numbers of env steps labelled `500k`, `1.5M`.

/// An integer with thousands separators (`1,333`).
pub fn thousands(n: u64) -> String {
    let digits = n.to_string();
    let mut out = String::new();
    for (i, c) in digits.chars().enumerate() {
        if i > 0 && (digits.len() - i).is_multiple_of(3) {
            out.push(',');
        }
        out.push(c);
    }
    out
}

/// The decades `[10^lo, 10^hi]` that hold `xs` (positive values; resets of 0 sit at the left
/// edge), and the ticks inside: each decade, and 2x and 5x when the range spans at most two
/// decades.
pub fn reset_ticks(xs: &[f64]) -> (f64, f64, Vec<(f64, String)>) {
    let max = xs.iter().copied().fold(0.0f64, f64::max);
    let min = xs.iter().copied().filter(|&x| x > 0.0).fold(f64::INFINITY, f64::min);
    let lo = if min.is_finite() { min.log10().floor().max(0.0) } else { 0.0 };
    let hi = max.max(1.0).log10().ceil().max(lo + 1.0);
    let steps: &[u64] = if hi - lo <= 2.0 { &[1, 2, 5] } else { &[1] };
    let mut ticks = Vec::new();
    for p in lo as u32..=hi as u32 {
        for &m in steps {
            let v = m * 10u64.pow(p);
            if (v as f64) <= 10f64.powf(hi) {
                ticks.push((v as f64, thousands(v)));
            }
        }
    }
    (10f64.powf(lo), 10f64.powf(hi), ticks)
}

/// `[0, top]` with about five round steps holding `xs`, and its ticks.
pub fn step_ticks(xs: &[f64]) -> (f64, f64, Vec<(f64, String)>) {
    let top = xs.iter().copied().fold(0.0f64, f64::max).max(1.0);
    let raw = top / 5.0;
    let mag = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 2.5, 5.0, 10.0].iter().map(|m| m * mag).find(|&s| s >= raw);
    let step = step.unwrap_or(10.0 * mag);
    let n = (top / step).ceil() as u64;
    let ticks = (0..=n).map(|i| (i as f64 * step, short(i as f64 * step))).collect();
    (0.0, n as f64 * step, ticks)
}

/// `1.5M`, `500k`, `40`.
pub fn short(v: f64) -> String {
    let trim = |x: f64| {
        let s = format!("{x:.2}");
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    };
    if v >= 1e6 {
        format!("{}M", trim(v / 1e6))
    } else if v >= 1e3 {
        format!("{}k", trim(v / 1e3))
    } else {
        trim(v)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn labels(t: &[(f64, String)]) -> Vec<&str> {
        t.iter().map(|(_, l)| l.as_str()).collect()
    }

    #[test]
    fn reset_ticks_are_whole_numbers_and_step_ticks_round() {
        let (lo, hi, t) = reset_ticks(&[16.0, 2345.0]);
        assert_eq!((lo, hi), (10.0, 10_000.0));
        assert_eq!(labels(&t), ["10", "100", "1,000", "10,000"]);
        let (_, _, t) = reset_ticks(&[600.0, 900.0]);
        assert_eq!(labels(&t), ["100", "200", "500", "1,000"]);
        let (_, hi, t) = step_ticks(&[0.0, 5_000_000.0]);
        assert_eq!(hi, 5_000_000.0);
        assert_eq!(t[1].1, "1M");
        assert_eq!(short(2_500_000.0), "2.5M");
        assert_eq!(short(500_000.0), "500k");
        assert_eq!(thousands(1_234_567), "1,234,567");
    }
}
