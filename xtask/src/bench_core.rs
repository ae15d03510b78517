//! `cargo xtask bench-core`: the core's speed measured so that a noisy
//! machine cannot flatter it. scipy's `solve_ivp` (`bench/scipy_trial_b.py`),
//! `forcetrack bench` and the same solve in the page's wasm in headless
//! Chromium (`e2e/bench-core.mjs`, through the page's `Model`) run
//! interleaved, round after round (scipy, native, wasm, scipy, …); each
//! side's figure is the minimum over rounds of its per-round median, and the
//! spread over rounds is printed beside it. This machine's speed drifts by up to 1.7× from one minute to
//! the next; a single pair of medians can read anything from 80× to 140×.
//!
//! numpy and scipy are installed (once) into a virtual environment in
//! cargo's target directory when the system Python lacks them.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;

use crate::tools::Tools;
use crate::{build_web, cargo_cmd, option_value, repo_root, run_page_script, step, TaskResult};

/// Rounds by default, and the least allowed.
const DEFAULT_ROUNDS: usize = 5;
const MIN_ROUNDS: usize = 3;
/// scipy solves per round (each ~7–15 ms) and forcetrack solves per round.
const SCIPY_RUNS: &str = "60";
const FORCETRACK_RUNS: &str = "3000";

/// `key=value` words of one line.
fn parse_keys(line: &str) -> BTreeMap<String, String> {
    line.split_whitespace()
        .filter_map(|word| word.split_once('='))
        .map(|(k, v)| (k.to_string(), v.to_string()))
        .collect()
}

fn number(keys: &BTreeMap<String, String>, key: &str, what: &str) -> TaskResult<f64> {
    keys.get(key)
        .and_then(|v| v.parse().ok())
        .ok_or_else(|| format!("{what}: no number for `{key}` in its output"))
}

/// Minimum and maximum of a side's per-round figures.
pub(crate) fn spread(values: &[f64]) -> (f64, f64) {
    values
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| {
            (lo.min(v), hi.max(v))
        })
}

/// Spread of `numerator / (denominator · scale)` taken round by round (both
/// sides of a round ran in the same minute): what the minima over rounds,
/// each side's from its own best round, hide.
pub(crate) fn round_ratios(numerators: &[f64], denominators: &[f64], scale: f64) -> (f64, f64) {
    let ratios: Vec<f64> = numerators
        .iter()
        .zip(denominators)
        .map(|(n, d)| n / (d * scale))
        .collect();
    spread(&ratios)
}

/// A Python with numpy and scipy: the system's if it has them, else a venv
/// made (once) in the target directory.
fn python_with_scipy(tools: &Tools) -> TaskResult<PathBuf> {
    let has_scipy = |python: &Path| {
        Command::new(python)
            .args(["-c", "import numpy, scipy"])
            .output()
            .is_ok_and(|out| out.status.success())
    };
    let system = PathBuf::from("python3");
    if has_scipy(&system) {
        return Ok(system);
    }
    let venv = tools.target_dir().join("bench-venv");
    let python = venv.join("bin").join("python3");
    if !has_scipy(&python) {
        let mut make = Command::new("python3");
        make.args(["-m", "venv"]).arg(&venv);
        step("create a Python venv for the scipy baseline", make)?;
        let mut install = Command::new(&python);
        install.args(["-m", "pip", "install", "--quiet", "numpy", "scipy"]);
        step("pip install numpy scipy (the baseline only)", install)?;
    }
    Ok(python)
}

fn capture(mut command: Command, what: &str) -> TaskResult<String> {
    let output = command
        .output()
        .map_err(|e| format!("{what}: could not start: {e}"))?;
    if !output.status.success() {
        return Err(format!(
            "{what} failed ({}): {}",
            output.status,
            String::from_utf8_lossy(&output.stderr).trim()
        ));
    }
    Ok(String::from_utf8_lossy(&output.stdout).into_owned())
}

/// Parses `--rounds N` of the benchmark task `task` (`bench-core`,
/// `bench-sweep`): 5 by default, 3 to 100.
pub fn parse_rounds(args: &[String], task: &str) -> TaskResult<usize> {
    let Some(value) = option_value(args, "--rounds", task)? else {
        return Ok(DEFAULT_ROUNDS);
    };
    value
        .parse()
        .ok()
        .filter(|n| (MIN_ROUNDS..=100).contains(n))
        .ok_or_else(|| format!("`--rounds {value}` is out of range: allowed {MIN_ROUNDS} to 100"))
}

/// Per-round figures of each side.
#[derive(Debug, Default)]
struct Rounds {
    scipy_event_us: Vec<f64>,
    scipy_plain_us: Vec<f64>,
    per_run_us: Vec<f64>,
    solve_us: Vec<f64>,
    metrics_us: Vec<f64>,
    rhs_ns: Vec<f64>,
    rhs_v_chain_ns: Vec<f64>,
    rhs_evals: f64,
    wasm_per_run_us: Vec<f64>,
    wasm_solve_us: Vec<f64>,
}

