//! The controller on a real computer: sampling converges to the continuous
//! controller as `T_s → 0`, zero noise is the noiseless run bit for bit, a
//! seed is one run (here and in wasm: `tests/data/noisy-run.txt`, which
//! web/tests/browser.rs checks too), saturation is never exceeded.

use forcetrack_core::{Params, Preset, SimConfig, Trace};
use forcetrack_tests::{max_abs, run};

fn sampled(ts: f64) -> Params {
    let mut params = Params::preset(Preset::TrialB);
    params.set("ts", ts).unwrap();
    params
}

/// Largest |a − b| over the run, relative to b's largest magnitude.
fn relative_gap(a: &[f64], b: &[f64]) -> f64 {
    let gap = a
        .iter()
        .zip(b)
        .map(|(p, q)| (p - q).abs())
        .fold(0.0, f64::max);
    gap / max_abs(b)
}

#[test]
fn sampling_converges_to_the_continuous_controller_in_proportion_to_ts() {
    let config = SimConfig::default();
    let continuous = run(&Params::preset(Preset::TrialB), &config).trace;
    let gaps: Vec<f64> = [0.004, 0.002, 0.001, 0.0005]
        .iter()
        .map(|&ts| relative_gap(&run(&sampled(ts), &config).trace.f_e, &continuous.f_e))
        .collect();
    println!("F_e gap to the continuous run at ts = 4, 2, 1, 0.5 ms: {gaps:?}");
    // Halving ts from 2 ms halves the error (first order, as forward Euler
    // and the zero-order hold are). From 4 ms it shrinks faster: 4 ms is
    // past the sampled loop's stability limit for trial B, 2.80 ms (K = 25
    // and the 62 rad/s adaptation ringing; the test below).
    assert!(gaps[0] > 2.0 * gaps[1], "{gaps:?}");
    for pair in gaps[1..].windows(2) {
        let ratio = pair[0] / pair[1];
        assert!((1.7..=2.3).contains(&ratio), "{gaps:?}: ratio {ratio}");
    }
    assert!(gaps[3] < 5e-3, "{gaps:?}");
}

fn noisy(seed: f64, noise_x: f64, noise_v: f64) -> Params {
    let mut params = sampled(0.001);
    params.set("seed", seed).unwrap();
    params.set("noise_x", noise_x).unwrap();
    params.set("noise_v", noise_v).unwrap();
    params
}

fn columns(trace: &Trace) -> Vec<Vec<f64>> {
    trace
        .csv_columns()
        .iter()
        .map(|(_, c)| c.to_vec())
        .collect()
}

#[test]
fn zero_noise_is_the_noiseless_run_bit_for_bit_and_a_seed_is_one_run() {
    let config = SimConfig::default();
    let noiseless = columns(&run(&sampled(0.001), &config).trace);
    // The draws are made whatever the deviations: with both at zero no seed shows.
    for seed in [1.0, 7.0, 4294967295.0] {
        assert_eq!(
            columns(&run(&noisy(seed, 0.0, 0.0), &config).trace),
            noiseless
        );
    }
    let first = columns(&run(&noisy(42.0, 1e-4, 1e-3), &config).trace);
    let again = columns(&run(&noisy(42.0, 1e-4, 1e-3), &config).trace);
    let other = columns(&run(&noisy(43.0, 1e-4, 1e-3), &config).trace);
    assert_eq!(first, again);
    assert_ne!(first, other);
    assert_ne!(first, noiseless);
}

/// The noisy run whose values `tests/data/noisy-run.txt` holds (the wasm
/// test runs the same): trial B sampled at 1 ms, noise 1e-4 m and 1e-3 m/s,
/// seed 42, 1 s, a row every 0.1 s.
pub fn golden_run() -> Trace {
    let mut params = noisy(42.0, 1e-4, 1e-3);
    params.set("t_end", 1.0).unwrap();
    run(
        &params,
        &SimConfig {
            dt: 0.1,
            ..SimConfig::default()
        },
    )
    .trace
}

#[test]
fn the_noisy_run_is_the_one_on_record() {
    let trace = golden_run();
    let text = forcetrack_tests::golden_lines(&trace).join("\n") + "\n";
    let path = format!("{}/data/noisy-run.txt", env!("CARGO_MANIFEST_DIR"));
    if std::env::var_os("FORCETRACK_WRITE_GOLDEN").is_some() {
        std::fs::write(&path, &text).unwrap();
    }
    let on_record = std::fs::read_to_string(&path).unwrap_or_else(|_| {
        panic!("{path} is missing: FORCETRACK_WRITE_GOLDEN=1 cargo test writes it")
    });
    assert_eq!(
        text, on_record,
        "the noisy run changed (bits of x and f_in per row)"
    );
}

