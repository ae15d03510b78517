//! `forcetrack-callgrind MODE [RUNS]`: trial B at ode45's tolerances, RUNS
//! times (300 by default), for `valgrind --tool=callgrind` (see Cargo.toml).
use forcetrack_core::driver::{run, run_metrics, simulate_into, SimConfig, SimResult, Tolerance};
use forcetrack_core::params::{Params, Preset};

fn main() {
    let mode = std::env::args().nth(1).unwrap_or_default();
    let runs: usize = std::env::args()
        .nth(2)
        .map(|s| s.parse().expect("RUNS is a whole number"))
        .unwrap_or(300);
    let params = Params::preset(Preset::TrialB);
    let mut config = SimConfig {
        dt: params.t_end,
        tolerance: Tolerance::Ode45,
        ..SimConfig::default()
    };
    match mode.as_str() {
        "trace" => config.dt = 0.001,
        "accurate" => {
            config.dt = 0.001;
            config.tolerance = Tolerance::Accurate;
        }
        "solve" | "metrics" | "per-run" => {}
        other => panic!("unknown mode '{other}': solve, metrics, per-run, trace or accurate"),
    }
    let mut evaluations = 0;
    let mut result = SimResult::default();
    for _ in 0..runs {
        let stats = match mode.as_str() {
            "solve" => run(&params, &config, &mut []).expect("trial B runs"),
            "metrics" => run_metrics(&params, &config).expect("trial B runs").1,
            _ => {
                simulate_into(&params, &config, &mut result).expect("trial B runs");
                result.stats
            }
        };
        evaluations += stats.rhs_evals;
    }
    println!("{evaluations} evaluations");
}
