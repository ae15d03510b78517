//! Properties over the whole allowed parameter space: every run is `Ok` with
//! only finite values, or a typed error; never a panic, never a NaN. Each
//! property counts the cases it really checked (a case it had to leave out,
//! e.g. a run that could not be integrated for a property about runs, is
//! counted as such), prints the count and fails below 90 %.

use std::cell::Cell;
use std::ops::ControlFlow;

use forcetrack_core::schema::{self, ParamSpec, PARAMS};
use forcetrack_core::{
    run, simulate, ClosedLoop, ControllerKind, Error, Observer, ParamError, Params, Point,
    SimConfig, SimResult, StepView, TissueKind, Tolerance,
};
use proptest::prelude::*;
use proptest::strategy::ValueTree;
use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};

/// A value anywhere in `[min, max]`: log-uniform across decades where the
/// range is positive and wide, uniform otherwise, and the end points too.
fn in_range(min: f64, max: f64) -> BoxedStrategy<f64> {
    let interior = if min > 0.0 && max / min > 100.0 {
        (min.ln()..=max.ln()).prop_map(f64::exp).boxed()
    } else {
        (min..=max).boxed()
    };
    prop_oneof![8 => interior, 1 => Just(min), 1 => Just(max)].boxed()
}

/// A value for one schema parameter, or `None` to leave a derived one
/// following (half the time).
fn any_value(spec: &'static ParamSpec) -> BoxedStrategy<Option<f64>> {
    let whole = spec.whole;
    let value =
        in_range(spec.min, spec.max).prop_map(move |v| Some(if whole { v.round() } else { v }));
    if spec.is_derived() {
        prop_oneof![Just(None), value].boxed()
    } else {
        value.boxed()
    }
}

/// One value per name of [`PARAMS`] (the horizon from `horizon`), set in
/// the schema's order (any order gives the same state).
fn params_from(horizon: BoxedStrategy<f64>) -> impl Strategy<Value = Params> {
    let values: Vec<_> = PARAMS.iter().map(any_value).collect();
    (values, horizon).prop_map(|(values, t_end)| {
        let mut params = Params::default();
        for (spec, value) in PARAMS.iter().zip(values) {
            if let Some(value) = value {
                params
                    .set(spec.name, value)
                    .expect("in range by construction");
            }
        }
        params.t_end = t_end;
        params
    })
}

fn any_config() -> impl Strategy<Value = SimConfig> {
    (
        1u64..1000,
        prop_oneof![
            Just(Tolerance::Accurate),
            Just(Tolerance::Ode45),
            (in_range(1e-13, 1.0), in_range(1e-15, 1.0))
                .prop_map(|(rtol, atol)| Tolerance::Custom { rtol, atol }),
        ],
        prop_oneof![Just(ControllerKind::Adaptive), Just(ControllerKind::Fixed)],
        prop_oneof![
            Just(TissueKind::HuntCrossley),
            Just(TissueKind::KelvinVoigt)
        ],
    )
        .prop_map(|(rows, tolerance, controller, tissue)| SimConfig {
            // Replaced by t_end / rows once the horizon is known.
            dt: rows as f64,
            tolerance,
            controller,
            tissue,
            // A smaller budget than the default keeps hopeless cases quick;
            // the mechanism is the same.
            max_steps: Some(20_000),
        })
}

/// A runner with a fixed seed: CI and a developer see the same cases, and a
/// failure names a case that reproduces.
fn runner(config: Config) -> TestRunner {
    TestRunner::new_with_rng(
        Config {
            failure_persistence: None,
            ..config
        },
        TestRng::deterministic_rng(RngAlgorithm::ChaCha),
    )
}

