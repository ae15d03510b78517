//! What the theory promises (docs/model.md), checked on simulations.

use forcetrack_core::{
    ClosedLoop, ControllerConfig, ControllerKind, Params, Preset, Setpoint, Shape, SimConfig,
    TissueKind, Tolerance,
};
use forcetrack_tests::{largest_rise, max_abs, run, simpson, Table};

fn accurate(dt: f64) -> SimConfig {
    SimConfig {
        dt,
        ..SimConfig::default()
    }
}

#[test]
fn lyapunov_function_never_increases() {
    for preset in [Preset::TrialA, Preset::TrialB] {
        let trace = run(&Params::preset(preset), &accurate(0.001)).trace;
        let v0 = trace.lyapunov[0];
        let rise = largest_rise(&trace.lyapunov);
        // V̇ = −Kσ² ≤ 0 (eq. 17); at rtol 1e-9 a rise could only be integration
        // error, far below 1e-9 of V(0).
        assert!(rise <= 1e-9 * v0, "{}: V rose by {rise:e}", preset.name());
        // V settles at ½β b̃_e² > 0, not at 0: σ and k̃_e vanish, b̃_e does not.
        let params = Params::preset(preset);
        let last = trace.len() - 1;
        let b_error = params.b_e - trace.b_hat[last];
        let floor = 0.5 * params.beta * b_error * b_error;
        assert!(floor > 0.0);
        assert!(
            (trace.lyapunov[last] - floor).abs() < 1e-6 * floor,
            "{}: V(T) = {:e}, ½β b̃² = {floor:e}",
            preset.name(),
            trace.lyapunov[last]
        );
    }
}

#[test]
fn energy_balance_v0_minus_vt_equals_integral_of_k_sigma_squared() {
    let params = Params::preset(Preset::TrialB);
    let dt = 1e-4;
    let trace = run(&params, &accurate(dt)).trace;
    let k_sigma2: Vec<f64> = trace.sigma.iter().map(|s| params.k * s * s).collect();
    let dissipated = simpson(&k_sigma2, dt);
    let drop = trace.lyapunov[0] - trace.lyapunov[trace.len() - 1];
    let mismatch = (drop - dissipated).abs();
    // The reference meets this to 1e-7 (docs/model.md).
    assert!(
        mismatch < 1e-7 * trace.lyapunov[0],
        "V(0) − V(T) = {drop:e}, ∫Kσ² = {dissipated:e}, mismatch {mismatch:e}"
    );
}

#[test]
fn tracking_converges_x_to_x_r_k_hat_to_k_e_force_to_f_d() {
    for preset in [Preset::TrialA, Preset::TrialB] {
        let params = Params::preset(preset);
        let f_d = params.setpoint.level();
        let result = run(&params, &accurate(0.001));
        let trace = &result.trace;
        let last = trace.len() - 1;
        let name = preset.name();
        assert!(
            (trace.x[last] - trace.x_r[last]).abs() < 1e-5,
            "{name}: x − x_r"
        );
        assert!(
            (trace.k_hat[last] - params.k_e).abs() < 1e-3 * params.k_e,
            "{name}: k̂_e"
        );
        assert!((trace.f_e[last] - f_d).abs() < 1e-3 * f_d, "{name}: F_e");
        assert!(trace.sigma[last].abs() < 1e-6, "{name}: σ");
        // b̂_e stays bounded but does not converge (docs/model.md: trial B ends at 7.52).
        let b_hat_max = max_abs(&trace.b_hat);
        assert!(b_hat_max < 2.0 * params.b_e, "{name}: b̂_e bounded");
        assert!(
            (trace.b_hat[last] - params.b_e).abs() > 1.0,
            "{name}: b̂_e ≠ b_e"
        );
        if preset == Preset::TrialB {
            assert!((trace.b_hat[last] - 7.52).abs() < 0.01, "{name}: b̂_e");
        }
        let settling = result.metrics.settling_time.expect("settles");
        assert!(settling > 0.0 && settling < 5.0);
    }
}

