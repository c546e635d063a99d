//! Axis ranges, "nice" tick steps (1/2/5 × 10^k) and tick-label formatting.
//!
//! Everything here is pure arithmetic on `f64`, independent of pixels, so it
//! can be unit-tested exactly.

/// Hard cap on the number of ticks an axis may produce (guards against
/// pathological floating-point input).
const MAX_TICKS: usize = 200;

/// One laid-out axis: the visible data interval, the tick positions and their
/// formatted labels.
#[derive(Debug, Clone, PartialEq)]
pub struct Axis {
    /// Lower end of the visible data interval.
    pub lo: f64,
    /// Upper end of the visible data interval.
    pub hi: f64,
    /// Distance between neighbouring ticks (a 1/2/5 × 10^k number).
    pub step: f64,
    /// Tick positions in data units, ascending, all inside `[lo, hi]`.
    pub ticks: Vec<f64>,
    /// Formatted tick labels (ASCII; `-` for minus), one per tick.
    pub labels: Vec<String>,
}

/// Smallest number of the form {1, 2, 5} × 10^k that is ≥ `raw`.
///
/// Returns 1.0 for non-finite or non-positive input.
pub fn nice_step(raw: f64) -> f64 {
    if !(raw.is_finite() && raw > 0.0) {
        return 1.0;
    }
    let exp = raw.log10().floor();
    let mag = 10f64.powf(exp);
    if !(mag.is_finite() && mag > 0.0) {
        return raw;
    }
    let norm = raw / mag;
    let m = if norm <= 1.0 + 1e-9 {
        1.0
    } else if norm <= 2.0 + 1e-9 {
        2.0
    } else if norm <= 5.0 + 1e-9 {
        5.0
    } else {
        10.0
    };
    let step = m * mag;
    if step.is_finite() {
        step
    } else {
        raw
    }
}

/// The nice step just below `step` (10 → 5 → 2 → 1 → 0.5 …).
fn smaller_nice_step(step: f64) -> f64 {
    let mag = 10f64.powf(step.log10().floor());
    let m = (step / mag).round();
    if m >= 5.0 {
        2.0 * mag
    } else if m >= 2.0 {
        mag
    } else {
        0.5 * mag
    }
}

/// Finite minimum and maximum of `values`, or `None` if there is no finite
/// value at all.
pub fn finite_extent<I: IntoIterator<Item = f64>>(values: I) -> Option<(f64, f64)> {
    let mut ext: Option<(f64, f64)> = None;
    for v in values {
        if v.is_finite() {
            ext = Some(match ext {
                None => (v, v),
                Some((lo, hi)) => (lo.min(v), hi.max(v)),
            });
        }
    }
    ext
}

/// Turns a possibly degenerate interval into one with positive width:
/// swaps reversed ends and widens a (numerically) single value by ±10 %
/// of its magnitude, or ±1 around zero.
pub fn widen_degenerate(lo: f64, hi: f64) -> (f64, f64) {
    // Only reachable through overflowing arithmetic on extreme data.
    let lo = if lo.is_nan() { -1.0 } else { lo.max(-f64::MAX) };
    let hi = if hi.is_nan() { 1.0 } else { hi.min(f64::MAX) };
    let (lo, hi) = if lo <= hi { (lo, hi) } else { (hi, lo) };
    let scale = lo.abs().max(hi.abs());
    // Half the span: finite even for ±f64::MAX.
    let half_span = hi * 0.5 - lo * 0.5;
    if half_span > scale * 0.5e-12 && half_span > f64::MIN_POSITIVE {
        return (lo, hi);
    }
    let c = lo * 0.5 + hi * 0.5;
    let d = if c == 0.0 { 1.0 } else { c.abs() * 0.1 };
    (c - d, c + d)
}

