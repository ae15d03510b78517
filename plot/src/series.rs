//! Pure helpers for the plots: decimation, axis ranges and tick labels.

use std::ops::Range;

/// Reduces `(t, y)` to at most about two points per pixel column, keeping
/// each column's minimum and maximum in time order, so peaks and the
/// integrator's wiggles survive while canvas calls drop from thousands per
/// series to a few hundred. `out` is cleared and reused (no allocation once
/// it has grown).
pub fn decimate_into(t: &[f64], y: &[f64], columns: usize, out: &mut Vec<(f64, f64)>) {
    decimate_reach_into(t, y, (y, y), columns, out);
}

/// [`decimate_into`] for rows that also carry the least and the greatest
/// value reached since the row before (`low[i] ≤ y[i] ≤ high[i]`, as
/// [`forcetrack_core::Reach`] holds them): each pixel column keeps the
/// least `low` and the greatest `high` of its rows, and where rows are few,
/// a row's reach is drawn as a vertical stroke at its time before the row's
/// own value. A spike between rows is then drawn, at most one row late.
#[inline(never)]
pub fn decimate_reach_into(
    t: &[f64],
    y: &[f64],
    (low, high): (&[f64], &[f64]),
    columns: usize,
    out: &mut Vec<(f64, f64)>,
) {
    out.clear();
    let len = t.len().min(y.len()).min(low.len()).min(high.len());
    if len == 0 {
        return;
    }
    let columns = columns.max(1);
    if len <= 2 * columns {
        for i in 0..len {
            if high[i] > y[i] {
                out.push((t[i], high[i]));
            }
            if low[i] < y[i] {
                out.push((t[i], low[i]));
            }
            out.push((t[i], y[i]));
        }
        return;
    }
    out.push((t[0], y[0]));
    for column in 0..columns {
        let start = column * len / columns;
        let end = ((column + 1) * len / columns).min(len);
        if start >= end {
            continue;
        }
        let (mut lowest, mut highest) = (start, start);
        for i in start..end {
            if low[i] < low[lowest] {
                lowest = i;
            }
            if high[i] > high[highest] {
                highest = i;
            }
        }
        if lowest == highest {
            out.push((t[highest], high[highest]));
            if low[lowest] != high[highest] {
                out.push((t[lowest], low[lowest]));
            }
        } else {
            let value = |i: usize| if i == lowest { low[i] } else { high[i] };
            let (first, second) = (lowest.min(highest), lowest.max(highest));
            out.push((t[first], value(first)));
            out.push((t[second], value(second)));
        }
    }
    out.push((t[len - 1], y[len - 1]));
}

/// Scratch of [`simplify_into`], reused between calls.
#[derive(Debug, Default)]
pub struct SimplifyScratch {
    keep: Vec<bool>,
    spans: Vec<(usize, usize)>,
}

/// Keeps the points of the polyline `pixels` (device pixels) that deviate
/// from the chord of their neighbours kept by more than `tolerance`
/// (Ramer–Douglas–Peucker): a smooth stretch needs a few points, not two per
/// pixel column, while every kink and peak stays. Both ends are always kept.
/// `out` is cleared and reused.
pub fn simplify_into(
    pixels: &[(f64, f64)],
    tolerance: f64,
    scratch: &mut SimplifyScratch,
    out: &mut Vec<(f64, f64)>,
) {
    out.clear();
    let len = pixels.len();
    if len <= 2 {
        out.extend_from_slice(pixels);
        return;
    }
    scratch.keep.clear();
    scratch.keep.resize(len, false);
    scratch.keep[0] = true;
    scratch.keep[len - 1] = true;
    scratch.spans.clear();
    scratch.spans.push((0, len - 1));
    while let Some((first, last)) = scratch.spans.pop() {
        if last <= first + 1 {
            continue;
        }
        let (a, b) = (pixels[first], pixels[last]);
        let (dx, dy) = (b.0 - a.0, b.1 - a.1);
        let chord = dx.hypot(dy);
        let mut farthest = (0.0, first);
        for (i, p) in pixels.iter().enumerate().take(last).skip(first + 1) {
            let distance = if chord > 0.0 {
                ((p.0 - a.0) * dy - (p.1 - a.1) * dx).abs() / chord
            } else {
                (p.0 - a.0).hypot(p.1 - a.1)
            };
            if distance > farthest.0 {
                farthest = (distance, i);
            }
        }
        if farthest.0 > tolerance && farthest.1 > first {
            scratch.keep[farthest.1] = true;
            scratch.spans.push((first, farthest.1));
            scratch.spans.push((farthest.1, last));
        }
    }
    out.extend(
        pixels
            .iter()
            .zip(&scratch.keep)
            .filter(|(_, keep)| **keep)
            .map(|(point, _)| *point),
    );
}

