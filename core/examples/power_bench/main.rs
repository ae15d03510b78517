//! Micro-benchmark of `power::Power::pow` against `f64::powf`: latency (a
//! dependent chain) and throughput (independent calls, summed), for the
//! simulation's exponents and bases. Timings only, no assertions.
//!
//! ```sh
//! cargo run --release -p forcetrack-core --example power_bench [ROUNDS]
//! ```
//!
//! Each figure is the minimum over ROUNDS (default 9) interleaved rounds
//! (the median in brackets) of ns per call; the chains have the cost of the
//! loop and the nudge (`chain_none`) subtracted. For wasm32 the same loops
//! are built for `wasm32-unknown-unknown` and timed under node (see
//! `kernels.rs` for how; the figures are in the docs of `power`).

mod kernels;

use forcetrack_core::power::Power;
use kernels::{chain_none, chain_power, chain_powf, inputs, sum_power, sum_powf, CASES};
use std::hint::black_box;
use std::time::Instant;

const COUNT: usize = 4096;
const REPS: usize = 50;

/// ns per call of `f` over `COUNT × REPS` calls.
fn time(f: impl Fn() -> f64) -> f64 {
    let start = Instant::now();
    black_box(f());
    start.elapsed().as_secs_f64() * 1e9 / (COUNT * REPS) as f64
}

fn min_median(mut v: Vec<f64>) -> (f64, f64) {
    v.sort_by(f64::total_cmp);
    (v[0], v[v.len() / 2])
}

fn main() {
    let rounds: usize = std::env::args()
        .nth(1)
        .map(|a| a.parse().expect("ROUNDS: a number"))
        .unwrap_or(9);
    let sets: Vec<Vec<f64>> = CASES
        .iter()
        .enumerate()
        .map(|(i, &(_, _, lo, hi))| inputs(lo, hi, COUNT, i as u64 + 1))
        .collect();
    // [case][chain powf, chain Power, sum powf, sum Power], and the baseline.
    let mut samples = vec![vec![Vec::new(); 4]; CASES.len()];
    let mut baseline = Vec::new();
    for _ in 0..rounds {
        baseline.push(time(|| chain_none(&sets[0], REPS)));
        for (i, &(_, y, _, _)) in CASES.iter().enumerate() {
            let xs = &sets[i];
            let power = Power::new(y);
            samples[i][0].push(time(|| chain_powf(y, xs, REPS)));
            samples[i][1].push(time(|| chain_power(&power, xs, REPS)));
            samples[i][2].push(time(|| sum_powf(y, xs, REPS)));
            samples[i][3].push(time(|| sum_power(&power, xs, REPS)));
        }
    }
    let (base, base_median) = min_median(baseline);
    println!(
        "ns per call, min over {rounds} rounds [median]; chains less the loop's {base:.2} [{base_median:.2}] ns"
    );
    println!(
        "{:<26} {:>16} {:>16} {:>7} {:>16} {:>16} {:>7}",
        "case", "latency powf", "latency Power", "ratio", "thruput powf", "thruput Power", "ratio"
    );
    for (i, &(name, _, _, _)) in CASES.iter().enumerate() {
        let figures: Vec<(f64, f64)> = samples[i].drain(..).map(min_median).collect();
        let lat = |j: usize| (figures[j].0 - base, figures[j].1 - base_median);
        let (lf, lp) = (lat(0), lat(1));
        let (tf, tp) = (figures[2], figures[3]);
        println!(
            "{name:<26} {:>7.2} [{:>6.2}] {:>7.2} [{:>6.2}] {:>6.2}x {:>7.2} [{:>6.2}] {:>7.2} [{:>6.2}] {:>6.2}x",
            lf.0,
            lf.1,
            lp.0,
            lp.1,
            lf.0 / lp.0,
            tf.0,
            tf.1,
            tp.0,
            tp.1,
            tf.0 / tp.0
        );
    }
}
