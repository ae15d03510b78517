//! The Dormand–Prince 5(4) integrator on problems with analytic solutions,
//! before trusting it on the controller.

use forcetrack_core::integrator::{Const, DimMin, Dopri5, OdeSystem, SolverOptions};
use forcetrack_core::{ClosedLoop, ControllerKind, Params, Preset, SimError, TissueKind};

struct Decay;
impl OdeSystem<1> for Decay {
    type Aux = ();
    fn rhs_aux(&self, _t: f64, y: &[f64; 1]) -> ([f64; 1], ()) {
        ([-y[0]], ())
    }
}

/// `y'' = −ω² y` as a first-order system; exact `y = cos ωt`.
struct Oscillator {
    omega: f64,
}
impl OdeSystem<2> for Oscillator {
    type Aux = ();
    fn rhs_aux(&self, _t: f64, y: &[f64; 2]) -> ([f64; 2], ()) {
        ([y[1], -self.omega * self.omega * y[0]], ())
    }
}

/// `y' = 5t⁴`: a quintic solution, which a 5th-order method integrates exactly.
struct Quartic;
impl OdeSystem<1> for Quartic {
    type Aux = ();
    fn rhs_aux(&self, t: f64, _y: &[f64; 1]) -> ([f64; 1], ()) {
        ([5.0 * t.powi(4)], ())
    }
}

fn options(rtol: f64, atol: f64) -> SolverOptions {
    SolverOptions {
        rtol,
        atol,
        max_steps: 100_000,
        h_max: f64::INFINITY,
        stiff_switch: true,
    }
}

fn max_diff<const N: usize>(a: &[f64; N], b: &[f64; N]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(p, q)| (p - q).abs())
        .fold(0.0, f64::max)
}

/// Integrates to `t_end`, checking the dense output against `exact` at 7
/// points inside every step; returns the largest end-point and dense errors.
fn solve<const N: usize, S: OdeSystem<N, Aux = ()>>(
    system: &S,
    y0: [f64; N],
    t_end: f64,
    opts: SolverOptions,
    exact: impl Fn(f64) -> [f64; N],
) -> (f64, f64, Dopri5<N, ()>)
where
    Const<N>: DimMin<Const<N>, Output = Const<N>>,
{
    let mut solver = Dopri5::new(system, 0.0, y0, t_end, opts);
    let (mut step_err, mut dense_err) = (0.0_f64, 0.0_f64);
    while solver.t() < t_end {
        solver.step(system, t_end).expect("step");
        let (a, b) = (solver.step_start(), solver.t());
        step_err = step_err.max(max_diff(solver.y(), &exact(b)));
        for k in 1..8 {
            let t = a + (b - a) * k as f64 / 8.0;
            dense_err = dense_err.max(max_diff(&solver.dense(t), &exact(t)));
        }
    }
    (step_err, dense_err, solver)
}

#[test]
fn exponential_decay_is_accurate_at_steps_and_between() {
    let (step_err, dense_err, solver) =
        solve(&Decay, [1.0], 5.0, options(1e-10, 1e-13), |t| [(-t).exp()]);
    assert_eq!(solver.t(), 5.0, "lands exactly on t_end");
    assert!(step_err < 1e-9, "step error {step_err:e}");
    assert!(dense_err < 1e-9, "dense error {dense_err:e}");
}

#[test]
fn oscillator_over_ten_periods() {
    let omega = 2.0 * std::f64::consts::PI;
    let exact = |t: f64| [(omega * t).cos(), -omega * (omega * t).sin()];
    let (step_err, dense_err, solver) = solve(
        &Oscillator { omega },
        [1.0, 0.0],
        10.0,
        options(1e-10, 1e-12),
        exact,
    );
    assert!(step_err < 1e-7, "step error {step_err:e}");
    assert!(dense_err < 1e-7, "dense error {dense_err:e}");
    let stats = solver.stats();
    // FSAL: 6 new evaluations per attempted step, plus the start and HINIT.
    assert_eq!(
        stats.rhs_evals,
        2 + 6 * (stats.steps + stats.rejected_steps)
    );
}

#[test]
fn global_error_falls_with_the_tolerance() {
    let omega = 1.0;
    let exact = |t: f64| [(omega * t).cos(), -(omega * t).sin()];
    let mut previous = f64::INFINITY;
    for rtol in [1e-4, 1e-6, 1e-8, 1e-10] {
        let (err, _, _) = solve(
            &Oscillator { omega },
            [1.0, 0.0],
            20.0,
            options(rtol, rtol * 1e-3),
            exact,
        );
        assert!(
            err < previous / 10.0,
            "rtol {rtol:e}: error {err:e} vs {previous:e}"
        );
        assert!(err < 1e3 * rtol, "rtol {rtol:e}: error {err:e}");
        previous = err;
    }
}

#[test]
fn quintic_polynomial_is_integrated_exactly() {
    let (step_err, _, solver) = solve(&Quartic, [0.0], 2.0, options(1e-6, 1e-9), |t| [t.powi(5)]);
    assert!(
        step_err < 1e-12,
        "a 5th-order method is exact here: {step_err:e}"
    );
    assert_eq!(solver.stats().rejected_steps, 0);
}