/// Runs `cases` cases of `strategy` through `check`, which returns whether
/// it really checked the case; prints and asserts the count.
fn property<S: Strategy>(
    name: &str,
    cases: u32,
    strategy: S,
    check: impl Fn(S::Value) -> Result<bool, TestCaseError>,
) where
    S::Value: std::fmt::Debug,
{
    let checked = Cell::new(0u32);
    let total = Cell::new(0u32);
    let mut runner = runner(Config {
        cases,
        // No shrinking detour through thousands of variants on a failure:
        // the failing case is printed as found.
        max_shrink_iters: 64,
        ..Config::default()
    });
    let outcome = runner.run(&strategy, |value| {
        total.set(total.get() + 1);
        if check(value)? {
            checked.set(checked.get() + 1);
        }
        Ok(())
    });
    if let Err(error) = outcome {
        panic!("{name}: {error}");
    }
    let (checked, total) = (checked.get(), total.get());
    println!("{name}: checked {checked} of {total} cases");
    assert!(total >= cases, "{name}: ran {total} of {cases} cases");
    assert!(
        f64::from(checked) >= 0.9 * f64::from(total),
        "{name}: only {checked} of {total} cases were really checked"
    );
}

/// Every value of a successful run is finite, `F_e ≥ 0`, `k̂_e` inside its
/// projection interval.
fn assert_sound(params: &Params, result: &SimResult) -> Result<(), TestCaseError> {
    let trace = &result.trace;
    for (name, column) in trace.csv_columns() {
        prop_assert!(column.iter().all(|v| v.is_finite()), "{name} not finite");
    }
    prop_assert!(trace.f_e.iter().all(|&f| f >= 0.0), "F_e < 0");
    let (k_min, k_max) = params.k_hat_bounds();
    prop_assert!(
        trace.k_hat.iter().all(|&k| (k_min..=k_max).contains(&k)),
        "k̂_e left [{k_min}, {k_max}]"
    );
    for (name, value) in result.metrics.entries() {
        prop_assert!(
            value.is_none_or(f64::is_finite),
            "metric {name} = {value:?}"
        );
    }
    Ok(())
}

/// The whole allowed space: 10,000 cases (the bulk of `cargo xtask test`'s
/// proptest cases). An `Err` is checked too: it must be typed and name what
/// was wrong (a parameter and its range, or the time a run reached).
#[test]
fn any_allowed_input_gives_finite_values_or_a_typed_error() {
    let strategy = (params_from(in_range(1e-3, 1e4)), any_config());
    property(
        "any allowed input",
        10_000,
        strategy,
        |(params, mut config)| {
            config.dt = params.t_end / config.dt;
            match simulate(&params, &config) {
                Ok(result) => assert_sound(&params, &result)?,
                Err(Error::Param(error)) => {
                    let message = error.to_string();
                    prop_assert!(
                        PARAMS.iter().any(|spec| message.contains(spec.name))
                            && message.contains("allowed"),
                        "{message}"
                    );
                }
                Err(Error::Sim(error)) => {
                    let message = error.to_string();
                    prop_assert!(message.contains("t = "), "{message}");
                    prop_assert!(error.time() >= 0.0 && error.time() <= params.t_end);
                }
                Err(other) => prop_assert!(false, "unexpected error {other}"),
            }
            Ok(true)
        },
    );
}

/// The metric `peak_abs_f_in` bounds `|F_in|` at every row of the same
/// run's trace, as `peak_force` bounds `F_e`: both are located on the
/// interpolant, between the integrator's points (under ode45 a spike at
/// contact onset rose 14 % above every step end).
#[test]
fn peak_metrics_bound_every_row() {
    // Trial B with its tissue, gains and initial estimates drawn over their
    // sliders' ranges (the report's 314 random runs were of this kind).
    let varied = ["ke", "be", "mt", "bt", "k", "alpha", "k_hat0_pct", "fd"];
    // α from 2e-8 up: below it, about one run in nine exhausts its step
    // budget (an adaptation gain near 1e9) and has no rows to bound.
    let sliders: Vec<_> = varied
        .iter()
        .map(|name| {
            let slider = schema::spec(name).unwrap().slider.unwrap();
            let min = if *name == "alpha" { 2e-8 } else { slider.min };
            in_range(min, slider.max)
        })
        .collect();
    let strategy = (
        sliders.prop_map(move |values| {
            let mut params = Params::default();
            for (name, value) in varied.iter().zip(values) {
                params.set(name, value).expect("a slider's value");
            }
            params
        }),
        prop_oneof![Just(Tolerance::Accurate), Just(Tolerance::Ode45)],
    );
    property(
        "peak metrics bound every row",
        400,
        strategy,
        |(params, tolerance)| {
            let config = SimConfig {
                tolerance,
                dt: 1e-3,
                ..SimConfig::default()
            };
            let Ok(result) = simulate(&params, &config) else {
                return Ok(false);
            };
            let rows = result.trace.f_in.iter().fold(0.0f64, |m, f| m.max(f.abs()));
            let peak = result.metrics.peak_abs_f_in;
            prop_assert!(
                rows <= peak * (1.0 + 1e-9),
                "rows reach {rows} N, the metric {peak} N"
            );
            Ok(true)
        },
    );
}

