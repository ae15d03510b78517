//! `forcetrack bench`: whole simulations timed three ways, interleaved so
//! that the machine's drift affects each alike, and one right-hand-side
//! evaluation.

use std::hint::black_box;
use std::io::Write;
use std::time::Instant;

use forcetrack_core::integrator::OdeSystem;
use forcetrack_core::plant::PaperLoop;
use forcetrack_core::timing::{median, time_solves};
use forcetrack_core::{ClosedLoop, Params, SimConfig, State};

use crate::output::{Output, OutputError};
use crate::Failure;

/// Most timed runs of each kind: a million trial-B solves take about a
/// minute and a half at ode45's tolerances.
pub const MAX_RUNS: u64 = 1_000_000;

/// `value` with `decimals` digits after the point, or `n/a` when it is not
/// a finite number (a ratio over a time too short for the clock to see):
/// the line never holds a NaN or an ∞.
fn figure(value: f64, decimals: usize) -> String {
    if value.is_finite() {
        format!("{value:.decimals$}")
    } else {
        "n/a".to_string()
    }
}

/// Times `runs` simulations of each kind (with the output-grid trace and
/// metrics, as `simulate`; metrics only, as `metrics`; no observer at all,
/// the bare solve), one of each in turn, and one evaluation of the
/// right-hand side; prints one line of `key=value`.
pub fn bench(params: &Params, config: &SimConfig, runs: u64) -> Result<(), Failure> {
    if !(1..=MAX_RUNS).contains(&runs) {
        return Err(Failure::Input(format!(
            "--runs {runs} is out of range: allowed 1 to {MAX_RUNS}"
        )));
    }
    let started = Instant::now();
    let times = time_solves(params, config, runs as usize, 1, || {
        started.elapsed().as_secs_f64() * 1e6
    })?;
    let (per_run_us, metrics_us, solve_us, result) = (
        times.per_run_us,
        times.metrics_us,
        times.solve_us,
        times.result,
    );

    // One right-hand-side evaluation alone, in contact (the expensive branch),
    // at the state the trial reaches at a fifth of its horizon.
    let system = ClosedLoop::new(params, config.controller, config.tissue);
    let mid = result.trace.len() / 5;
    let state = State {
        x: result.trace.x[mid].max(params.x_e + 0.01),
        v: result.trace.v[mid],
        k_hat: result.trace.k_hat[mid],
        b_hat: result.trace.b_hat[mid],
    };
    // Each evaluation takes its input from the previous one's output (by a
    // negligible 1e-30 nudge), as the stages of a Runge–Kutta step do: this
    // times the latency of one evaluation, not the throughput of many
    // independent ones overlapped by the processor. All four components are
    // chained (`rhs_ns`), as in a stage; an earlier definition chained ẋ only
    // (`rhs_v_chain_ns`, kept for comparison), which let the powers of
    // x, k̂_e (constant inputs) overlap across evaluations and so understated
    // the latency.
    // Generic, not `&dyn Fn`: an indirect call per evaluation would be
    // timed with it (measured: 46 → 61 ns).
    fn time_chain_of(state: State, rates: impl Fn(f64, &State) -> State, all_four: bool) -> f64 {
        let evals = 1_000_000;
        let mut batches = Vec::with_capacity(9);
        for _ in 0..9 {
            let start = Instant::now();
            let mut input = state;
            for i in 0..evals {
                let rate = rates(black_box(i as f64 * 1e-9), black_box(&input));
                input.v = state.v + 1e-30 * rate.v;
                if all_four {
                    input.x = state.x + 1e-30 * rate.x;
                    input.k_hat = state.k_hat + 1e-30 * rate.k_hat;
                    input.b_hat = state.b_hat + 1e-30 * rate.b_hat;
                }
            }
            black_box(input);
            batches.push(start.elapsed().as_secs_f64() * 1e9 / evals as f64);
        }
        median(&mut batches)
    }
    let rates = |t: f64, input: &State| system.rates(t, input).0;
    let rhs_ns = time_chain_of(state, rates, true);
    let rhs_v_chain_ns = time_chain_of(state, rates, false);
    // The same chain through the paper's case's own evaluation (what the
    // solve uses natively when it holds: no branch for the actuator or the
    // set-point's shape), for comparison; `overhead` stays by `rhs_ns`.
    let rhs_paper_ns = system.paper_case().map(|case| {
        let paper = PaperLoop {
            system: &system,
            case,
        };
        let rates = |t: f64, input: &State| State::from_array(&paper.rhs(t, &input.to_array()));
        time_chain_of(state, rates, true)
    });
    if rhs_paper_ns.is_none() {
        // Said once, so that `n/a` in the line is not a mystery.
        let _ = writeln!(
            std::io::stderr(),
            "note: rhs_paper_ns=n/a: this run is not the paper's case (a continuous controller, f_max = ∞ and a constant F_d), which has its own evaluation"
        );
    }
    let stats = result.stats;
    let line = format!(
        "runs={runs} per_run_us={} metrics_us={} solve_us={} steps={} rejected_steps={} rhs_evals={} rhs_ns={} rhs_v_chain_ns={} rhs_paper_ns={} rows={} overhead={} metrics_overhead={} stiff_steps={} stiff_switches={}\n",
        figure(per_run_us, 2),
        figure(metrics_us, 2),
        figure(solve_us, 2),
        stats.steps,
        stats.rejected_steps,
        stats.rhs_evals,
        figure(rhs_ns, 2),
        figure(rhs_v_chain_ns, 2),
        rhs_paper_ns.map_or("n/a".to_string(), |ns| figure(ns, 2)),
        result.trace.len(),
        figure(per_run_us * 1e3 / (stats.rhs_evals as f64 * rhs_ns), 2),
        figure(metrics_us / solve_us, 3),
        stats.stiff_steps,
        stats.stiff_switches,
    );
    let mut out = Output::open(None).map_err(Failure::Input)?;
    out.write_all(line.as_bytes())
        .map_err(|e| OutputError::from_io(&e, "stdout"))?;
    Ok(out.commit()?)
}
