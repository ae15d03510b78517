//! Timing whole runs for the benchmarks (`forcetrack bench` natively,
//! `Model.bench` in the page's wasm): the same three kinds of run, one of
//! each in turn so that a drifting machine slows them alike — with the
//! output-grid trace and the metrics (as `simulate`), metrics only (as
//! `metrics`, a gain-map cell), and the bare solve (no observer). The clock
//! is the caller's: `std::time::Instant` does not exist on
//! wasm32-unknown-unknown, where the page passes `performance.now()`.

use std::hint::black_box;

use crate::driver::{run, run_metrics, simulate, simulate_into, SimConfig, SimResult};
use crate::error::Error;

/// Medians of the three kinds of run, µs per run, and the last traced result.
#[derive(Debug, Clone)]
pub struct SolveTimes {
    /// With the output-grid trace and the metrics.
    pub per_run_us: f64,
    /// Metrics only, no trace.
    pub metrics_us: f64,
    /// No observer at all.
    pub solve_us: f64,
    /// The traced run (its counters and trace, e.g. for the row count).
    pub result: SimResult,
}

/// Median of samples (the upper one of an even count; reordered in place);
/// NaN for none.
pub fn median(samples: &mut [f64]) -> f64 {
    if samples.is_empty() {
        return f64::NAN;
    }
    let middle = samples.len() / 2;
    *samples.select_nth_unstable_by(middle, f64::total_cmp).1
}

/// Times `rounds` rounds of each kind, each timed over `batch` runs (a coarse
/// clock needs batches; natively 1 is fine), with `clock_us` returning µs.
pub fn time_solves(
    params: &crate::Params,
    config: &SimConfig,
    rounds: usize,
    batch: usize,
    clock_us: impl Fn() -> f64,
) -> Result<SolveTimes, Error> {
    let batch = batch.max(1);
    // Warm-up, and sizes the buffers; also refuses a grid too large to hold.
    let mut result = simulate(params, config)?;
    let mut samples = [
        Vec::with_capacity(rounds),
        Vec::with_capacity(rounds),
        Vec::with_capacity(rounds),
    ];
    for _ in 0..rounds {
        for (kind, sample) in samples.iter_mut().enumerate() {
            let started = clock_us();
            for _ in 0..batch {
                let (params, config) = (black_box(params), black_box(config));
                match kind {
                    0 => simulate_into(params, config, &mut result)?,
                    1 => drop(black_box(run_metrics(params, config)?)),
                    _ => drop(black_box(run(params, config, &mut [])?)),
                }
            }
            sample.push((clock_us() - started) / batch as f64);
        }
    }
    let [mut traced, mut metrics_only, mut bare] = samples;
    Ok(SolveTimes {
        per_run_us: median(&mut traced),
        metrics_us: median(&mut metrics_only),
        solve_us: median(&mut bare),
        result,
    })
}