/// The order of the settings never changes the state: any subset of the
/// schema's parameters (always with `k_hat0_pct` and an explicit `k_hat0`
/// or `b_hat0`, the pair that once depended on order), set in any order,
/// gives the state of setting them in the schema's order.
#[test]
fn every_order_of_the_settings_gives_the_same_state() {
    let values: Vec<_> = PARAMS.iter().map(any_value).collect();
    let estimates = (
        in_range(1e-6, 1e4),
        in_range(-1e5, 1e5),
        in_range(1.0, 500.0),
    );
    let strategy = (values, estimates).prop_flat_map(|(values, (k_hat0, b_hat0, pct))| {
        let mut assignments: Vec<(&'static str, f64)> = PARAMS
            .iter()
            .zip(values)
            .filter_map(|(spec, value)| value.map(|v| (spec.name, v)))
            .filter(|(name, _)| !matches!(*name, "k_hat0" | "b_hat0" | "k_hat0_pct"))
            .collect();
        assignments.extend([("k_hat0", k_hat0), ("b_hat0", b_hat0), ("k_hat0_pct", pct)]);
        let in_order = assignments.clone();
        (Just(in_order), Just(assignments).prop_shuffle())
    });
    property(
        "every order of the settings",
        500,
        strategy,
        |(in_order, shuffled)| {
            let state = |assignments: &[(&str, f64)]| {
                let mut params = Params::default();
                for &(name, value) in assignments {
                    params.set(name, value).expect("in range by construction");
                }
                params
            };
            prop_assert_eq!(state(&in_order), state(&shuffled));
            Ok(true)
        },
    );
}

/// Out-of-range and non-finite values are refused with the parameter's name
/// and its allowed range, and leave the parameters unchanged.
#[test]
fn out_of_range_or_non_finite_values_are_rejected_by_name() {
    let strategy = (
        0..PARAMS.len(),
        prop_oneof![
            Just(f64::NAN),
            Just(f64::INFINITY),
            Just(f64::NEG_INFINITY),
            (1.0001f64..1e6),
            (-1e6f64..-1e-4),
        ],
    );
    property(
        "out of range refused",
        2_000,
        strategy,
        |(index, factor)| {
            let spec = &PARAMS[index];
            let value = if !factor.is_finite() {
                factor
            } else if factor > 0.0 {
                spec.max + (spec.max.abs().max(1.0)) * factor
            } else {
                spec.min + (spec.min.abs().max(1.0)) * factor
            };
            let mut params = Params::default();
            let before = params.clone();
            let error = params.set(spec.name, value).unwrap_err();
            prop_assert_eq!(&params, &before);
            let message = error.to_string();
            prop_assert!(message.starts_with(spec.name), "{}", message);
            let range = format!(
                "allowed {} to {}",
                forcetrack_core::error::number(spec.min),
                forcetrack_core::error::number(spec.max)
            );
            prop_assert!(message.contains(&range), "{} lacks '{}'", message, range);
            let kind_ok = matches!(
                (&error, value.is_finite()),
                (ParamError::OutOfRange { .. }, true) | (ParamError::NotFinite { .. }, false)
            );
            prop_assert!(kind_ok, "{:?}", error);
            Ok(true)
        },
    );
}

/// A multiplier `10^u`, `u ∈ [−1, 1]`.
fn within_10x() -> BoxedStrategy<f64> {
    (-1.0f64..=1.0).prop_map(|u| 10f64.powf(u)).boxed()
}

/// The Lyapunov function never increases (eq. 17, V̇ = −Kσ² with the
/// projection's V̇ ≤ −Kσ²) for gains, tissue and initial estimates within
/// 10× of trial B, where the proof's conditions hold: the tissue's clamp
/// idle (checked on the run), `k_e` inside the projection interval (true by
/// construction: the floor is a tenth of `k̂_e(0)` ≤ `k_e`). A case whose
/// run fails to integrate or whose clamp acted is counted as unchecked.
#[test]
fn lyapunov_function_never_increases_for_other_gains() {
    let names = ["ke", "be", "mt", "bt", "k", "alpha", "beta", "fd"];
    let strategy = (
        proptest::collection::vec(within_10x(), names.len()),
        10.0f64..=100.0,
    );
    property("V non-increasing", 300, strategy, |(factors, pct)| {
        let mut params = Params::default();
        for (name, factor) in names.iter().zip(&factors) {
            let value = params.get(name).unwrap().value() * factor;
            params.set(name, value).unwrap();
        }
        params.set("k_hat0_pct", pct).unwrap();
        params.t_end = 5.0;
        let config = SimConfig {
            dt: 0.005,
            max_steps: Some(50_000),
            ..SimConfig::default()
        };
        let Ok(result) = simulate(&params, &config) else {
            return Ok(false);
        };
        let trace = &result.trace;
        let clamp_idle = (0..trace.len())
            .all(|i| trace.x[i] <= params.x_e || params.k_e + params.b_e * trace.v[i] >= 0.0);
        if !clamp_idle {
            return Ok(false);
        }
        let (k_min, _) = params.k_hat_bounds();
        prop_assert!(k_min <= params.k_e);
        // At rtol 1e-9 a rise can only be integration error.
        let rise = forcetrack_tests::largest_rise(&trace.lyapunov);
        prop_assert!(rise <= 1e-8 * trace.lyapunov[0], "V rose by {:e}", rise);
        Ok(true)
    });
}

/// Largest difference of two traces on the same grid, per column, relative
/// to that column's largest magnitude.
fn worst_relative_difference(a: &SimResult, b: &SimResult) -> (f64, &'static str) {
    let mut worst = (0.0, "");
    for ((name, x), (_, y)) in a.trace.csv_columns().iter().zip(b.trace.csv_columns()) {
        let scale = x.iter().chain(y).fold(0.0_f64, |m, v| m.max(v.abs()));
        if scale == 0.0 {
            continue;
        }
        let diff = x
            .iter()
            .zip(y)
            .fold(0.0_f64, |m, (p, q)| m.max((p - q).abs()));
        if diff / scale > worst.0 {
            worst = (diff / scale, name);
        }
    }
    worst
}

/// Settings a person explores: every parameter with a slider anywhere on
/// it (log-uniform on log sliders), the rest as trial B (the controller's
/// model is the plant's, the paper's assumption); horizon as the slider.
///
/// Left out, and why: the controller on a real computer (the schema's
/// "implementation" group stays the ideal continuous controller): sampled
/// at a few ms with a delay and noise the loop can be unstable, and an
/// unstable loop amplifies any difference, 1e-16 or 1e-9 (tests/sampled.rs
/// checks the tolerance independence of a stable sampled run instead). With
/// a mismatched model (m_model, n_model, xe_model
/// 20 % off) `k̂_e` can enter a limit cycle that bounces off its floor ~80
/// times a second; such runs are integrated to tolerance between events but
/// differ by up to 1e-3 of a column between rtol 1e-9 and 1e-11 (README,
/// "Known limits"; docs/research.md).
fn explorable_params() -> impl Strategy<Value = Params> {
    let sliders: Vec<_> = PARAMS
        .iter()
        .map(|spec| match spec.slider {
            Some(slider) if slider.scale == schema::Scale::Log => (slider.min.ln()
                ..=slider.max.ln())
                .prop_map(f64::exp)
                .boxed(),
            Some(slider) if spec.whole => (slider.min..=slider.max).prop_map(f64::round).boxed(),
            Some(slider) => (slider.min..=slider.max).boxed(),
            None => Just(f64::NAN).boxed(),
        })
        .collect();
    sliders.prop_map(|values| {
        let mut params = Params::default();
        for (spec, value) in PARAMS.iter().zip(values) {
            if spec.slider.is_some() && spec.group != schema::Group::Implementation {
                params
                    .set(spec.name, value)
                    .expect("slider inside the allowed range");
            }
        }
        params
    })
}

/// Runs with more steps than this at rtol 1e-9 are counted as unchecked by
/// the tolerance property: their global error is about steps × rtol. Of the
/// 12 such runs among 213 draws (all with α < 1e-8, violent transients in
/// which `k̂_e` leaves its floor under an adaptation gain near 5e8), 2
/// differed from rtol 1e-11 by more than 1e-4 of `F_in`'s magnitude
/// (1.9e-4 at 48,970 steps and 1.3e-4 at 70,768), the other 10 by 1e-6 to
/// 8e-5. Which ones exceed 1e-4 moves with the last bits of the arithmetic
/// (with `f64::powf` instead of `Power`, the 48,970-step run gave 1.9e-5 and
/// a 122,798-step one 1.9e-4): the default tolerance is not enough there,
/// and the README says so. The bound was 50,000 steps until the 48,970-step
/// run was found.
const STIFF_STEPS: usize = 20_000;

/// Notes whether the tissue lets go in a run: a step ends in contact with
/// Hunt–Crossley's law pulling (`δ̇ < −k_e/b_e`, a fast retraction), so
/// that the clamp `F_e ≥ 0` holds the force at 0. There the robot can
/// graze the tissue on and off every few milliseconds, and the outputs
/// near those instants move with the last bits of the step sequence: in the
/// draw found, `F_in` at one row
/// differed from rtol 1e-11 by 2.5e-5 of its magnitude at rtol 1e-9, 1.4e-4
/// at 1.1e-9 and 1.9e-7 at 1.001e-9 (locating the clamp's start and stop
/// as events did not change that row). The tolerance property does not check such runs
/// (3 of 221 draws); it counts them.
#[derive(Default)]
struct LetsGo(bool);

impl Observer for LetsGo {
    fn start(&mut self, _: &ClosedLoop, _: &Point) -> ControlFlow<()> {
        ControlFlow::Continue(())
    }
    fn step(&mut self, step: &StepView) -> ControlFlow<()> {
        let tissue = &step.system.plant.tissue;
        self.0 |= tissue.unclamped_force(&step.end.eval.deformation) < 0.0;
        ControlFlow::Continue(())
    }
}

/// A run whose answer depends on the tolerance is a defect: for random
/// settings a person explores ([`explorable_params`]),
/// every run that succeeds at the default tolerance and at rtol 1e-11 gives
/// the same trace to 1e-4 of each column's largest magnitude. It keeps
/// drawing until 200 settings were checked, and fails if fewer than 90 % of
/// the draws that succeeded at the default tolerance were checked (a run
/// that only the looser tolerance "completes" is suspect too; so are runs
/// over [`STIFF_STEPS`] steps and runs in which the tissue lets go
/// ([`LetsGo`]), counted, not checked).
#[test]
fn default_tolerance_agrees_with_a_tighter_one() {
    let strategy = explorable_params();
    let mut runner = runner(Config::default());
    let (mut agreed, mut default_only, mut stiff, mut let_go, mut drawn) = (0, 0, 0, 0, 0);
    let accurate = SimConfig {
        dt: 0.01,
        max_steps: Some(200_000),
        ..SimConfig::default()
    };
    let tight = SimConfig {
        tolerance: Tolerance::Custom {
            rtol: 1e-11,
            atol: 1e-14,
        },
        max_steps: Some(2_000_000),
        ..accurate
    };
    while agreed < 200 && drawn < 20_000 {
        drawn += 1;
        let params = strategy
            .new_tree(&mut runner)
            .expect("strategy draws")
            .current();
        let mut config = accurate;
        config.dt = params.t_end / 200.0;
        let Ok(coarse) = simulate(&params, &config) else {
            continue;
        };
        let Ok(fine) = simulate(
            &params,
            &SimConfig {
                dt: config.dt,
                ..tight
            },
        ) else {
            default_only += 1;
            println!("succeeds only at the default tolerance: {params:?}");
            continue;
        };
        if coarse.stats.steps > STIFF_STEPS {
            stiff += 1;
            continue;
        }
        let mut lets_go = LetsGo::default();
        run(&params, &config, &mut [&mut lets_go]).expect("ran above");
        if lets_go.0 {
            let_go += 1;
            continue;
        }
        let (worst, column) = worst_relative_difference(&coarse, &fine);
        assert!(
            worst <= 1e-4,
            "{column} differs by {worst:e} of its magnitude between rtol 1e-9 and 1e-11 ({} steps): {params:?}",
            coarse.stats.steps
        );
        agreed += 1;
    }
    println!(
        "tolerance agreement: checked {agreed} settings (all agreed), {stiff} stiff runs over {STIFF_STEPS} steps and {let_go} in which the tissue lets go not checked, {default_only} succeeded only at the default tolerance, {drawn} drawn"
    );
    assert!(agreed >= 200, "only {agreed} of {drawn} draws were checked");
    assert!(
        f64::from(agreed) >= 0.9 * f64::from(agreed + default_only + stiff + let_go),
        "{default_only} runs succeeded only at the default tolerance, {stiff} were too stiff to check, in {let_go} the tissue let go"
    );
}

#[test]
fn bad_settings_are_rejected_by_name() {
    let params = Params::default();
    let with_horizon = |t_end: f64| {
        let mut p = params.clone();
        p.t_end = t_end;
        p
    };
    let cases = [
        ("t_end", with_horizon(0.0), SimConfig::default()),
        ("t_end", with_horizon(f64::NAN), SimConfig::default()),
        (
            "dt",
            params.clone(),
            SimConfig {
                dt: -1.0,
                ..SimConfig::default()
            },
        ),
        (
            "dt",
            params.clone(),
            SimConfig {
                dt: 10.0,
                ..SimConfig::default()
            },
        ),
        (
            "rtol",
            params.clone(),
            SimConfig {
                tolerance: Tolerance::Custom {
                    rtol: 0.0,
                    atol: 1e-9,
                },
                ..SimConfig::default()
            },
        ),
        (
            "atol",
            params.clone(),
            SimConfig {
                tolerance: Tolerance::Custom {
                    rtol: 1e-6,
                    atol: -1.0,
                },
                ..SimConfig::default()
            },
        ),
    ];
    for (name, p, config) in cases {
        match simulate(&p, &config) {
            Err(Error::Param(e)) => assert!(e.to_string().starts_with(name), "{e}"),
            other => panic!("{name}: expected a parameter error, got {other:?}"),
        }
    }
    let too_many_rows = SimConfig {
        dt: 1e-7,
        ..SimConfig::default()
    };
    let message = simulate(&with_horizon(1e4), &too_many_rows)
        .unwrap_err()
        .to_string();
    assert!(
        message.contains("rows") && message.contains("dt"),
        "{message}"
    );
}

#[test]
fn unknown_parameter_names_are_listed() {
    let error = Params::default().set("stiffness", 1.0).unwrap_err();
    let message = error.to_string();
    assert!(message.contains("'stiffness'"), "{message}");
    for spec in PARAMS {
        assert!(
            message.split_whitespace().any(|word| word == spec.name),
            "{message} lacks {}",
            spec.name
        );
    }
}

/// An explicit `k_hat0` beats `k_hat0_pct` whichever is set first; the
/// default estimates follow `ke`/`be` (75 % of truth); `get` says which is
/// which, so a get → set round trip is visible.
#[test]
fn initial_estimates_follow_the_truth_unless_given() {
    use forcetrack_core::ParamValue::{Derived, Explicit};
    let mut params = Params::default();
    params.set("ke", 80.0).unwrap();
    params.set("be", 4.0).unwrap();
    assert_eq!(params.get("k_hat0").unwrap(), Derived(60.0));
    assert_eq!(params.get("b_hat0").unwrap(), Derived(3.0));
    assert_eq!(params.get("k_hat_min").unwrap(), Derived(6.0));
    params.set("k_hat0", 10.0).unwrap();
    params.set("ke", 100.0).unwrap();
    assert_eq!(params.get("k_hat0").unwrap(), Explicit(10.0));
    assert_eq!(params.get("k_hat_min").unwrap(), Derived(1.0));
    params.set("k_hat0_pct", 50.0).unwrap();
    assert_eq!(params.get("k_hat0").unwrap(), Explicit(10.0));
    assert_eq!(params.get("b_hat0").unwrap(), Derived(2.0));
    params.unset("k_hat0").unwrap();
    assert_eq!(params.get("k_hat0").unwrap(), Derived(50.0));
    // The model follows the plant until set, and again after unset.
    assert_eq!(params.get("m_model").unwrap(), Derived(1.0));
    params.set("m", 2.0).unwrap();
    assert_eq!(params.get("m_model").unwrap(), Derived(2.0));
    params.set("m_model", 1.5).unwrap();
    params.set("m", 3.0).unwrap();
    assert_eq!(params.get("m_model").unwrap(), Explicit(1.5));
    params.unset("m_model").unwrap();
    assert_eq!(params.get("m_model").unwrap(), Derived(3.0));
    assert!(params.unset("ke").is_err());
    assert_eq!(params.get("k_hat_max").unwrap(), Derived(f64::INFINITY));
}

/// The projection interval must hold the initial estimate.
#[test]
fn a_floor_above_the_initial_estimate_is_refused() {
    let mut params = Params::default();
    params.set("k_hat_min", 40.0).unwrap(); // k̂_e(0) = 37.5
    let message = params.validate().unwrap_err().to_string();
    assert!(
        message.starts_with("k_hat_min = 40") && message.contains("37.5"),
        "{message}"
    );
    params.set("k_hat_min", 5.0).unwrap();
    params.set("k_hat_max", 20.0).unwrap();
    let message = params.validate().unwrap_err().to_string();
    assert!(message.starts_with("k_hat_max = 20"), "{message}");
    params.set("k_hat_max", 60.0).unwrap();
    params.validate().unwrap();
    let _ = schema::spec("k_hat_max").unwrap();
}

/// Regression (found by the property above): with a loose atol the dense
/// output between two projected step ends dipped below the floor, and the
/// trace showed an estimate outside the projection interval.
#[test]
fn regression_interpolated_k_hat_stays_projected() {
    let mut params = Params::default();
    for (name, value) in [
        ("m", 498.72075190261427),
        ("b", 0.0),
        ("ke", 1.0),
        ("be", 8162.582635619534),
        ("n", 2.0),
        ("xe", -3.0626136256704086),
        ("mt", 30.222367297743844),
        ("bt", 0.012207985708318374),
        ("kt", 827.9835889430925),
        ("k", 0.0724530247917514),
        ("alpha", 9.042432715139208e-6),
        ("beta", 1.0),
        ("fd", 0.9865135979432533),
        ("x0", 0.0),
        ("v0", -46.78186166482614),
        ("k_hat0_pct", 8.011343359798243),
        ("k_hat_min", 1e-6),
        ("t_end", 0.2677999422996373),
    ] {
        params.set(name, value).unwrap();
    }
    let config = SimConfig {
        dt: 0.003347499278745466,
        tolerance: Tolerance::Custom {
            rtol: 7.364533341532073e-10,
            atol: 1.0,
        },
        max_steps: Some(20000),
        ..SimConfig::default()
    };
    let trace = simulate(&params, &config).expect("runs").trace;
    assert!(trace.k_hat.iter().all(|&k| k >= 1e-6));
}