/// A linear axis range covering every finite value of every series, with a
/// small margin so curves do not touch the frame. A flat series gets a
/// visible band around its value.
pub fn padded_range<'a>(series: impl IntoIterator<Item = &'a [f64]>) -> Range<f64> {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for values in series {
        // Comparisons, not `f64::min`/`max`: those carry NaN handling that
        // wasm32 has no instruction for (NaN is filtered out already).
        for &value in values.iter().filter(|v| v.is_finite()) {
            if value < lo {
                lo = value;
            }
            if value > hi {
                hi = value;
            }
        }
    }
    if lo > hi {
        return 0.0..1.0;
    }
    let span = hi - lo;
    let pad = if span > 1e-12 * hi.abs().max(lo.abs()) {
        0.06 * span
    } else {
        (0.05 * hi.abs()).max(1e-9)
    };
    (lo - pad)..(hi + pad)
}

/// The largest magnitude an axis's end may have: a quarter of the largest
/// double, so that its span and a margin around it stay finite.
const AXIS_LIMIT: f64 = f64::MAX / 4.0;

/// Below this span relative to its largest end a linear axis is one value:
/// its ticks could not be told apart (plotters would step by less than the
/// spacing of doubles there).
const RESOLVED_SPAN: f64 = 1e-9;

/// A linear range plotters can put ticks on, from any two ends: finite
/// (±∞ and huge ends at ± a quarter of the largest double; a NaN end
/// replaced by the other, 0..1 when both are NaN), ascending, and wide
/// enough to resolve (a range of one value, or a few ulps, becomes a band
/// of ±5 % around it, at least ±1e-9, as [`padded_range`] gives a flat
/// series).
pub fn axis_range(range: Range<f64>) -> Range<f64> {
    let limit = |v: f64| v.clamp(-AXIS_LIMIT, AXIS_LIMIT);
    let (a, b) = match (range.start.is_nan(), range.end.is_nan()) {
        (true, true) => return 0.0..1.0,
        (true, false) => (range.end, range.end),
        (false, true) => (range.start, range.start),
        (false, false) => (range.start, range.end),
    };
    let (lo, hi) = if a <= b {
        (limit(a), limit(b))
    } else {
        (limit(b), limit(a))
    };
    if hi - lo > RESOLVED_SPAN * lo.abs().max(hi.abs()) {
        return lo..hi;
    }
    let centre = lo / 2.0 + hi / 2.0;
    let half = (0.05 * centre.abs()).max(1e-9);
    (centre - half)..(centre + half)
}

/// A logarithmic axis range from the decade below the smallest positive value
/// of every series to the decade above the largest, at most `max_decades` deep (so a value
/// that reaches 1e-30 does not squash the interesting part).
pub fn decade_range<'a>(
    series: impl IntoIterator<Item = &'a [f64]>,
    max_decades: i32,
) -> Range<f64> {
    let positive = series
        .into_iter()
        .flatten()
        .copied()
        .filter(|v| v.is_finite() && *v > 0.0);
    let (lo, hi) = positive.fold((f64::INFINITY, 0.0_f64), |(lo, hi), v| {
        (lo.min(v), hi.max(v))
    });
    if hi <= 0.0 {
        return 1e-12..1.0;
    }
    let top = hi.log10().ceil() as i32;
    let top = if 10f64.powi(top) == hi { top + 1 } else { top };
    let bottom = (lo.log10().floor() as i32)
        .max(top - max_decades)
        .min(top - 1);
    10f64.powi(bottom)..10f64.powi(top)
}

/// The decades of a log axis over every series, as exponents of ten
/// (`bottom..top`, whole numbers): [`decade_range`]'s decades, at least
/// `min_decades` deep, each end's power of ten a normal double (10⁻³⁰⁷ to
/// 10³⁰⁸), so that the axis is finite and has `top − bottom + 1` labels.
pub fn decade_axis<'a>(
    series: impl IntoIterator<Item = &'a [f64]>,
    max_decades: i32,
    min_decades: i32,
) -> Range<f64> {
    const LOWEST: f64 = -307.0;
    const HIGHEST: f64 = 308.0;
    let decades = decade_range(series, max_decades);
    let span = f64::from(min_decades.max(1));
    // log10 of a subnormal or 0 start is below −307 or −∞; of an ∞ end, ∞.
    let top = decades.end.log10().round().max(LOWEST + span).min(HIGHEST);
    let bottom = decades.start.log10().round().max(LOWEST).min(top - span);
    bottom..top
}