/// Builds an axis for the data interval `[lo, hi]` with about `target`
/// intervals between ticks.
///
/// With `round_out` the interval is extended outwards to the neighbouring
/// multiples of the step (the usual automatic range); without it the interval
/// is kept exactly (explicit ranges, equal-aspect views) and only the ticks
/// that fall inside it are produced.
pub fn make_axis(lo: f64, hi: f64, target: usize, round_out: bool) -> Axis {
    let (lo, hi) = widen_degenerate(lo, hi);
    let target = target.max(1) as f64;
    let span = hi - lo;
    if !span.is_finite() {
        // Values near ±f64::MAX: no sensible ticks, but never panic.
        return Axis {
            lo,
            hi,
            step: f64::INFINITY,
            ticks: vec![lo, hi],
            labels: format_ticks(&[lo, hi], (hi / 2.0 - lo / 2.0).abs()),
        };
    }
    let mut step = nice_step(span / target);
    let (lo, hi) = if round_out {
        let round = |step: f64| {
            let a = (lo / step + 1e-9).floor() * step;
            let b = (hi / step - 1e-9).ceil() * step;
            if a.is_finite() && b.is_finite() && a < b {
                (a.min(lo), b.max(hi))
            } else {
                (lo, hi)
            }
        };
        let (mut a, mut b) = round(step);
        // Rounding out to a coarse step can waste much of the axis
        // (data 0..35 → 0..40).  Then take the next finer step if that
        // does not produce many more ticks than asked for.
        if (b - a) > 1.1 * span {
            let finer = smaller_nice_step(step);
            let (fa, fb) = round(finer);
            if fb - fa < (b - a) * (1.0 - 1e-9) && (fb - fa) / finer <= target + 1.5 {
                (step, a, b) = (finer, fa, fb);
            }
        }
        (a, b)
    } else {
        (lo, hi)
    };
    axis_with_step(lo, hi, step)
}

/// The axis over exactly `[lo, hi]` with ticks at the multiples of `step`
/// inside it.
pub fn axis_with_step(lo: f64, hi: f64, step: f64) -> Axis {
    let k0 = (lo / step - 1e-9).ceil();
    let k1 = (hi / step + 1e-9).floor();
    let mut ticks = Vec::new();
    if k0.is_finite() && k1.is_finite() && k1 >= k0 && k1 - k0 < MAX_TICKS as f64 {
        // Integer loop: `k += 1.0` would stall for huge `k`.
        for i in 0..=(k1 - k0) as usize {
            let mut t = (k0 + i as f64) * step;
            if t.abs() < step * 1e-9 {
                t = 0.0;
            }
            let t = t.max(lo).min(hi);
            if ticks.last().is_none_or(|&p| t > p) {
                ticks.push(t);
            }
        }
    }
    let labels = format_ticks(&ticks, step);
    Axis {
        lo,
        hi,
        step,
        ticks,
        labels,
    }
}

/// Number of decimals needed to show multiples of `step` exactly.
fn decimals_for(step: f64) -> usize {
    if !(step.is_finite() && step > 0.0) {
        return 0;
    }
    let mut v = step;
    for d in 0..15 {
        if v >= 0.5 && (v - v.round()).abs() <= 1e-6 * v {
            return d;
        }
        v *= 10.0;
    }
    15
}

/// Formats tick values that are multiples of `step`.
///
/// Plain decimal notation is used when the largest magnitude is in
/// `[1e-4, 1e6)`, with the same number of decimals on all labels; otherwise
/// each label gets scientific notation with just the mantissa digits the step
/// needs, e.g. `5e-6`, `1.5e-5`, `2e7`.  Zero is always `0`.
pub fn format_ticks(ticks: &[f64], step: f64) -> Vec<String> {
    let max_abs = ticks
        .iter()
        .filter(|t| t.is_finite())
        .fold(0.0f64, |m, t| m.max(t.abs()));
    if max_abs == 0.0 {
        return ticks.iter().map(|_| "0".to_string()).collect();
    }
    let sci = !(1e-4..1e6).contains(&max_abs);
    if !sci {
        let d = decimals_for(step);
        return ticks
            .iter()
            .map(|&t| {
                let s = format!("{t:.d$}");
                clean_negative_zero(s)
            })
            .collect();
    }
    ticks
        .iter()
        .map(|&t| {
            if t == 0.0 || !t.is_finite() || t.abs() < step * 1e-9 {
                return "0".to_string();
            }
            let mut e = t.abs().log10().floor();
            let mut d = decimals_for(step / 10f64.powf(e));
            let mut s = format!("{:.d$}", t / 10f64.powf(e));
            // 9.99… may round up to 10.0: renormalise.
            if s.trim_start_matches('-').starts_with("10") {
                e += 1.0;
                d = decimals_for(step / 10f64.powf(e));
                s = format!("{:.d$}", t / 10f64.powf(e));
            }
            format!("{}e{}", clean_negative_zero(s), e as i64)
        })
        .collect()
}