#[test]
fn saturation_is_never_exceeded() {
    let config = SimConfig {
        dt: 1e-4,
        ..SimConfig::default()
    };
    let mut checked = 0;
    for ts in [0.0, 0.001] {
        for f_max in [2.0, 5.0] {
            let mut params = sampled(ts);
            params.set("f_max", f_max).unwrap();
            let trace = run(&params, &config).trace;
            let peak = max_abs(&trace.f_in);
            assert!(
                peak <= f_max,
                "ts {ts}, f_max {f_max}: |F_in| reached {peak}"
            );
            // It binds: the unsaturated run needs 7.2 N.
            assert_eq!(peak, f_max, "ts {ts}: the bound was never reached");
            checked += 1;
        }
    }
    assert_eq!(checked, 4);
}

#[test]
fn a_stable_sampled_run_does_not_depend_on_the_tolerance() {
    // Between instants the plant is smooth and each instant is a time
    // event, so the integrator's tolerance shows only in its own error.
    let params = noisy(42.0, 1e-4, 1e-3);
    let default = run(
        &params,
        &SimConfig {
            dt: 0.01,
            ..SimConfig::default()
        },
    )
    .trace;
    let tight = run(
        &params,
        &SimConfig {
            dt: 0.01,
            tolerance: forcetrack_core::Tolerance::Custom {
                rtol: 1e-12,
                atol: 1e-15,
            },
            ..SimConfig::default()
        },
    )
    .trace;
    for ((name, a), (_, b)) in default.csv_columns().iter().zip(tight.csv_columns()) {
        let gap = relative_gap(a, b);
        assert!(gap <= 1e-7, "{name}: {gap:e}");
    }
}

/// Does a run sampled at `ts` (s), started a micrometre from the
/// equilibrium `rest` of `params`, move away from it? The largest `|x − x*|`
/// over the last tenth of the run against the tenth before it and against
/// the micrometre, the run 2,000 periods long and at least 4 s (the slowest
/// mode, x following x_r at B_t/M_t = 2/s, has died out by then). A run
/// that diverges, or settles into a cycle (contact lost and regained), does.
fn grows_from_rest(params: &Params, rest: &forcetrack_core::State, ts: f64) -> bool {
    let offset = 1e-6;
    let mut near = params.clone();
    for (name, value) in [
        ("ts", ts),
        ("t_end", (2000.0 * ts).max(4.0)),
        ("x0", rest.x + offset),
        ("v0", 0.0),
        ("k_hat0", rest.k_hat),
        ("b_hat0", rest.b_hat),
    ] {
        near.set(name, value).unwrap();
    }
    let config = SimConfig {
        dt: ts / 2.0,
        ..SimConfig::default()
    };
    let Ok(result) = forcetrack_core::simulate(&near, &config) else {
        return true;
    };
    let trace = result.trace;
    let window = |from: f64, to: f64| {
        trace
            .t
            .iter()
            .zip(&trace.x)
            .filter(|(t, _)| (from * near.t_end..to * near.t_end).contains(*t))
            .map(|(_, x)| (x - rest.x).abs())
            .fold(0.0, f64::max)
    };
    let last = window(0.9, 1.01);
    last > window(0.8, 0.9) || last > offset
}

/// The stability limit found by simulation alone: geometric bisection of
/// `ts` between 0.5 and 20 ms on [`grows_from_rest`], to 1 %.
fn simulated_limit(params: &Params, rest: &forcetrack_core::State) -> f64 {
    let (mut low, mut high) = (5e-4, 2e-2);
    assert!(!grows_from_rest(params, rest, low), "stable at {low} s");
    assert!(grows_from_rest(params, rest, high), "unstable at {high} s");
    while high / low > 1.01 {
        let middle = (low * high).sqrt();
        if grows_from_rest(params, rest, middle) {
            high = middle;
        } else {
            low = middle;
        }
    }
    (low * high).sqrt()
}

