//! Properties over the whole allowed parameter space: every run is `Ok` with
//! only finite values, or a typed error; never a panic, never a NaN.

use forcetrack_core::params::PARAM_SPECS;
use forcetrack_core::{
    simulate, ControllerKind, Error, ParamError, Params, SimConfig, TissueKind, Tolerance,
};
use proptest::prelude::*;

/// A value anywhere in a spec's range: log-uniform across decades where the
/// range is positive and wide, uniform otherwise, and the end points too.
fn in_range(min: f64, max: f64) -> BoxedStrategy<f64> {
    let interior = if min > 0.0 && max / min > 100.0 {
        (min.ln()..=max.ln()).prop_map(f64::exp).boxed()
    } else {
        (min..=max).boxed()
    };
    prop_oneof![8 => interior, 1 => Just(min), 1 => Just(max)].boxed()
}

/// One value per name of [`PARAM_SPECS`]; `k_hat0`/`b_hat0` explicit or left
/// to follow the truth at `k_hat0_pct`.
fn any_params() -> impl Strategy<Value = Params> {
    let values: Vec<_> = PARAM_SPECS.iter().map(|s| in_range(s.min, s.max)).collect();
    (values, any::<bool>(), any::<bool>()).prop_map(|(values, explicit_k, explicit_b)| {
        let mut params = Params::default();
        // `k_hat0_pct` first: setting it forgets explicit estimates.
        let mut assignments: Vec<_> = PARAM_SPECS.iter().zip(values).collect();
        assignments.sort_by_key(|(spec, _)| spec.name != "k_hat0_pct");
        for (spec, value) in assignments {
            let skip =
                (spec.name == "k_hat0" && !explicit_k) || (spec.name == "b_hat0" && !explicit_b);
            if !skip {
                params
                    .set(spec.name, value)
                    .expect("in range by construction");
            }
        }
        // The generator's own check: explicit estimates really are explicit.
        assert_eq!(params.k_hat0.is_some(), explicit_k);
        assert_eq!(params.b_hat0.is_some(), explicit_b);
        params
    })
}

fn any_config() -> impl Strategy<Value = SimConfig> {
    (
        in_range(1e-3, 10.0),
        1usize..2000,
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
        .prop_map(|(t_end, rows, tolerance, controller, tissue)| SimConfig {
            t_end,
            dt: t_end / rows as f64,
            tolerance,
            controller,
            tissue,
            // A smaller budget than the default keeps hopeless cases quick;
            // the mechanism is the same.
            max_steps: 20_000,
        })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 300, ..ProptestConfig::default() })]

    #[test]
    fn any_allowed_input_gives_finite_values_or_a_typed_error(
        params in any_params(),
        config in any_config(),
    ) {
        match simulate(&params, &config) {
            Ok(result) => {
                let trace = &result.trace;
                prop_assert!(trace.len() >= 2);
                prop_assert_eq!(trace.t[trace.len() - 1], config.t_end);
                for column in [
                    &trace.t, &trace.x, &trace.v, &trace.x_r, &trace.x_r_star, &trace.k_hat,
                    &trace.b_hat, &trace.f_e, &trace.f_e_hat, &trace.f_in, &trace.sigma,
                    &trace.lyapunov,
                ] {
                    prop_assert_eq!(column.len(), trace.len());
                    prop_assert!(column.iter().all(|v| v.is_finite()));
                }
                prop_assert!(trace.f_e.iter().all(|&f| f >= 0.0), "F_e < 0");
                prop_assert!(trace.k_hat.iter().all(|&k| k > 0.0), "k̂_e ≤ 0");
                for (name, value) in result.metrics.entries() {
                    prop_assert!(value.is_none_or(f64::is_finite), "metric {} not finite", name);
                }
            }
            // Allowed inputs never fail validation; a run may still fail,
            // with its reason and the time reached.
            Err(Error::Param(e)) => prop_assert!(false, "in-range input rejected: {}", e),
            Err(Error::Sim(e)) => prop_assert!(!e.to_string().is_empty()),
            Err(other) => prop_assert!(false, "unexpected error {}", other),
        }
    }

    #[test]
    fn out_of_range_or_non_finite_values_are_rejected_by_name(
        index in 0..PARAM_SPECS.len(),
        pick in 0..5usize,
    ) {
        let spec = PARAM_SPECS[index];
        let span = (spec.max - spec.min).max(1.0);
        let value = [f64::NAN, f64::INFINITY, f64::NEG_INFINITY, spec.min - 0.5 * span, spec.max + span][pick];
        let mut params = Params::default();
        let before = params.clone();
        let error = params.set(spec.name, value).expect_err("must be rejected");
        prop_assert_eq!(&params, &before, "nothing changes on error");
        let message = error.to_string();
        prop_assert!(message.starts_with(spec.name), "{}", message);
        let typed = matches!(error, ParamError::OutOfRange { .. } | ParamError::NotFinite { .. });
        prop_assert!(typed, "untyped error {}", message);
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

    /// V̇ = −Kσ² (eq. 17) for any gains and tissue, not only the paper's:
    /// around trial B, each value drawn within a factor of 10.
    #[test]
    fn lyapunov_function_never_increases_for_other_gains(
        factors in proptest::collection::vec(-1.0f64..1.0, 9),
    ) {
        let mut params = Params::default();
        for (name, exponent) in ["ke", "be", "mt", "bt", "k", "alpha", "beta", "fd", "m"].iter().zip(&factors) {
            let value = params.get(name).unwrap() * 10f64.powf(*exponent);
            params.set(name, value).unwrap();
        }
        let config = SimConfig { t_end: 3.0, dt: 0.002, ..SimConfig::default() };
        let Ok(result) = simulate(&params, &config) else {
            // Fast adaptation can exceed the step budget: not this property's concern.
            return Ok(());
        };
        let trace = &result.trace;
        // The identity holds while the tissue law is not clamped (it pulls
        // only for δ̇ < −k_e/b_e) and k̂_e is off its projection bound.
        let clamp_idle = (0..trace.len()).all(|i| {
            trace.x[i] <= params.x_e || params.k_e + params.b_e * trace.v[i] >= 0.0
        });
        let projection_idle = trace.k_hat.iter().all(|&k| k > 1e3 * forcetrack_core::params::K_HAT_MIN);
        prop_assume!(clamp_idle && projection_idle);
        let v0 = trace.lyapunov[0];
        for w in trace.lyapunov.windows(2) {
            prop_assert!(w[1] - w[0] <= 1e-8 * v0, "V rose from {:e} to {:e}", w[0], w[1]);
        }
    }
}