/// Builds the CLI in release (what the benchmarks time) and returns its path.
pub fn release_cli(tools: &Tools) -> TaskResult<PathBuf> {
    step(
        "release build of the CLI",
        cargo_cmd(
            &tools.cargo(),
            &["build", "--release", "-p", "forcetrack-cli"],
        ),
    )?;
    Ok(tools.target_dir().join("release").join("forcetrack"))
}

pub fn bench_core(rounds: usize) -> TaskResult {
    let tools = Tools::new()?;
    let forcetrack = release_cli(&tools)?;
    let python = python_with_scipy(&tools)?;
    let script = repo_root().join("bench").join("scipy_trial_b.py");
    build_web(&tools)?;
    let browser = tools.browser()?;
    tools.npm_packages()?;

    let mut seen = Rounds::default();
    for round in 1..=rounds {
        let mut scipy = Command::new(&python);
        scipy.arg(&script).arg(SCIPY_RUNS);
        for line in capture(scipy, "scipy baseline")?.lines() {
            let keys = parse_keys(line);
            let us = number(&keys, "per_run_us", "scipy baseline")?;
            match keys.get("events").map(String::as_str) {
                Some("True") => seen.scipy_event_us.push(us),
                Some("False") => seen.scipy_plain_us.push(us),
                _ => {}
            }
        }
        let mut native = Command::new(&forcetrack);
        native.args([
            "bench",
            "--preset",
            "trial-b",
            "--ode45",
            "--dt",
            "5",
            "--runs",
            FORCETRACK_RUNS,
        ]);
        let line = capture(native, "forcetrack bench")?;
        let keys = parse_keys(&line);
        let what = "forcetrack bench";
        seen.per_run_us.push(number(&keys, "per_run_us", what)?);
        seen.solve_us.push(number(&keys, "solve_us", what)?);
        seen.metrics_us.push(number(&keys, "metrics_us", what)?);
        seen.rhs_ns.push(number(&keys, "rhs_ns", what)?);
        seen.rhs_v_chain_ns
            .push(number(&keys, "rhs_v_chain_ns", what)?);
        seen.rhs_evals = number(&keys, "rhs_evals", what)?;
        let wasm_output = run_page_script(&browser, "bench-core.mjs")?;
        let wasm_line = wasm_output
            .lines()
            .find(|line| line.starts_with("wasm "))
            .ok_or("e2e/bench-core.mjs printed no `wasm …` line")?;
        let wasm = parse_keys(wasm_line);
        seen.wasm_per_run_us
            .push(number(&wasm, "per_run_us", "wasm bench")?);
        seen.wasm_solve_us
            .push(number(&wasm, "solve_us", "wasm bench")?);
        println!(
            "round {round}/{rounds}: wasm {} µs per run, {} µs solve",
            wasm["per_run_us"], wasm["solve_us"]
        );
        println!(
            "round {round}/{rounds}: scipy {:.0} µs (event) / {:.0} µs (none); forcetrack {} µs per run, {} µs solve, rhs {} ns",
            seen.scipy_event_us.last().copied().unwrap_or(f64::NAN),
            seen.scipy_plain_us.last().copied().unwrap_or(f64::NAN),
            keys["per_run_us"],
            keys["solve_us"],
            keys["rhs_ns"],
        );
    }
    if seen.scipy_event_us.len() != rounds || seen.scipy_plain_us.len() != rounds {
        return Err(
            "scipy baseline: expected one line with and one without events per round".into(),
        );
    }

    let (scipy_event, scipy_event_hi) = spread(&seen.scipy_event_us);
    let (scipy_plain, scipy_plain_hi) = spread(&seen.scipy_plain_us);
    let (per_run, per_run_hi) = spread(&seen.per_run_us);
    let (solve, solve_hi) = spread(&seen.solve_us);
    let (metrics, metrics_hi) = spread(&seen.metrics_us);
    let (rhs, rhs_hi) = spread(&seen.rhs_ns);
    let overhead = per_run * 1e3 / (seen.rhs_evals * rhs);
    let (rhs_v, rhs_v_hi) = spread(&seen.rhs_v_chain_ns);
    let overhead_v = per_run * 1e3 / (seen.rhs_evals * rhs_v);
    let overhead_rounds = round_ratios(&seen.per_run_us, &seen.rhs_ns, seen.rhs_evals * 1e-3);
    let scipy_plain_rounds = round_ratios(&seen.scipy_plain_us, &seen.per_run_us, 1.0);
    let scipy_event_rounds = round_ratios(&seen.scipy_event_us, &seen.per_run_us, 1.0);
    let (wasm_per_run, wasm_per_run_hi) = spread(&seen.wasm_per_run_us);
    let (wasm_solve, wasm_solve_hi) = spread(&seen.wasm_solve_us);
    println!(
        "\nTrial B at ode45's tolerances, min over {rounds} interleaved rounds of each side's median (spread min–max):"
    );
    println!("  scipy solve_ivp RK45, contact event: {scipy_event:.0} µs ({scipy_event:.0}–{scipy_event_hi:.0})");
    println!("  scipy solve_ivp RK45, no event:      {scipy_plain:.0} µs ({scipy_plain:.0}–{scipy_plain_hi:.0})");
    println!("  forcetrack per run (2-row trace + metrics): {per_run:.1} µs ({per_run:.1}–{per_run_hi:.1})");
    println!("  forcetrack bare solve: {solve:.1} µs ({solve:.1}–{solve_hi:.1}); metrics only: {metrics:.1} µs ({metrics:.1}–{metrics_hi:.1})");
    println!(
        "  one right-hand side, all four components chained: {rhs:.1} ns ({rhs:.1}–{rhs_hi:.1}); {} evaluations",
        seen.rhs_evals
    );
    println!(
        "  the same, only ẋ chained (the earlier definition): {rhs_v:.1} ns ({rhs_v:.1}–{rhs_v_hi:.1}); overhead by it {overhead_v:.2}"
    );
    println!(
        "  within each round: overhead {:.2}–{:.2}; scipy ÷ forcetrack {:.0}–{:.0} (no event), {:.0}–{:.0} (event)",
        overhead_rounds.0,
        overhead_rounds.1,
        scipy_plain_rounds.0,
        scipy_plain_rounds.1,
        scipy_event_rounds.0,
        scipy_event_rounds.1
    );
    println!("  wasm in headless Chromium, per run: {wasm_per_run:.1} µs ({wasm_per_run:.1}–{wasm_per_run_hi:.1}); bare solve {wasm_solve:.1} µs ({wasm_solve:.1}–{wasm_solve_hi:.1})");
    println!(
        "ratio_vs_scipy_no_event={:.0} ratio_vs_scipy_event={:.0} overhead={overhead:.2} metrics_overhead={:.3} wasm_vs_native={:.2}",
        scipy_plain / per_run,
        scipy_event / per_run,
        metrics / solve,
        wasm_per_run / per_run
    );
    let evals = seen.rhs_evals;
    crate::bench_doc::write_table(
        "bench-core",
        &[
            (
                "trial B at ode45's tolerances: scipy's `solve_ivp` RK45 ÷ forcetrack, no event / contact event".into(),
                "≥ 140×".into(),
                format!(
                    "{:.0}× / {:.0}× (scipy {scipy_plain:.0} / {scipy_event:.0} µs, forcetrack {per_run:.1} µs)",
                    scipy_plain / per_run,
                    scipy_event / per_run
                ),
            ),
            (
                "overhead: a run ÷ (its evaluations × one right-hand side)".into(),
                "none (withdrawn: the bare Dormand–Prince step is already 1.32)".into(),
                format!("{overhead:.2} ({evals} × {rhs:.1} ns; the bare solve alone {:.2})", solve * 1e3 / (evals * rhs)),
            ),
            (
                "metrics observer: metrics only ÷ bare solve".into(),
                "≤ 1.2".into(),
                format!("{:.3} ({metrics:.1} against {solve:.1} µs)", metrics / solve),
            ),
            (
                "the page's wasm in headless Chromium ÷ native, a run".into(),
                "≤ 1.4".into(),
                format!("{:.2} (wasm {wasm_per_run:.1} µs)", wasm_per_run / per_run),
            ),
        ],
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rounds_default_and_bounds() {
        assert_eq!(parse_rounds(&[], "bench-core").unwrap(), DEFAULT_ROUNDS);
        assert_eq!(
            parse_rounds(&["--rounds".into(), "7".into()], "bench-core").unwrap(),
            7
        );
        assert_eq!(
            parse_rounds(&["--rounds=3".into()], "bench-core").unwrap(),
            3
        );
        assert!(parse_rounds(&["--rounds".into(), "2".into()], "bench-core").is_err());
        assert!(parse_rounds(&["--rounds".into(), "x".into()], "bench-core").is_err());
    }

    #[test]
    fn keys_and_spread() {
        let keys = parse_keys("runs=3 per_run_us=76.5 rhs_ns=55");
        assert_eq!(number(&keys, "per_run_us", "t").unwrap(), 76.5);
        assert!(number(&keys, "solve_us", "t").is_err());
        assert_eq!(spread(&[3.0, 1.0, 2.0]), (1.0, 3.0));
        // Round by round: 40/(10·2) = 2 and 60/(20·2) = 1.5.
        assert_eq!(round_ratios(&[40.0, 60.0], &[10.0, 20.0], 2.0), (1.5, 2.0));
    }
}
