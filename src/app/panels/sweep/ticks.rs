//! The heat map's numbers, for people: ticks at round values (1, 2 or 5
//! × a power of ten apart), each written with the digits that spacing
//! needs and no more, and single values to a few significant digits.

/// Round values over an axis's range and how to write them.
#[derive(Debug, PartialEq)]
pub struct Ticks {
    pub values: Vec<f64>,
    /// Decimals (or, in scientific notation, mantissa decimals).
    digits: usize,
    /// Scientific notation, for the whole axis alike.
    sci: bool,
}

impl Ticks {
    /// About `target` round values over `[a, b]` (either order); None for
    /// an empty or non-finite range.
    pub fn over(a: f64, b: f64, target: usize) -> Option<Ticks> {
        let (lo, hi) = (a.min(b), a.max(b));
        let raw = (hi - lo) / target.max(1) as f64;
        if !(raw > 0.0 && raw.is_finite()) {
            return None;
        }
        let mag = 10f64.powf(decade(raw) as f64);
        let step = [1.0, 2.0, 5.0, 10.0]
            .into_iter()
            .map(|m| m * mag)
            .find(|s| *s >= raw * (1.0 - 1e-9))?;
        // A little slack so that 0.1 … 0.3 keeps both ends.
        let (first, last) = ((lo / step - 1e-6).ceil(), (hi / step + 1e-6).floor());
        let values: Vec<f64> = (first as i64..=last as i64)
            .map(|k| k as f64 * step)
            .collect();
        let top = values.iter().fold(step, |m, v| m.max(v.abs()));
        let exp = decade(step);
        let sci = top >= 1e5 || step < 1e-3;
        let digits = if sci {
            (decade(top) - exp).max(0)
        } else {
            (-exp).max(0)
        } as usize;
        Some(Ticks {
            values,
            digits,
            sci,
        })
    }

    /// Tick value `v` as the axis writes it.
    pub fn label(&self, v: f64) -> String {
        let d = self.digits;
        if self.sci {
            format!("{v:.d$e}")
        } else {
            // No "-0.00" for a zero tick.
            format!("{:.d$}", if v.abs() < 1e-12 { 0.0 } else { v })
        }
    }
}

/// The power of ten at or below |v|, robust to 0.1's log10 being a hair
/// under −1.
fn decade(v: f64) -> i32 {
    (v.abs().log10() + 1e-9).floor() as i32
}

/// `v` to `n` significant digits, trailing zeros dropped (a one-cell
/// axis, the colour bar's ends, a cell's values); "—" for none (the
/// colour range before any cell has a value).
pub fn sig(v: f64, n: usize) -> String {
    if !v.is_finite() {
        return "—".to_owned();
    }
    if v == 0.0 {
        return "0".to_owned();
    }
    let exp = decade(v);
    if !(-3..5).contains(&exp) {
        return format!("{v:.p$e}", p = n.saturating_sub(1));
    }
    let d = (n as i32 - 1 - exp).max(0) as usize;
    let s = format!("{v:.d$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_owned()
    } else {
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn labels(a: f64, b: f64, target: usize) -> Vec<String> {
        let t = Ticks::over(a, b, target).unwrap();
        t.values.iter().map(|&v| t.label(v)).collect()
    }

    #[test]
    fn ticks_are_round_and_carry_only_the_digits_their_spacing_needs() {
        assert_eq!(
            labels(0.1, 0.3, 5),
            ["0.10", "0.15", "0.20", "0.25", "0.30"]
        );
        assert_eq!(labels(0.3, 0.1, 2), ["0.1", "0.2", "0.3"]);
        assert_eq!(labels(0.5, 2.0, 4), ["0.5", "1.0", "1.5", "2.0"]);
        assert_eq!(labels(500.0, 2000.0, 4), ["500", "1000", "1500", "2000"]);
        assert_eq!(
            labels(-std::f64::consts::PI, std::f64::consts::PI, 4),
            ["-2", "0", "2"]
        );
        assert_eq!(labels(5e4, 2e5, 4), ["5.0e4", "1.0e5", "1.5e5", "2.0e5"]);
        assert_eq!(labels(0.0004, 0.0016, 3), ["5.0e-4", "1.0e-3", "1.5e-3"]);
        assert!(Ticks::over(1.0, 1.0, 4).is_none());
    }

    #[test]
    fn single_values_keep_a_few_significant_digits() {
        assert_eq!(sig(0.195_833, 3), "0.196");
        assert_eq!(sig(1000.0, 3), "1000");
        assert_eq!(sig(0.5, 3), "0.5");
        assert_eq!(sig(0.000_123_4, 3), "1.23e-4");
        assert_eq!(sig(0.0, 3), "0");
        assert_eq!(sig(f64::INFINITY, 3), "—");
    }
}