/// Decimals that tell apart tick labels about `range / ticks` apart.
pub fn tick_decimals(range: &Range<f64>, ticks: usize) -> usize {
    let step = (range.end - range.start).abs() / ticks.max(1) as f64;
    if !step.is_finite() || step <= 0.0 {
        return 2;
    }
    (-step.log10().floor()).clamp(0.0, 9.0) as usize
}

/// A tick label with fixed decimals; a tiny negative shows as `0`, not `-0.00`.
pub fn tick_label(value: f64, decimals: usize) -> String {
    let text = format!("{value:.decimals$}");
    match text.strip_prefix('-') {
        Some(magnitude) if magnitude.chars().all(|c| c == '0' || c == '.') => magnitude.to_owned(),
        _ => text,
    }
}

/// How an axis's tick labels are written: fixed decimals, or, from 10⁵ on,
/// an exponent form with this many decimals in the mantissa (`5e5`, `1.5e6`):
/// seven-digit labels ran into the axis title.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum TickFormat {
    /// [`tick_label`] with these decimals.
    Fixed(usize),
    /// `{:e}` with at most these mantissa decimals, trailing zeros dropped.
    Exponent(usize),
}

/// The tick format of an axis over `range` with about `ticks` ticks.
pub fn tick_format(range: &Range<f64>, ticks: usize) -> TickFormat {
    let largest = range.start.abs().max(range.end.abs());
    if !(largest.is_finite() && largest >= 1e5) {
        return TickFormat::Fixed(tick_decimals(range, ticks));
    }
    let step = (range.end - range.start).abs() / ticks.max(1) as f64;
    let digits = if step > 0.0 {
        (largest.log10().floor() - step.log10().floor()).clamp(0.0, 6.0) as usize
    } else {
        2
    };
    TickFormat::Exponent(digits)
}

/// A tick's label in `format`.
pub fn format_tick(value: f64, format: TickFormat) -> String {
    match format {
        TickFormat::Fixed(decimals) => tick_label(value, decimals),
        TickFormat::Exponent(decimals) => {
            // `{:e}` rounds the mantissa itself (999999.9999 → 1.0e6); its
            // code is in the wasm already (the core's messages use it).
            let text = format!("{value:.decimals$e}");
            let (mantissa, exponent) = text.split_once('e').unwrap_or((text.as_str(), "0"));
            let mantissa = if mantissa.contains('.') {
                mantissa.trim_end_matches('0').trim_end_matches('.')
            } else {
                mantissa
            };
            if mantissa.trim_start_matches('-') == "0" {
                "0".to_owned()
            } else {
                format!("{mantissa}e{exponent}")
            }
        }
    }
}