#[test]
fn the_predicted_sampled_stability_limit_is_the_simulated_one_within_5_percent() {
    let config = SimConfig::default();
    let trial_b = Params::preset(Preset::TrialB);
    let mut alpha_doubled = trial_b.clone();
    alpha_doubled.set("alpha", 2e-7).unwrap();
    let mut f_d_2 = trial_b.clone();
    f_d_2.set("fd", 2.0).unwrap();
    let mut delayed = trial_b.clone();
    delayed.set("delay_samples", 1.0).unwrap();
    let mut differenced = trial_b.clone();
    differenced.implementation.velocity = forcetrack_core::implementation::Velocity::Difference;
    for (name, params) in [
        ("trial B", trial_b),
        ("α doubled", alpha_doubled),
        ("F_d = 2 N", f_d_2),
        ("one-sample delay", delayed),
        ("velocity by backward difference", differenced),
    ] {
        let (found, _) =
            forcetrack_core::sampled_linear::sampled_stability(&params, &config).unwrap();
        let predicted = found.limit.value().expect("a limit below 1 s");
        let simulated = simulated_limit(&params, &found.linearisation.equilibrium);
        println!("{name}: predicted {predicted} s, simulated {simulated} s");
        assert!(
            (simulated / predicted - 1.0).abs() < 0.05,
            "{name}: predicted {predicted} s, simulated {simulated} s"
        );
    }
}

/// Checks at each accepted step's end of a continuous run that, where the
/// actuator is at its limit, the estimates do not move.
struct FrozenWhileSaturated {
    f_max: f64,
    saturated_points: usize,
    moving: Vec<String>,
}

impl forcetrack_core::Observer for FrozenWhileSaturated {
    fn start(
        &mut self,
        _: &forcetrack_core::ClosedLoop,
        _: &forcetrack_core::Point,
    ) -> std::ops::ControlFlow<()> {
        std::ops::ControlFlow::Continue(())
    }
    fn step(&mut self, step: &forcetrack_core::StepView) -> std::ops::ControlFlow<()> {
        let end = step.end;
        if end.eval.control.f_in.abs() >= self.f_max {
            self.saturated_points += 1;
            if end.rate[2] != 0.0 || end.rate[3] != 0.0 {
                self.moving
                    .push(format!("t = {}: rates {:?}", end.t, end.rate));
            }
        }
        std::ops::ControlFlow::Continue(())
    }
    fn finish(
        &mut self,
        _: &forcetrack_core::ClosedLoop,
        _: &forcetrack_core::Point,
    ) -> std::ops::ControlFlow<()> {
        std::ops::ControlFlow::Continue(())
    }
}

fn saturated(ts: f64, anti_windup: f64) -> Params {
    let mut params = sampled(ts);
    params.set("f_max", 0.5).unwrap();
    params.set("anti_windup", anti_windup).unwrap();
    params.set("t_end", 10.0).unwrap();
    params
}

/// With `anti_windup = 1` the estimates stand still while `|F_in|` is at
/// `f_max`, continuous and sampled, and `k̂_e` peaks far lower than without
/// (139 against 275 N/mⁿ, k_e = 50). Not at the truth: where the
/// adaptation itself brings the law's force back under the limit, the loop
/// slides along it and `k̂_e` creeps up until it no longer can (F_d = 1 N
/// needs more than 0.5 N).
#[test]
fn with_anti_windup_the_estimates_stand_still_while_the_actuator_saturates() {
    let config = SimConfig::default();
    let mut check = FrozenWhileSaturated {
        f_max: 0.5,
        saturated_points: 0,
        moving: Vec::new(),
    };
    forcetrack_core::run(&saturated(0.0, 1.0), &config, &mut [&mut check]).unwrap();
    assert!(check.saturated_points > 100, "{}", check.saturated_points);
    assert!(
        check.moving.is_empty(),
        "{:?}",
        &check.moving[..5.min(check.moving.len())]
    );
    // Sampled: a row in the middle of each period; where the force held
    // over period j is at the limit, period j + 1 has the same estimates.
    let ts = 0.001;
    let rows = run(
        &saturated(ts, 1.0),
        &SimConfig {
            dt: ts / 2.0,
            ..SimConfig::default()
        },
    )
    .trace;
    let mut frozen_periods = 0;
    for j in (1..rows.len() - 2).step_by(2) {
        if rows.f_in[j].abs() >= 0.5 {
            frozen_periods += 1;
            assert_eq!(rows.k_hat[j + 2], rows.k_hat[j], "t = {}", rows.t[j]);
            assert_eq!(rows.b_hat[j + 2], rows.b_hat[j], "t = {}", rows.t[j]);
        }
    }
    assert!(frozen_periods > 100, "{frozen_periods}");
    for ts in [0.0, 0.001] {
        let peak = |anti_windup| max_abs(&run(&saturated(ts, anti_windup), &config).trace.k_hat);
        let (without, with) = (peak(0.0), peak(1.0));
        println!("ts {ts}: peak k̂_e {without} without anti-windup, {with} with");
        assert!(with < 0.6 * without, "ts {ts}: {with} against {without}");
    }
}
