//! Properties of the plots' axes over degenerate data: every range a panel
//! hands plotters, and the ticks plotters makes on it, stay bounded for any
//! values (equal, a few ulps apart, reversed, ±0, subnormal, huge, NaN, ±∞):
//! at most a few dozen ticks, all finite, inside the range, each labelled
//! without NaN or ∞, in microseconds. plotters' own tick loop asserts on a
//! NaN end and, on a range a few ulps wide, steps below the spacing of
//! doubles; so the range is made sane before plotters sees it.

use std::cell::Cell;
use std::ops::Range;
use std::time::{Duration, Instant};

use forcetrack_plot::series::{
    axis_range, decade_axis, decade_label, format_tick, padded_range, tick_format,
};
use plotters::coord::ranged1d::Ranged;
use plotters::coord::types::RangedCoordf64;
use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};

/// Ticks the panels ask plotters for (panels.rs: X_TICKS, Y_TICKS).
const HINTS: [usize; 2] = [6, 8];
/// "A few dozen".
const MOST_TICKS: usize = 24;
/// Cases per property.
const CASES: u32 = 4000;

/// Values where ticks go wrong: zeros, subnormals, the ends of the doubles, NaN, ±∞.
fn special() -> impl Strategy<Value = f64> {
    prop::sample::select(vec![
        0.0,
        -0.0,
        f64::from_bits(1),
        1e-310,
        f64::MIN_POSITIVE,
        1e-300,
        0.070_000_000_000_000_1,
        1.0,
        -1.0,
        1e5,
        1e300,
        -1e300,
        f64::MAX,
        f64::MIN,
        f64::NAN,
        f64::INFINITY,
        f64::NEG_INFINITY,
    ])
}

/// Any double: special, of any class (proptest's `f64::ANY`: normal,
/// subnormal, zero, ∞, NaN), or an everyday size.
fn any_value() -> impl Strategy<Value = f64> {
    prop_oneof![
        3 => special(),
        3 => proptest::num::f64::ANY,
        2 => -1e3..1e3_f64,
    ]
}

/// A pair (lo, hi): a few ulps apart, equal, or unrelated; either order.
fn pair() -> impl Strategy<Value = (f64, f64)> {
    let near =
        (any_value(), 0_u64..9).prop_map(|(v, k)| (v, f64::from_bits(v.to_bits().wrapping_add(k))));
    let apart = (any_value(), any_value());
    (prop_oneof![near, apart], any::<bool>())
        .prop_map(|((a, b), swap)| if swap { (b, a) } else { (a, b) })
}

fn runner() -> TestRunner {
    TestRunner::new_with_rng(
        Config {
            cases: CASES,
            failure_persistence: None,
            ..Config::default()
        },
        TestRng::deterministic_rng(RngAlgorithm::ChaCha),
    )
}

/// What is wrong with `range` and plotters' ticks on it (with `label`), or nothing.
fn check_axis(range: &Range<f64>, label: impl Fn(f64, usize) -> String) -> Result<(), String> {
    if !(range.start.is_finite() && range.end.is_finite() && range.start < range.end) {
        return Err(format!("range {range:?}"));
    }
    for hint in HINTS {
        let ticks = RangedCoordf64::from(range.clone()).key_points(hint);
        if ticks.is_empty() || ticks.len() > MOST_TICKS {
            return Err(format!("{} ticks on {range:?}", ticks.len()));
        }
        // plotters compares its last tick with the range's end to within
        // f64::EPSILON, absolute: a tick may lie that far out, or (with a
        // huge span) a rounding of the span out; a billionth of the span is
        // far below a pixel.
        let slack = 1e-9 * (range.end - range.start) + f64::EPSILON;
        for &tick in &ticks {
            if !(tick.is_finite() && range.start - slack <= tick && tick <= range.end + slack) {
                return Err(format!("tick {tick} on {range:?}"));
            }
            let text = label(tick, hint);
            if text.contains("NaN") || text.contains("inf") || text.len() > 16 {
                return Err(format!("label {text:?} of tick {tick} on {range:?}"));
            }
        }
    }
    Ok(())
}