/// The label of a tick at `exponent` on an axis of log₁₀ values: `10⁻³`,
/// `1`, `10`, `10²`; nothing between whole decades.
pub fn decade_label(exponent: f64) -> String {
    let whole = exponent.round();
    if (exponent - whole).abs() > 1e-6 || !whole.is_finite() {
        return String::new();
    }
    match whole as i64 {
        0 => "1".to_owned(),
        1 => "10".to_owned(),
        power => {
            const DIGITS: [char; 10] = ['⁰', '¹', '²', '³', '⁴', '⁵', '⁶', '⁷', '⁸', '⁹'];
            let mut label = String::from("10");
            if power < 0 {
                label.push('⁻');
            }
            for digit in power.unsigned_abs().to_string().bytes() {
                label.push(DIGITS[usize::from(digit - b'0')]);
            }
            label
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decimation_keeps_extremes_and_both_ends() {
        let t: Vec<f64> = (0..10_000).map(|i| i as f64 * 1e-3).collect();
        let mut y = vec![0.0; t.len()];
        y[4321] = 7.0; // a one-sample spike must survive
        y[777] = -3.0;
        let mut out = Vec::new();
        decimate_into(&t, &y, 300, &mut out);
        assert!(out.len() <= 2 * 300 + 2, "{}", out.len());
        assert!(out.contains(&(t[4321], 7.0)));
        assert!(out.contains(&(t[777], -3.0)));
        assert_eq!(out.first(), Some(&(0.0, 0.0)));
        assert_eq!(out.last(), Some(&(t[9999], 0.0)));
        assert!(out.windows(2).all(|w| w[0].0 <= w[1].0), "time order");
    }

    #[test]
    fn simplification_keeps_the_ends_kinks_and_peaks_and_drops_straight_runs() {
        // A ramp, a one-point spike, a plateau: in pixels = the points.
        let mut points: Vec<(f64, f64)> = (0..100).map(|i| (i as f64, i as f64 * 0.5)).collect();
        points.extend((100..200).map(|i| (i as f64, 50.0)));
        points[150].1 = 60.0;
        let mut scratch = SimplifyScratch::default();
        let mut out = Vec::new();
        simplify_into(&points, 0.5, &mut scratch, &mut out);
        assert_eq!(
            out,
            vec![
                (0.0, 0.0),
                (100.0, 50.0),
                (149.0, 50.0),
                (150.0, 60.0),
                (151.0, 50.0),
                (199.0, 50.0)
            ]
        );
        // Every point dropped lies within the tolerance of the line drawn.
        let wiggle: Vec<(f64, f64)> = (0..500)
            .map(|i| (i as f64, (i as f64 * 0.05).sin() * 40.0))
            .collect();
        simplify_into(&wiggle, 0.5, &mut scratch, &mut out);
        assert!(out.len() < 120, "{} points kept", out.len());
        for (x, y) in &wiggle {
            let segment = out
                .windows(2)
                .find(|w| w[0].0 <= *x && *x <= w[1].0)
                .expect("covered");
            let (a, b) = (segment[0], segment[1]);
            let on_line = a.1 + (b.1 - a.1) * (x - a.0) / (b.0 - a.0).max(1e-12);
            assert!((on_line - y).abs() < 1.0, "at {x}: {y} vs {on_line}");
        }
        simplify_into(&points[..2], 0.5, &mut scratch, &mut out);
        assert_eq!(out, points[..2].to_vec());
    }

    /// A spike between rows, only in the reach, is drawn in both regimes:
    /// rows many to a pixel column (its extremes kept) and few (a vertical
    /// stroke at its row, before the row's value); without one, the reach
    /// form gives the plain decimation's points.
    #[test]
    fn a_reach_between_rows_survives_decimation() {
        let t: Vec<f64> = (0..10_000).map(|i| i as f64 * 1e-3).collect();
        let y = vec![1.0; t.len()];
        let (mut low, mut high) = (y.clone(), y.clone());
        high[4321] = 1741.0;
        low[4321] = -270.0;
        let mut out = Vec::new();
        decimate_reach_into(&t, &y, (&low, &high), 300, &mut out);
        assert!(out.contains(&(t[4321], 1741.0)), "{out:?}");
        assert!(out.contains(&(t[4321], -270.0)));
        assert!(out.windows(2).all(|w| w[0].0 <= w[1].0), "time order");

        let few = 200;
        decimate_reach_into(
            &t[..few],
            &y[..few],
            (&low[..few], &high[..few]),
            300,
            &mut out,
        );
        assert_eq!(out.len(), few);
        let (mut low, mut high) = (low[..few].to_vec(), high[..few].to_vec());
        high[50] = 9.0;
        low[50] = -2.0;
        decimate_reach_into(&t[..few], &y[..few], (&low, &high), 300, &mut out);
        assert_eq!(&out[50..53], &[(t[50], 9.0), (t[50], -2.0), (t[50], 1.0)]);

        let wiggle: Vec<f64> = t.iter().map(|t| (37.0 * t).sin()).collect();
        let mut plain = Vec::new();
        decimate_into(&t, &wiggle, 300, &mut plain);
        decimate_reach_into(&t, &wiggle, (&wiggle, &wiggle), 300, &mut out);
        assert_eq!(out, plain);
    }

    #[test]
    fn short_series_pass_through_unchanged() {
        let mut out = vec![(9.0, 9.0)];
        decimate_into(&[0.0, 1.0], &[2.0, 3.0], 100, &mut out);
        assert_eq!(out, vec![(0.0, 2.0), (1.0, 3.0)]);
        decimate_into(&[], &[], 100, &mut out);
        assert!(out.is_empty());
    }

    #[test]
    fn linear_range_pads_and_ignores_non_finite() {
        let range = padded_range([&[0.0, 1.0][..], &[f64::NAN, 0.5][..]]);
        assert!(range.start < 0.0 && range.end > 1.0 && range.end < 1.1);
        let flat = padded_range([&[2.0, 2.0][..]]);
        assert!(flat.start < 2.0 && flat.end > 2.0);
        assert_eq!(padded_range([&[f64::NAN][..]]), 0.0..1.0);
    }

    #[test]
    fn tick_labels_have_enough_decimals_and_no_negative_zero() {
        assert_eq!(tick_decimals(&(-0.3..0.02), 6), 2);
        assert_eq!(tick_decimals(&(37.0..51.0), 6), 0);
        assert_eq!(tick_decimals(&(0.0..1.1), 6), 1);
        assert_eq!(tick_label(-1e-17, 2), "0.00");
        assert_eq!(tick_label(-0.1, 2), "-0.10");
        assert_eq!(tick_label(45.0, 0), "45");
    }

    #[test]
    fn large_ticks_take_an_exponent() {
        // T_s = 0.05 s: the force reached 10⁶ N, and "1000000" ran into the title.
        let format = tick_format(&(-5e4..1.1e6), 6);
        assert_eq!(format, TickFormat::Exponent(1));
        let labels: Vec<String> = [0.0, 5e5, 1e6, 1.5e6, -2e5]
            .iter()
            .map(|&v| format_tick(v, format))
            .collect();
        assert_eq!(labels, ["0", "5e5", "1e6", "1.5e6", "-2e5"]);
        // A tick a rounding below a decade still reads as that decade.
        assert_eq!(format_tick(999_999.999_999, format), "1e6");
        assert_eq!(tick_format(&(0.0..99_999.0), 6), TickFormat::Fixed(0));
        assert_eq!(format_tick(0.25, tick_format(&(0.0..1.1), 6)), "0.2");
    }

    #[test]
    fn log_range_spans_whole_decades_and_is_capped() {
        assert_eq!(decade_range([&[3e-5, 0.04, 0.0, -1.0][..]], 12), 1e-5..1e-1);
        let capped = decade_range([&[1e-30][..], &[2.0][..]], 6);
        assert_eq!(capped, 1e-5..10.0);
        assert_eq!(decade_range([&[0.0][..]], 6), 1e-12..1.0);
        // An exact power of ten at the top still gets headroom.
        assert_eq!(decade_range([&[1.0, 0.5][..]], 6).end, 10.0);
    }

    #[test]
    fn axis_ranges_are_finite_ascending_and_resolvable() {
        // The map's metric a few ulps wide (issue 32): a band of ±5 % around it.
        let lo = 0.070_000_000_000_000_1;
        let band = axis_range(lo..lo + 2e-17);
        assert!(
            (band.start - 0.0665).abs() < 1e-12 && (band.end - 0.0735).abs() < 1e-12,
            "{band:?}"
        );
        assert_eq!(axis_range(3.0..1.0), 1.0..3.0);
        assert_eq!(axis_range(f64::NAN..f64::NAN), 0.0..1.0);
        assert_eq!(axis_range(f64::NAN..2.0), 1.9..2.1);
        assert_eq!(axis_range(0.0..-0.0), -1e-9..1e-9);
        let wide = axis_range(f64::INFINITY..f64::NEG_INFINITY);
        assert_eq!(wide, -f64::MAX / 4.0..f64::MAX / 4.0);
        assert!((wide.end - wide.start).is_finite());
    }

    #[test]
    fn decade_axes_stay_within_normal_doubles() {
        assert_eq!(decade_axis([&[3e-5, 0.04][..]], 7, 2), -5.0..-1.0);
        // V of a subnormal, or at the largest double: 10^bottom and 10^top are normal.
        assert_eq!(
            decade_axis([&[f64::from_bits(1)][..]], 7, 2),
            -307.0..-305.0
        );
        assert_eq!(decade_axis([&[f64::MAX][..]], 7, 2), 306.0..308.0);
        assert_eq!(
            decade_axis([&[f64::NAN, f64::INFINITY][..]], 7, 2),
            -12.0..0.0
        );
    }

    #[test]
    fn decade_labels_are_powers_of_ten_in_superscript() {
        assert_eq!(decade_label(-3.0), "10⁻³");
        assert_eq!(decade_label(0.0), "1");
        assert_eq!(decade_label(1.0), "10");
        assert_eq!(decade_label(12.0), "10¹²");
        assert_eq!(decade_label(-2.5), "");
        assert_eq!(decade_label(f64::NAN), "");
    }
}