#[test]
fn step_budget_is_an_error_naming_the_time_reached() {
    let opts = SolverOptions {
        max_steps: 5,
        ..options(1e-12, 1e-14)
    };
    let mut solver = Dopri5::new(&Oscillator { omega: 50.0 }, 0.0, [1.0, 0.0], 100.0, opts);
    let error = loop {
        match solver.step(&Oscillator { omega: 50.0 }, 100.0) {
            Ok(_) => continue,
            Err(e) => break e,
        }
    };
    match error {
        SimError::StepBudget {
            time, max_steps, ..
        } => {
            assert_eq!(max_steps, 5);
            assert!(time > 0.0 && time < 100.0);
            assert_eq!(time, solver.t());
        }
        other => panic!("expected a step budget error, got {other}"),
    }
}

#[test]
fn restart_discards_the_rest_of_the_step() {
    let mut solver = Dopri5::new(&Decay, 0.0, [1.0], 1.0, options(1e-10, 1e-13));
    solver.step(&Decay, 1.0).unwrap();
    let mid = 0.5 * solver.t();
    let y_mid = solver.dense(mid);
    solver.restart(&Decay, mid, y_mid);
    assert_eq!(solver.t(), mid);
    while solver.t() < 1.0 {
        solver.step(&Decay, 1.0).unwrap();
    }
    assert!((solver.y()[0] - (-1.0_f64).exp()).abs() < 1e-9);
}

/// Trial B at α = 1e-9 over 60 s, the closed loop as an ODE (no events):
/// its adaptation loop rings with poles −12.5 ± 634i around a slow
/// convergence, and Dormand–Prince's step is held near 3 ms by its
/// stability long after the ringing has died out, keeping a ringing of its
/// own at the tolerance's level (±1.5e-8 in `k̂_e`). With the switch,
/// Rodas4 (its difference Jacobian, its `∂f/∂t`, its dense output) takes
/// over: the same states every 5 s and the same interpolated states on a
/// 7 ms grid, within ten times the relative tolerance of each component's
/// scale, in under a third of the evaluations.
#[test]
fn the_ringing_adaptation_loop_switches_to_rodas4_with_the_same_states() {
    let mut params = Params::preset(Preset::TrialB);
    params.alpha = 1e-9;
    let mut system = ClosedLoop::new(&params, ControllerKind::Adaptive, TissueKind::HuntCrossley);
    system.controller.lock_setpoint(0.0);
    let y0 = [
        params.x0,
        params.v0,
        params.k_hat_initial(),
        params.b_hat_initial(),
    ];
    let checkpoints: Vec<f64> = (1..=12).map(|i| 5.0 * i as f64).collect();
    let run = |stiff_switch: bool| {
        let opts = SolverOptions {
            stiff_switch,
            max_steps: 1_000_000,
            ..options(1e-9, 1e-12)
        };
        let mut solver = Dopri5::new(&system, 0.0, y0, 60.0, opts);
        // The step ends at the checkpoints, and the dense output every 7 ms
        // (a grid the steps do not land on).
        let (mut states, mut dense) = (Vec::new(), Vec::new());
        for &t_stop in &checkpoints {
            while solver.t() < t_stop {
                solver.step(&system, t_stop).expect("step");
                let end = solver.t();
                while (dense.len() + 1) as f64 * GRID <= end {
                    dense.push(solver.dense((dense.len() + 1) as f64 * GRID));
                }
            }
            states.push(*solver.y());
        }
        (states, dense, solver.stats())
    };
    const GRID: f64 = 0.007;
    let (switching, switching_dense, stats) = run(true);
    let (explicit, explicit_dense, explicit_stats) = run(false);
    println!("switching: {stats:?}; Dormand–Prince alone: {explicit_stats:?}");
    assert!(
        stats.stiff_switches >= 1 && stats.stiff_steps > 0,
        "{stats:?}"
    );
    assert!(
        3 * stats.rhs_evals < explicit_stats.rhs_evals,
        "{stats:?} against {explicit_stats:?}"
    );
    // Each component against its scale over the run (v's is its largest
    // speed), the same scale at every checkpoint.
    let scale = [0.2, 0.1, 50.0, 7.5];
    let worst = |a: &[[f64; 4]], b: &[[f64; 4]]| {
        assert_eq!(a.len(), b.len());
        let mut worst = [0.0_f64; 4];
        for (a, b) in a.iter().zip(b) {
            for i in 0..4 {
                worst[i] = worst[i].max((a[i] - b[i]).abs() / scale[i]);
            }
        }
        worst
    };
    let at_checkpoints = worst(&switching, &explicit);
    let between = worst(&switching_dense, &explicit_dense);
    println!(
        "worst relative differences (x, v, k_hat, b_hat): at the checkpoints {at_checkpoints:?}, on the 7 ms grid {between:?}"
    );
    assert_eq!(switching_dense.len(), 8571);
    for (i, w) in at_checkpoints.iter().chain(&between).enumerate() {
        assert!(*w < 1e-8, "component {}: {w:e}", i % 4);
    }
}
