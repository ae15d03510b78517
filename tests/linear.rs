//! The linearised closed loop: the analytic Jacobian against central
//! differences of the right-hand side itself, the equilibrium, and the poles
//! docs/model.md lists (computed independently of this code, by finite differences of
//! the reference's right-hand side).

use forcetrack_core::linear::{equilibrium, jacobian, linearise, poles, Pole};
use forcetrack_core::{ClosedLoop, ControllerKind, Params, Preset, SimConfig, State, TissueKind};

/// Central differences of `ClosedLoop::rates`, step scaled to each component.
fn numeric_jacobian(system: &ClosedLoop, state: &State) -> [[f64; 4]; 4] {
    let y = state.to_array();
    let mut out = [[0.0; 4]; 4];
    for j in 0..4 {
        let h = 1e-6 * y[j].abs().max(1e-3);
        let (mut up, mut down) = (y, y);
        up[j] += h;
        down[j] -= h;
        let f_up = system.rates(0.0, &State::from_array(&up)).0.to_array();
        let f_down = system.rates(0.0, &State::from_array(&down)).0.to_array();
        for i in 0..4 {
            out[i][j] = (f_up[i] - f_down[i]) / (2.0 * h);
        }
    }
    out
}

#[test]
fn the_analytic_jacobian_is_the_derivative_of_the_right_hand_side() {
    // States away from rest (σ, ẋ, k̃_e all non-zero), in contact.
    let states = [
        State {
            x: 0.2,
            v: 0.05,
            k_hat: 40.0,
            b_hat: 7.0,
        },
        State {
            x: 0.25,
            v: -0.1,
            k_hat: 65.0,
            b_hat: 12.0,
        },
        State {
            x: 0.13,
            v: 0.3,
            k_hat: 20.0,
            b_hat: -3.0,
        },
    ];
    let mut mismatched = Params::preset(Preset::TrialB);
    mismatched.set("n_model", 1.6).unwrap();
    mismatched.set("m_model", 1.3).unwrap();
    mismatched.set("b_model", 0.2).unwrap();
    mismatched.set("xe_model", 0.095).unwrap();
    let cases = [
        (
            "trial B",
            Params::preset(Preset::TrialB),
            ControllerKind::Adaptive,
            TissueKind::HuntCrossley,
        ),
        (
            "trial A",
            Params::preset(Preset::TrialA),
            ControllerKind::Adaptive,
            TissueKind::HuntCrossley,
        ),
        (
            "Kelvin–Voigt",
            Params::preset(Preset::TrialB),
            ControllerKind::Adaptive,
            TissueKind::KelvinVoigt,
        ),
        (
            "frozen",
            Params::preset(Preset::TrialB),
            ControllerKind::Fixed,
            TissueKind::HuntCrossley,
        ),
        (
            "model mismatch",
            mismatched,
            ControllerKind::Adaptive,
            TissueKind::HuntCrossley,
        ),
    ];
    let mut checked = 0;
    for (name, params, controller, tissue) in cases {
        let system = ClosedLoop::new(&params, controller, tissue);
        for state in &states {
            let analytic = jacobian(&system, state).unwrap();
            let numeric = numeric_jacobian(&system, state);
            let scale = numeric
                .iter()
                .flatten()
                .fold(0.0_f64, |m, v| m.max(v.abs()));
            for i in 0..4 {
                for j in 0..4 {
                    let gap = (analytic[i][j] - numeric[i][j]).abs();
                    assert!(
                        gap <= 1e-6 * scale,
                        "{name} at {state:?}: ∂f{i}/∂y{j} analytic {} numeric {}",
                        analytic[i][j],
                        numeric[i][j]
                    );
                    checked += 1;
                }
            }
        }
    }
    assert_eq!(checked, 5 * 3 * 16);
}

fn close(pole: &Pole, re: f64, im: f64, tolerance: f64) -> bool {
    (pole.re - re).abs() <= tolerance && (pole.im - im).abs() <= tolerance
}

#[test]
fn trial_b_poles_are_those_model_md_lists() {
    let (found, _) = linearise(&Params::preset(Preset::TrialB), &SimConfig::default()).unwrap();
    let state = found.equilibrium;
    // At rest: ẋ = 0, k̂_e = k_e, F_e = F_d at x = x*_r = x_e + (F_d/k_e)^(1/n).
    assert!(state.v.abs() < 1e-12);
    assert!((state.k_hat - 50.0).abs() < 1e-9);
    assert!((state.x - (0.1 + (1.0_f64 / 50.0).powf(1.0 / 1.8))).abs() < 1e-12);
    assert!((state.b_hat - 7.5215).abs() < 5e-4, "b̂_e = {}", state.b_hat);
    // b̂_e at its final value: −12.531 ± 62.195 i, −1.9874, 0 (to the printed digits).
    let p = &found.poles;
    assert_eq!(p.len(), 4);
    assert!(close(&p[0], 0.0, 0.0, 1e-9), "{p:?}");
    assert!(close(&p[1], -1.9874, 0.0, 5e-5), "{p:?}");
    assert!(close(&p[2], -12.531, 62.195, 5e-4), "{p:?}");
    assert!(close(&p[3], -12.531, -62.195, 5e-4), "{p:?}");
    let predicted = found.predicted_settling_time().unwrap();
    assert!((predicted - 4.0 / 1.9874).abs() < 1e-3, "{predicted}");

    // b̂_e = b_e: −12.500 ± 61.998 i, −2 = −B_t/M_t, 0.
    let system = ClosedLoop::new(
        &Params::preset(Preset::TrialB),
        ControllerKind::Adaptive,
        TissueKind::HuntCrossley,
    );
    let at_truth = State {
        b_hat: 10.0,
        ..state
    };
    let (rest, _) = equilibrium(&system, &at_truth).unwrap();
    assert_eq!(rest.b_hat, 10.0);
    let p = poles(&jacobian(&system, &rest).unwrap());
    assert!(close(&p[0], 0.0, 0.0, 1e-9), "{p:?}");
    assert!(close(&p[1], -2.0, 0.0, 5e-4), "{p:?}");
    assert!(close(&p[2], -12.5, 61.998, 5e-4), "{p:?}");
}

#[test]
fn trial_a_poles_are_those_model_md_lists() {
    let (found, _) = linearise(&Params::preset(Preset::TrialA), &SimConfig::default()).unwrap();
    let p = &found.poles;
    assert!(close(&p[1], -1.9909, 0.0, 5e-5), "{p:?}");
    assert!(close(&p[2], -12.512, 15.358, 5e-4), "{p:?}");
}

#[test]
fn the_poles_move_with_k() {
    // σ̇ = −Kσ − (M_t/m)F̃_e: a larger K damps the adaptation ringing harder.
    let mut damped = Vec::new();
    for k in [10.0, 25.0, 60.0] {
        let mut params = Params::preset(Preset::TrialB);
        params.set("k", k).unwrap();
        let (found, _) = linearise(&params, &SimConfig::default()).unwrap();
        let ringing = found.poles.iter().find(|p| p.im > 0.0).copied();
        damped.push(ringing.map_or(f64::NEG_INFINITY, |p| p.re));
    }
    assert!(damped[0] > damped[1] && damped[1] > damped[2], "{damped:?}");
}

#[test]
fn a_run_that_never_touches_has_no_linearisation_and_says_why() {
    let mut params = Params::preset(Preset::TrialB);
    params.set("fd", 1e-3).unwrap();
    params.set("t_end", 0.01).unwrap();
    let error = linearise(&params, &SimConfig::default())
        .unwrap_err()
        .to_string();
    assert!(error.contains("out of contact"), "{error}");
}