/// `-0.00` → `0.00`.
fn clean_negative_zero(s: String) -> String {
    if s.starts_with('-') && s[1..].chars().all(|c| c == '0' || c == '.') {
        s[1..].to_string()
    } else {
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nice_steps_are_1_2_5() {
        assert_eq!(nice_step(0.7), 1.0);
        assert_eq!(nice_step(1.0), 1.0);
        assert_eq!(nice_step(1.3), 2.0);
        assert_eq!(nice_step(2.0), 2.0);
        assert_eq!(nice_step(3.1), 5.0);
        assert_eq!(nice_step(7.0), 10.0);
        assert_eq!(nice_step(42.0), 50.0);
        assert!((nice_step(0.013) - 0.02).abs() < 1e-15);
        assert!((nice_step(0.0041) - 0.005).abs() < 1e-15);
        assert_eq!(nice_step(0.0), 1.0);
        assert_eq!(nice_step(f64::NAN), 1.0);
        assert_eq!(nice_step(-3.0), 1.0);
    }

    #[test]
    fn smaller_steps() {
        assert_eq!(smaller_nice_step(10.0), 5.0);
        assert_eq!(smaller_nice_step(5.0), 2.0);
        assert_eq!(smaller_nice_step(2.0), 1.0);
        assert_eq!(smaller_nice_step(1.0), 0.5);
        assert!((smaller_nice_step(0.1) - 0.05).abs() < 1e-15);
    }

    #[test]
    fn auto_range_prefers_tight_fit() {
        // Step 10 would give 0..40; step 5 fits 0..35 with 7 intervals.
        let a = make_axis(0.0, 35.0, 6, true);
        assert_eq!((a.lo, a.hi, a.step), (0.0, 35.0, 5.0));
        let a = make_axis(0.0, 10.5, 2, true);
        assert_eq!((a.lo, a.hi, a.step), (0.0, 15.0, 5.0));
        // Not at the price of far too many ticks (5..25 would need 4).
        let a = make_axis(6.0, 24.0, 2, true);
        assert_eq!((a.lo, a.hi, a.step), (0.0, 30.0, 10.0));
        // Nor when the finer step is not tighter.
        let a = make_axis(-0.93, 0.41, 5, true);
        assert_eq!(a.step, 0.5);
    }

    #[test]
    fn auto_range_rounds_out_to_ticks() {
        let a = make_axis(0.0, 34.99, 6, true);
        assert_eq!((a.lo, a.hi), (0.0, 35.0));
        assert_eq!(a.step, 5.0);
        assert_eq!(a.ticks, vec![0.0, 5.0, 10.0, 15.0, 20.0, 25.0, 30.0, 35.0]);
        assert_eq!(a.labels[1], "5");

        let a = make_axis(-0.93, 0.41, 5, true);
        assert!((a.step - 0.5).abs() < 1e-15);
        assert!((a.lo + 1.0).abs() < 1e-12 && (a.hi - 0.5).abs() < 1e-12);
        assert_eq!(a.labels, vec!["-1.0", "-0.5", "0.0", "0.5"]);
    }

    #[test]
    fn exact_range_keeps_bounds() {
        let a = make_axis(-1.7, 2.3, 4, false);
        assert_eq!((a.lo, a.hi), (-1.7, 2.3));
        assert_eq!(a.step, 1.0);
        assert_eq!(a.ticks, vec![-1.0, 0.0, 1.0, 2.0]);
        for t in &a.ticks {
            assert!(*t >= a.lo && *t <= a.hi);
        }
    }

    #[test]
    fn tick_values_are_clean() {
        let a = make_axis(0.0, 0.7, 7, true);
        assert_eq!(a.labels, vec!["0.0", "0.1", "0.2", "0.3", "0.4", "0.5", "0.6", "0.7"]);
        // No -0 label around zero.
        let a = make_axis(-0.3, 0.3, 6, true);
        assert!(a.labels.contains(&"0.0".to_string()));
        assert!(!a.labels.iter().any(|l| l == "-0.0"));
    }

    #[test]
    fn degenerate_ranges_are_widened() {
        assert_eq!(widen_degenerate(0.0, 0.0), (-1.0, 1.0));
        assert_eq!(widen_degenerate(5.0, 5.0), (4.5, 5.5));
        assert_eq!(widen_degenerate(3.0, 1.0), (1.0, 3.0));
        assert_eq!(widen_degenerate(f64::NAN, f64::NAN), (-1.0, 1.0));
        assert_eq!(
            widen_degenerate(f64::NEG_INFINITY, f64::INFINITY),
            (-f64::MAX, f64::MAX)
        );
        let a = make_axis(0.0, 0.0, 4, true);
        assert!(a.lo < 0.0 && a.hi > 0.0);
        assert!(a.ticks.contains(&0.0));
        let a = make_axis(-9.81, -9.81, 4, true);
        assert!(a.lo < -9.81 && a.hi > -9.81 && a.ticks.len() >= 2);
    }

    #[test]
    fn formatting_small_and_large_numbers() {
        assert_eq!(
            format_ticks(&[0.0, 0.0005, 0.001], 0.0005),
            vec!["0.0000", "0.0005", "0.0010"]
        );
        assert_eq!(format_ticks(&[0.0, 2e-5, 4e-5], 2e-5), vec!["0", "2e-5", "4e-5"]);
        assert_eq!(format_ticks(&[-5e-6, 0.0, 5e-6], 5e-6), vec!["-5e-6", "0", "5e-6"]);
        assert_eq!(
            format_ticks(&[0.0, 2.5e-5, 5e-5], 2.5e-5),
            vec!["0", "2.5e-5", "5.0e-5"]
        );
        assert_eq!(
            format_ticks(&[0.0, 5e-6, 1e-5, 1.5e-5], 5e-6),
            vec!["0", "5e-6", "1.0e-5", "1.5e-5"]
        );
        assert_eq!(
            format_ticks(&[0.0, 2e-8, 4e-8, 6e-8, 8e-8, 1e-7], 2e-8),
            vec!["0", "2e-8", "4e-8", "6e-8", "8e-8", "1.0e-7"]
        );
        assert_eq!(format_ticks(&[0.0, 2e6, 4e6], 2e6), vec!["0", "2e6", "4e6"]);
        assert_eq!(
            format_ticks(&[1000.0, 1500.0, 2000.0], 500.0),
            vec!["1000", "1500", "2000"]
        );
        assert_eq!(format_ticks(&[0.0, 0.0], 1.0), vec!["0", "0"]);
    }

    #[test]
    fn tiny_span_on_large_offset() {
        let a = make_axis(1.0, 1.0 + 1e-6, 4, true);
        assert!(a.ticks.len() >= 2);
        let unique: std::collections::BTreeSet<_> = a.labels.iter().collect();
        assert_eq!(unique.len(), a.labels.len(), "labels must differ: {a:?}");
    }

    #[test]
    fn huge_offsets_terminate() {
        let a = axis_with_step(1e300, 1e300 * (1.0 + 1e-15), 1e285);
        assert!(a.ticks.windows(2).all(|w| w[0] < w[1]));
        let a = make_axis(1e300, 1e300 * (1.0 + 1e-15), 5, true);
        assert_eq!(a.ticks.len(), a.labels.len());
    }

    #[test]
    fn extreme_values_do_not_panic() {
        let a = make_axis(-f64::MAX, f64::MAX, 5, true);
        assert_eq!(a.ticks.len(), a.labels.len());
        let a = make_axis(1e-300, 2e-300, 5, true);
        assert_eq!(a.ticks.len(), a.labels.len());
        let a = make_axis(f64::MIN_POSITIVE, f64::MIN_POSITIVE, 5, true);
        assert_eq!(a.ticks.len(), a.labels.len());
        assert_eq!(finite_extent([f64::NAN, f64::INFINITY]), None);
        assert_eq!(finite_extent([f64::NAN, 2.0, -1.0]), Some((-1.0, 2.0)));
    }
}