/// Runs `property` over `strategy`'s cases, each timed; fails on the first
/// case it rejects, or if the cases took over 100 µs on average (an
/// unoptimised build) or one over 2 ms.
fn timed<S: Strategy>(strategy: S, property: impl Fn(S::Value) -> Result<(), String>)
where
    S::Value: std::fmt::Debug + Clone,
{
    // The runner takes a `Fn`: the tallies are cells.
    let slowest = Cell::new(Duration::ZERO);
    let total = Cell::new(Duration::ZERO);
    let cases = Cell::new(0_u32);
    runner()
        .run(&strategy, |value| {
            // The quickest of three runs: a case's own time, not the
            // machine's other work (2 shared cores; a hang takes seconds).
            let mut took = Duration::MAX;
            for _ in 0..2 {
                let started = Instant::now();
                let _ = property(value.clone());
                took = took.min(started.elapsed());
            }
            let started = Instant::now();
            let outcome = property(value);
            let took = took.min(started.elapsed());
            slowest.set(slowest.get().max(took));
            total.set(total.get() + took);
            cases.set(cases.get() + 1);
            outcome.map_err(TestCaseError::fail)
        })
        .unwrap();
    let (slowest, cases) = (slowest.get(), cases.get());
    let mean = total.get() / cases.max(1);
    println!("{cases} cases: {mean:?} on average, slowest {slowest:?}");
    assert!(
        mean < Duration::from_micros(100) && slowest < Duration::from_millis(2),
        "mean {mean:?}, slowest {slowest:?}"
    );
}

#[test]
fn a_linear_axis_of_any_two_values_has_a_few_finite_ticks_inside_it() {
    timed(pair(), |(lo, hi)| {
        check_axis(&axis_range(lo..hi), |tick, hint| {
            format_tick(tick, tick_format(&axis_range(lo..hi), hint))
        })
    });
}

#[test]
fn a_panel_of_any_values_gets_a_linear_axis_with_a_few_finite_ticks() {
    let series = (prop::collection::vec(any_value(), 1..6), pair());
    timed(series, |(values, (lo, hi))| {
        // The values with a pair a few ulps apart, as a flat curve gives
        // them; as the panels hand it to plotters.
        let range = axis_range(padded_range([&values[..], &[lo, hi][..]]));
        check_axis(&range, |tick, hint| {
            format_tick(tick, tick_format(&range, hint))
        })
    });
}

#[test]
fn a_log_axis_of_any_values_has_a_few_whole_decades() {
    let series = (prop::collection::vec(any_value(), 1..6), pair());
    timed(series, |(values, (lo, hi))| {
        let decades = decade_axis([&values[..], &[lo, hi][..]], 7, 2);
        let (bottom, top) = (decades.start, decades.end);
        // At most 7 decades, or the 12 of the axis without a positive V (10⁻¹² to 1).
        if !(bottom.fract() == 0.0 && top.fract() == 0.0 && (2.0..=12.0).contains(&(top - bottom)))
        {
            return Err(format!("decades {decades:?}"));
        }
        if !(10f64.powf(bottom) >= f64::MIN_POSITIVE && 10f64.powf(top).is_finite()) {
            return Err(format!(
                "decades {decades:?}: 10^bottom or 10^top is not a normal double"
            ));
        }
        // As the energy panel asks for them: one label per decade.
        let ticks = RangedCoordf64::from(decades.clone()).key_points((top - bottom) as usize + 1);
        if ticks.is_empty() || ticks.len() > MOST_TICKS {
            return Err(format!("{} ticks on {decades:?}", ticks.len()));
        }
        for tick in ticks {
            if !(bottom <= tick && tick <= top) || decade_label(tick).is_empty() {
                return Err(format!(
                    "tick {tick} ({:?}) on {decades:?}",
                    decade_label(tick)
                ));
            }
        }
        Ok(())
    });
}
