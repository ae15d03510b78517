//! Where a run leaves what the paper's proof covers, as time intervals the
//! panels shade: V rising (eq. 17 promises V̇ = −Kσ² ≤ 0 for the continuous
//! controller with exact measurements; sampling, noise and saturation break
//! it), and k̂_e held at a bound of its projection (law (22) with the floor
//! and ceiling of `Params::k_hat_bounds`).

use std::ops::Range;

/// How much V must rise between two rows, relative to its largest value, to
/// be marked: the continuous controller at ode45's tolerances rises by at
/// most 1.4e-9 of V's largest value (integration error, trial B), a 4 ms
/// sampled controller by up to 9e-3.
pub const LYAPUNOV_RISE_TOLERANCE: f64 = 1e-6;

/// The intervals `[t_i, t_{i+1}]` where `values` rise by more than
/// `relative` × the largest magnitude, adjacent ones merged.
pub fn rising_intervals(t: &[f64], values: &[f64], relative: f64) -> Vec<Range<f64>> {
    let scale = values
        .iter()
        .filter(|v| v.is_finite())
        .fold(0.0_f64, |m, v| m.max(v.abs()));
    let threshold = relative * scale;
    let mut intervals: Vec<Range<f64>> = Vec::new();
    for (i, pair) in values.windows(2).enumerate() {
        // A NaN is not a rise to mark; the run that made it failed anyway.
        if pair[1] - pair[0] > threshold {
            push_merged(&mut intervals, t[i]..t[i + 1]);
        }
    }
    intervals
}

/// The intervals where `values` sit at `bound` (within 1e-12 of its
/// magnitude): a projection holding the estimate. An infinite bound (no
/// ceiling) holds nothing.
pub fn held_intervals(t: &[f64], values: &[f64], bound: f64) -> Vec<Range<f64>> {
    if !bound.is_finite() {
        return Vec::new();
    }
    let tolerance = 1e-12 * bound.abs().max(f64::MIN_POSITIVE);
    let held = |v: f64| (v - bound).abs() <= tolerance;
    let mut intervals: Vec<Range<f64>> = Vec::new();
    for (i, &value) in values.iter().enumerate().take(t.len()) {
        if held(value) {
            // From this row to the next one (a lone row gets the width up to its neighbour).
            let end = t.get(i + 1).copied().unwrap_or(t[i]);
            push_merged(&mut intervals, t[i]..end);
        }
    }
    intervals
}

fn push_merged(intervals: &mut Vec<Range<f64>>, next: Range<f64>) {
    match intervals.last_mut() {
        Some(last) if next.start <= last.end => last.end = last.end.max(next.end),
        _ => intervals.push(next),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rises_above_the_tolerance_are_marked_and_merged() {
        let t = [0.0, 1.0, 2.0, 3.0, 4.0, 5.0];
        let v = [10.0, 9.0, 9.5, 9.8, 9.0, 9.0 + 1e-9];
        assert_eq!(rising_intervals(&t, &v, 1e-6), vec![1.0..3.0]);
        assert!(rising_intervals(&t, &[3.0, 2.0, 1.0, 1.0, 0.5, 0.0], 1e-6).is_empty());
        assert!(rising_intervals(&[], &[], 1e-6).is_empty());
        assert!(rising_intervals(&t[..2], &[1.0, f64::NAN], 1e-6).is_empty());
    }

    #[test]
    fn rows_at_the_bound_are_held_intervals() {
        let t = [0.0, 1.0, 2.0, 3.0, 4.0];
        let k = [5.0, 1.0, 1.0, 2.0, 1.0];
        assert_eq!(held_intervals(&t, &k, 1.0), vec![1.0..3.0, 4.0..4.0]);
        assert!(held_intervals(&t, &[2.0; 5], 1.0).is_empty());
        assert!(held_intervals(&t, &[f64::INFINITY; 5], f64::INFINITY).is_empty());
    }
}