#[test]
fn contact_force_is_never_negative() {
    let mut params = Params::preset(Preset::TrialB);
    // A fast retraction would make Hunt–Crossley pull (δ̇ < −k_e/b_e = −5 m/s):
    // start deep in the tissue moving out at 8 m/s.
    params.x0 = 0.15;
    params.v0 = -8.0;
    params.t_end = 1.0;
    for tissue in [TissueKind::HuntCrossley, TissueKind::KelvinVoigt] {
        let config = SimConfig {
            tissue,
            dt: 1e-4,
            ..SimConfig::default()
        };
        let trace = run(&params, &config).trace;
        assert!(trace.f_e.iter().all(|&f| f >= 0.0), "{tissue:?}");
        // The clamp really acted in this run: rows in contact where the
        // tissue's law alone, at the run's own state, would pull.
        let plant = ClosedLoop::new(&params, ControllerKind::Adaptive, tissue).plant;
        let clamped_rows = (0..trace.len())
            .filter(|&i| {
                let deformation = plant.tissue.deform(trace.x[i], trace.v[i]);
                deformation.in_contact()
                    && plant.tissue.unclamped_force(&deformation) < 0.0
                    && trace.f_e[i] == 0.0
            })
            .count();
        assert!(clamped_rows > 0, "{tissue:?}: the clamp never acted");
    }
}

#[test]
fn target_stiffness_k_t_has_no_effect() {
    let base = Table::from_trace(&run(&Params::preset(Preset::TrialB), &accurate(0.005)).trace);
    for k_t in [0.0, 50.0, 1e4] {
        let mut params = Params::preset(Preset::TrialB);
        params.set("kt", k_t).unwrap();
        let other = Table::from_trace(&run(&params, &accurate(0.005)).trace);
        for (j, (a, b)) in base.columns.iter().zip(&other.columns).enumerate() {
            let worst = a
                .iter()
                .zip(b)
                .map(|(p, q)| (p - q).abs())
                .fold(0.0, f64::max);
            // Only rounding differs (−K_t e + K_t e, exact to ~1 ulp: see the
            // controller test below), but a rounding difference can flip one
            // accept/reject decision of the step control, which moves the
            // solution by the integration error: rtol 1e-9 per step, so allow
            // 100 × rtol of the column's range, 100× tighter than the
            // reference agreement.
            assert!(
                worst <= 1e-7 * max_abs(a).max(1e-300),
                "K_t = {k_t}: column {j} moved by {worst:e}"
            );
        }
    }
}

#[test]
fn target_stiffness_cancels_in_the_control_law_itself() {
    use forcetrack_core::{AdaptiveImpedance, Estimates, Measurement};
    let mut params = Params::preset(Preset::TrialB);
    let measurement = Measurement {
        t: 0.7,
        x: 0.19,
        v: 0.08,
    };
    let estimates = Estimates {
        k_hat: 46.0,
        b_hat: 7.7,
    };
    let controller = |p: &Params| {
        AdaptiveImpedance::new(&ControllerConfig::from_params(p, ControllerKind::Adaptive))
    };
    let reference = controller(&params).control(&measurement, &estimates);
    for k_t in [0.0, 3.0, 1e4] {
        params.k_t = k_t;
        let out = controller(&params).control(&measurement, &estimates);
        // Rounding of −K_t e + K_t e only: a few ulps of the terms involved.
        let ulps = 8.0 * f64::EPSILON * (1.0 + k_t * 0.1);
        assert!((out.f_in - reference.f_in).abs() <= ulps * reference.f_in.abs().max(1.0));
        assert_eq!(out.k_hat_rate, reference.k_hat_rate);
        assert_eq!(out.sigma, reference.sigma);
    }
}

/// The frozen-estimate steady state from docs/model.md's algebra, solved by
/// bisection: `K B_t (x − x_r) + (M_t/m)(k_e − k̂_e0)(x − x_e)ⁿ = 0`, `x_r` from
/// the guess. Returns `F_e = k_e (x − x_e)ⁿ`.
fn frozen_steady_force(p: &Params) -> f64 {
    let k_hat = p.k_hat_initial();
    let x_r = p.x_e + (p.setpoint.level() / k_hat).powf(1.0 / p.n);
    let residual =
        |x: f64| p.k * p.b_t * (x - x_r) + (p.m_t / p.m) * (p.k_e - k_hat) * (x - p.x_e).powf(p.n);
    let (mut lo, mut hi) = (p.x_e, x_r);
    assert!(residual(lo) < 0.0 && residual(hi) > 0.0);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if residual(mid) < 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    p.k_e * (0.5 * (lo + hi) - p.x_e).powf(p.n)
}

