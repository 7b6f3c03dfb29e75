//! Step counts in regime names: `10k`, `2m`, `1500` (formatting is `spp_benchmark::format_steps`,
//! shared with the report's labels; parsing is here).

pub use spp_benchmark::format_steps;

/// Parses `10k`, `2.5k`, `1m`, `1500` and `inf` (never: `u64::MAX`); `None` for anything
/// else or for zero.
pub fn parse_steps(s: &str) -> Option<u64> {
    if s == "inf" {
        return Some(u64::MAX);
    }
    let (num, mult) = match s.as_bytes().last()? {
        b'k' | b'K' => (&s[..s.len() - 1], 1_000.0),
        b'm' | b'M' => (&s[..s.len() - 1], 1_000_000.0),
        _ => (s, 1.0),
    };
    if num.is_empty() || !num.bytes().all(|b| b.is_ascii_digit() || b == b'.') {
        return None;
    }
    let v: f64 = num.parse().ok()?;
    let steps = v * mult;
    (steps >= 1.0 && steps.fract() == 0.0 && steps <= 1e15).then_some(steps as u64)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trips_the_usual_spellings() {
        for (s, n) in [("10k", 10_000), ("1m", 1_000_000), ("2.5k", 2_500), ("1500", 1_500)] {
            assert_eq!(parse_steps(s), Some(n), "{s}");
        }
        assert_eq!(format_steps(10_000), "10k");
        assert_eq!(format_steps(2_500), "2500");
        assert_eq!(format_steps(25_000), "25k");
        assert_eq!(parse_steps("inf"), Some(u64::MAX));
        assert_eq!(format_steps(u64::MAX), "inf", "periodic-inf is reset-free");
        for bad in ["", "k", "0", "-5", "1.5", "ten", "1e3"] {
            assert_eq!(parse_steps(bad), None, "{bad}");
        }
    }
}