#[test]
fn bad_settings_are_rejected_by_name() {
    let params = Params::default();
    let cases = [
        (
            "t_end",
            SimConfig {
                t_end: 0.0,
                ..SimConfig::default()
            },
        ),
        (
            "t_end",
            SimConfig {
                t_end: f64::NAN,
                ..SimConfig::default()
            },
        ),
        (
            "dt",
            SimConfig {
                dt: -1.0,
                ..SimConfig::default()
            },
        ),
        (
            "dt",
            SimConfig {
                dt: 10.0,
                ..SimConfig::default()
            },
        ),
        (
            "rtol",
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
            SimConfig {
                tolerance: Tolerance::Custom {
                    rtol: 1e-6,
                    atol: -1.0,
                },
                ..SimConfig::default()
            },
        ),
    ];
    for (name, config) in cases {
        match simulate(&params, &config) {
            Err(Error::Param(e)) => assert!(e.to_string().starts_with(name), "{e}"),
            other => panic!("{name}: expected a parameter error, got {other:?}"),
        }
    }
    let too_many_rows = SimConfig {
        t_end: 1e4,
        dt: 1e-7,
        ..SimConfig::default()
    };
    let message = simulate(&params, &too_many_rows).unwrap_err().to_string();
    assert!(
        message.contains("rows") && message.contains("dt"),
        "{message}"
    );
}

#[test]
fn unknown_parameter_names_are_listed() {
    let error = Params::default().set("stiffness", 1.0).unwrap_err();
    assert!(error.to_string().contains("'stiffness'"));
    assert!(error.to_string().contains("ke"));
}

/// Regression: `k_hat0_pct` must re-derive both estimates after an explicit
/// `k_hat0`, and the default estimates must follow `ke`/`be` (75 % of truth).
#[test]
fn initial_estimates_follow_the_truth_unless_given() {
    let mut params = Params::default();
    params.set("ke", 80.0).unwrap();
    params.set("be", 4.0).unwrap();
    assert_eq!(params.get("k_hat0").unwrap(), 60.0);
    assert_eq!(params.get("b_hat0").unwrap(), 3.0);
    params.set("k_hat0", 10.0).unwrap();
    params.set("ke", 100.0).unwrap();
    assert_eq!(params.get("k_hat0").unwrap(), 10.0);
    params.set("k_hat0_pct", 50.0).unwrap();
    assert_eq!(params.get("k_hat0").unwrap(), 50.0);
    assert_eq!(params.get("b_hat0").unwrap(), 2.0);
}

/// Regression (found by the property above): with a loose atol the dense
/// output between two projected step ends dipped below zero, and the trace
/// showed a negative k̂_e.
#[test]
fn regression_interpolated_k_hat_stays_projected() {
    let params = Params {
        m: 498.72075190261427,
        b: 0.0,
        k_e: 1.0,
        b_e: 8162.582635619534,
        n: 2.0,
        x_e: -3.0626136256704086,
        m_t: 30.222367297743844,
        b_t: 0.012207985708318374,
        k_t: 827.9835889430925,
        k: 0.0724530247917514,
        alpha: 9.042432715139208e-6,
        beta: 1.0,
        setpoint: forcetrack_core::Setpoint::Constant {
            f_d: 0.9865135979432533,
        },
        x0: 0.0,
        v0: -46.78186166482614,
        k_hat0: None,
        b_hat0: None,
        initial_estimate_fraction: 0.08011343359798243,
    };
    let config = SimConfig {
        t_end: 0.2677999422996373,
        dt: 0.003347499278745466,
        tolerance: Tolerance::Custom {
            rtol: 7.364533341532073e-10,
            atol: 1.0,
        },
        max_steps: 20000,
        ..SimConfig::default()
    };
    let trace = simulate(&params, &config).expect("runs").trace;
    assert!(trace
        .k_hat
        .iter()
        .all(|&k| k >= forcetrack_core::params::K_HAT_MIN));
}