#[test]
fn frozen_estimates_settle_where_the_algebra_says() {
    for (preset, expected) in [(Preset::TrialB, 1.2252), (Preset::TrialA, 0.31975)] {
        let params = Params::preset(preset);
        let algebra = frozen_steady_force(&params);
        assert!(
            (algebra - expected).abs() < 5e-5,
            "{}: algebra {algebra}",
            preset.name()
        );
        let config = SimConfig {
            dt: 0.01,
            controller: ControllerKind::Fixed,
            ..SimConfig::default()
        };
        let mut params = params;
        params.t_end = 20.0;
        let result = run(&params, &config);
        let trace = &result.trace;
        let last = trace.len() - 1;
        assert!(
            (trace.f_e[last] - algebra).abs() < 1e-6,
            "{}: simulated {} vs algebra {algebra}",
            preset.name(),
            trace.f_e[last]
        );
        // Estimates frozen, and the set-point missed.
        assert!(trace.k_hat.iter().all(|&k| k == params.k_hat_initial()));
        assert!(result.metrics.settling_time.is_none());
    }
}

#[test]
fn time_varying_setpoint_keeps_lyapunov_decreasing() {
    // docs/model.md's check: F_d = 1 + 0.3 sin(πt) on trial B.
    let mut params = Params::preset(Preset::TrialB);
    params.setpoint = Setpoint {
        shape: Shape::Sine,
        amplitude: Some(0.3),
        frequency: 0.5,
        ..Setpoint::constant(1.0)
    };
    let trace = run(&params, &accurate(0.001)).trace;
    let rise = largest_rise(&trace.lyapunov);
    assert!(rise <= 1e-9 * trace.lyapunov[0], "V rose by {rise:e}");
    let last = trace.len() - 1;
    assert!(
        (trace.b_hat[last] - 7.52).abs() < 0.01,
        "b̂_e = {}",
        trace.b_hat[last]
    );
    // F_e follows F_d with a lag but no longer sits on it.
    let tail = trace.len() / 2;
    let worst = (tail..trace.len())
        .map(|i| (trace.f_e[i] - trace.f_d[i]).abs())
        .fold(0.0, f64::max);
    assert!(worst > 0.01 && worst < 0.3, "lag error {worst}");
}

/// A step (C¹) and a ramp from 1 N to 2 N over [2, 2.5] s on trial B, 8 s.
fn shaped_setpoint(shape: Shape) -> Params {
    let mut params = Params::preset(Preset::TrialB);
    params.setpoint.shape = shape;
    params.set("fd2", 2.0).unwrap();
    params.set("t_end", 8.0).unwrap();
    params
}

#[test]
fn step_and_ramp_setpoints_are_tracked_with_v_non_increasing() {
    for shape in [Shape::Step, Shape::Ramp] {
        let params = shaped_setpoint(shape);
        let trace = run(&params, &accurate(0.001)).trace;
        // The f_d column is the shape: 1 N before t1, 2 N after the rise.
        assert_eq!(trace.f_d[1999], 1.0, "{shape:?}");
        assert_eq!(trace.f_d[2500], 2.0, "{shape:?}");
        assert!((trace.f_d[2250] - 1.5).abs() < 1e-12, "{shape:?} halfway");
        let rise = largest_rise(&trace.lyapunov);
        assert!(
            rise <= 1e-9 * trace.lyapunov[0],
            "{shape:?}: V rose by {rise:e}"
        );
        // F_e reaches the new level and k̂_e the tissue's k_e.
        let last = trace.len() - 1;
        assert!(
            (trace.f_e[last] - 2.0).abs() < 2e-3,
            "{shape:?}: F_e = {}",
            trace.f_e[last]
        );
        assert!(
            (trace.k_hat[last] - 50.0).abs() < 0.5,
            "{shape:?}: k̂_e = {}",
            trace.k_hat[last]
        );
        // A faster set-point shows a force lag while it moves.
        assert!(
            trace.f_e[2400] < trace.f_d[2400],
            "{shape:?}: no lag at 2.4 s"
        );
    }
}

