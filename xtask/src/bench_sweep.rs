//! `cargo xtask bench-sweep`: the speed of `forcetrack sweep`, measured the
//! way `bench-core` is (interleaved rounds, the minimum over rounds of each
//! figure, the spread beside it).
//!
//! Each round runs, one after the other: `forcetrack bench --dt 5` for one
//! run of trial B; the sweep (`--x k=5:100:64 --y bt=0.5:10:64`) on
//! one thread and on two; and a like-for-like sweep of 4,096 cells all at
//! trial B's setting (axes a millionth wide) on one thread, whose cost per
//! cell is what the sweep adds to a single run.

use std::process::{Command, Stdio};
use std::time::Instant;

use crate::bench_core::{release_cli, spread};
use crate::tools::Tools;
use crate::TaskResult;

/// The sweep: K × B_t over their slider ranges, 64 × 64.
const PLANE: [&str; 4] = ["--x", "k=5:100:64", "--y", "bt=0.5:10:64"];
/// 64 × 64 cells that are all (to a millionth) trial B's setting, K = 25, B_t = 2.
const AT_TRIAL_B: [&str; 4] = ["--x", "k=25:25.000025:64", "--y", "bt=2:2.000002:64"];
const CELLS: f64 = 4096.0;

/// Wall time of one `forcetrack sweep`, s (its CSV is read and dropped).
fn sweep_seconds(forcetrack: &std::path::Path, axes: &[&str], threads: &str) -> TaskResult<f64> {
    let started = Instant::now();
    let output = Command::new(forcetrack)
        .arg("sweep")
        .args(axes)
        .args(["--threads", threads])
        .stdin(Stdio::null())
        .output()
        .map_err(|e| format!("forcetrack sweep: could not start: {e}"))?;
    let seconds = started.elapsed().as_secs_f64();
    if !output.status.success() {
        return Err(format!(
            "forcetrack sweep {axes:?} failed: {}",
            String::from_utf8_lossy(&output.stderr).trim()
        ));
    }
    let rows = output.stdout.iter().filter(|&&b| b == b'\n').count();
    if rows != CELLS as usize + 1 {
        return Err(format!(
            "forcetrack sweep {axes:?}: {rows} lines, expected 4097"
        ));
    }
    Ok(seconds)
}

/// `per_run_us` of `forcetrack bench --dt 5` (trial B, accurate tolerance).
fn single_run_us(forcetrack: &std::path::Path) -> TaskResult<f64> {
    let output = Command::new(forcetrack)
        .args(["bench", "--dt", "5", "--runs", "1000"])
        .stdin(Stdio::null())
        .output()
        .map_err(|e| format!("forcetrack bench: could not start: {e}"))?;
    String::from_utf8_lossy(&output.stdout)
        .split_whitespace()
        .find_map(|word| word.strip_prefix("per_run_us="))
        .and_then(|v| v.parse().ok())
        .ok_or_else(|| "forcetrack bench printed no per_run_us".to_string())
}

pub fn bench_sweep(rounds: usize) -> TaskResult {
    let tools = Tools::new()?;
    let forcetrack = release_cli(&tools)?;
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let (mut single, mut plane_1, mut plane_2, mut at_b) = (vec![], vec![], vec![], vec![]);
    for round in 1..=rounds {
        single.push(single_run_us(&forcetrack)?);
        plane_1.push(sweep_seconds(&forcetrack, &PLANE, "1")?);
        plane_2.push(sweep_seconds(&forcetrack, &PLANE, "2")?);
        at_b.push(sweep_seconds(&forcetrack, &AT_TRIAL_B, "1")?);
        println!(
            "round {round}/{rounds}: bench {:.1} µs per run; K × B_t sweep {:.3} s (1 thread), {:.3} s (2 threads); at trial B {:.1} µs per cell",
            single[round - 1],
            plane_1[round - 1],
            plane_2[round - 1],
            at_b[round - 1] * 1e6 / CELLS
        );
    }
    let (single_us, single_hi) = spread(&single);
    let (p1, p1_hi) = spread(&plane_1);
    let (p2, p2_hi) = spread(&plane_2);
    let (b, b_hi) = spread(&at_b);
    let at_b_cell_us = b * 1e6 / CELLS;
    println!("\nminimum over {rounds} rounds (max seen), {cores} cores:");
    println!("  forcetrack bench --dt 5 (trial B, one run): {single_us:.1} µs ({single_hi:.1})");
    println!(
        "  sweep {}: {p1:.3} s on 1 thread ({p1_hi:.3}), {p2:.3} s on 2 threads ({p2_hi:.3}); speed-up {:.2}× (target ≥ 1.7×)",
        PLANE.join(" "),
        p1 / p2
    );
    println!(
        "  per cell per core on 2 threads: {:.1} µs (K × B_t cells cost more than trial B's run: see the like-for-like figure)",
        p2 * 2.0 * 1e6 / CELLS
    );
    println!(
        "  4,096 cells at trial B's setting, 1 thread: {at_b_cell_us:.1} µs per cell ({:.1}), {:.2}× one run of forcetrack bench (target ≤ 1.2×)",
        b_hi * 1e6 / CELLS,
        at_b_cell_us / single_us
    );
    println!(
        "  a Python loop over solve_ivp, ~4,096 × 11 ms ≈ 45 s (the issue's estimate): {:.0}× the 2-thread sweep",
        45.0 / p2
    );
    crate::bench_doc::write_table(
        "bench-sweep",
        &[
            (
                format!(
                    "`forcetrack sweep {}`, 1 thread / 2 threads",
                    PLANE.join(" ")
                ),
                String::new(),
                format!("{p1:.3} s / {p2:.3} s"),
            ),
            (
                "speed-up of 2 threads over 1".into(),
                "≥ 1.7×".into(),
                format!("{:.2}×", p1 / p2),
            ),
            (
                "a sweep cell at trial B's setting ÷ one run of `forcetrack bench --dt 5`".into(),
                "≤ 1.2×".into(),
                format!(
                    "{:.2}× ({at_b_cell_us:.1} against {single_us:.1} µs)",
                    at_b_cell_us / single_us
                ),
            ),
        ],
    )
}