#[test]
fn ramp_breakpoints_are_time_events_so_the_tolerance_does_not_matter_there() {
    // The ramp's Ḟ_d jumps at 2 s and 2.5 s: a step straddling a jump would
    // lose the integrator's order there and the runs at two tolerances would
    // disagree far more than their own errors.
    let params = shaped_setpoint(Shape::Ramp);
    let loose = run(&params, &accurate(0.01)).trace;
    let tight = run(
        &params,
        &SimConfig {
            dt: 0.01,
            tolerance: Tolerance::Custom {
                rtol: 1e-12,
                atol: 1e-15,
            },
            ..SimConfig::default()
        },
    )
    .trace;
    for (name, a, b) in [
        ("x", &loose.x, &tight.x),
        ("f_e", &loose.f_e, &tight.f_e),
        ("k_hat", &loose.k_hat, &tight.k_hat),
        ("f_in", &loose.f_in, &tight.f_in),
    ] {
        let scale = max_abs(b);
        let worst = a
            .iter()
            .zip(b)
            .map(|(p, q)| (p - q).abs())
            .fold(0.0, f64::max);
        assert!(worst <= 1e-7 * scale, "{name}: {worst:e} of {scale:e}");
    }
}

#[test]
fn ode45_defaults_show_the_wiggles_the_accurate_run_does_not() {
    let params = Params::preset(Preset::TrialB);
    let ode45 = SimConfig {
        tolerance: Tolerance::Ode45,
        ..accurate(0.001)
    };
    let coarse = run(&params, &ode45).trace;
    let fine = run(&params, &accurate(0.001)).trace;
    let worst = coarse
        .k_hat
        .iter()
        .zip(&fine.k_hat)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    // docs/model.md: ±1 in k̂_e around t = 0.6–1.4 s at ode45's defaults.
    assert!(worst > 0.1 && worst < 5.0, "k̂_e deviation {worst}");
}

#[test]
fn contact_onset_is_located_as_an_event() {
    let params = Params::preset(Preset::TrialB);
    let contact = |tolerance| {
        let config = SimConfig {
            tolerance,
            ..accurate(0.001)
        };
        run(&params, &config).metrics.contact_time.expect("touches")
    };
    let accurate_time = contact(Tolerance::Accurate);
    let tight_time = contact(Tolerance::Custom {
        rtol: 1e-12,
        atol: 1e-15,
    });
    let ode45_time = contact(Tolerance::Ode45);
    // Located on the dense output, not read off the 1 ms output grid.
    assert!(
        (accurate_time - tight_time).abs() < 1e-9,
        "{accurate_time} vs {tight_time}"
    );
    assert!(
        (ode45_time - tight_time).abs() < 1e-4,
        "{ode45_time} vs {tight_time}"
    );
    assert!((tight_time * 1000.0).fract() > 1e-3, "not on the grid");
    // The trace agrees: outside before, inside after.
    let trace = run(&params, &accurate(0.001)).trace;
    let row = (tight_time / 0.001) as usize;
    assert!(trace.x[row] <= params.x_e && trace.x[row + 1] > params.x_e);
    assert_eq!(trace.f_e[row], 0.0);
}

/// b̂_e converges with excitation and a small β (the page's note says so):
/// trial B with a ±0.8 N, 2 Hz sine set-point; with the paper's β it
/// barely leaves its initial 7.5 in 20 s while k̂_e swings about k_e.
#[test]
fn b_hat_converges_with_excitation_and_a_small_beta() {
    let b_hat_at = |beta: f64| {
        let mut params = Params::preset(Preset::TrialB);
        params.setpoint.shape = Shape::Sine;
        params.set("fd_amplitude", 0.8).unwrap();
        params.set("fd_frequency", 2.0).unwrap();
        params.set("beta", beta).unwrap();
        params.set("t_end", 20.0).unwrap();
        let trace = run(&params, &accurate(1.0)).trace;
        (trace.b_hat.clone(), trace.k_hat.clone())
    };
    let (small, _) = b_hat_at(1e-9);
    // Rows at t = 0, 1, …, 20 s.
    for (t, expected) in [(1, 41.93), (4, 16.70), (10, 10.37), (20, 10.003)] {
        assert!(
            (small[t] - expected).abs() < 0.01,
            "b̂_e({t}) = {}",
            small[t]
        );
    }
    let (paper, k_hat) = b_hat_at(1e-5);
    assert!((paper[20] - 7.5).abs() < 0.1, "b̂_e(20) = {}", paper[20]);
    let swing = k_hat[10..]
        .iter()
        .fold(0.0f64, |m, k| m.max((k - 50.0).abs()));
    assert!(swing > 0.01 && swing < 1.0, "k̂_e swings by {swing}");
}
