//! `forcetrack sweep`: the metrics of every cell of a grid over two
//! parameters, as CSV, computed in parallel (rayon) and written in row-major
//! order (`y` outer, `x` inner) whatever the number of threads.
//!
//! Cells are computed in chunks of whole rows' cells; each chunk is written
//! as soon as it is done, so memory stays bounded, a closed pipe stops the
//! sweep early, and the progress bar (indicatif, on a terminal only) moves.

use std::io::{IsTerminal, Write};
use std::path::PathBuf;
use std::time::Instant;

use forcetrack_core::error::number;
use forcetrack_core::metrics::METRICS;
use forcetrack_core::schema;
use forcetrack_core::sweep::{shard_rows, Axis, Cell, Sweep};
use forcetrack_core::{Params, SimConfig};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use rayon::prelude::*;

use crate::output::{Output, OutputError};
use crate::{float, Failure};

/// Most threads `--threads` accepts.
pub const MAX_THREADS: usize = 1024;

/// Cells computed between two writes, per thread: large enough that the
/// wait for a chunk's slowest cell is a small part of it, small enough that
/// the progress bar moves and a closed pipe is seen soon.
const CELLS_PER_THREAD_AND_CHUNK: usize = 64;

/// What `forcetrack sweep` was asked for, before checking.
#[derive(Debug)]
pub struct SweepArgs {
    /// `NAME=LO:HI:N[:log]`.
    pub x: String,
    /// `NAME=LO:HI:N[:log]`.
    pub y: String,
    /// Worker threads (default: every core).
    pub threads: Option<usize>,
    /// `I/N`: only the I-th of N contiguous blocks of rows.
    pub shard: Option<String>,
    /// Write to this file (atomically) instead of stdout.
    pub output: Option<PathBuf>,
    /// The parameters the run options set, each with the option as
    /// written (`("k", "--set k=50")`): an axis may not override one.
    pub set_by_options: Vec<(&'static str, String)>,
}

/// Parses `I/N` with `1 ≤ I ≤ N`.
fn parse_shard(text: &str) -> Result<(usize, usize), Failure> {
    let bad = |why: String| Failure::Input(format!("--shard {text}: {why}"));
    let (index, count) = text
        .split_once('/')
        .ok_or_else(|| bad("expected I/N, e.g. 3/8".to_string()))?;
    let whole = |field: &str, what: &str| {
        field
            .trim()
            .parse::<usize>()
            .map_err(|_| bad(format!("{what} '{field}' is not a whole number")))
    };
    let (index, count) = (whole(index, "I")?, whole(count, "N")?);
    if count == 0 {
        return Err(bad("N = 0 is out of range: allowed N ≥ 1".to_string()));
    }
    if !(1..=count).contains(&index) {
        return Err(bad(format!(
            "I = {index} is out of range: allowed 1 to {count}"
        )));
    }
    Ok((index, count))
}

/// The CSV header: the two axis names, `status`, the metric names.
fn header(sweep: &Sweep) -> String {
    let mut line = format!("{},{},status", sweep.x.name, sweep.y.name);
    for (name, _, _) in METRICS {
        line.push(',');
        line.push_str(name);
    }
    line.push('\n');
    line
}

/// One CSV row: values as `forcetrack metrics` prints them (`none` where a
/// metric has no value); a failed cell has its reason, quoted, and empty
/// metric fields.
fn row(cell: &Cell, line: &mut String) {
    use std::fmt::Write as _;
    // The shortest text that reads back as the same f64 (an exponent for
    // tiny and huge values), so `--set NAME=<x>` reproduces the cell exactly.
    let _ = write!(line, "{},{},", float(cell.x), float(cell.y));
    match &cell.outcome {
        Ok(metrics) => {
            line.push_str("ok");
            for (_, value) in metrics.entries() {
                match value {
                    Some(v) => {
                        let _ = write!(line, ",{}", float(v));
                    }
                    None => line.push_str(",none"),
                }
            }
        }
        Err(error) => {
            let _ = write!(line, "\"{}\"", error.to_string().replace('"', "\"\""));
            line.push_str(&",".repeat(METRICS.len()));
        }
    }
    line.push('\n');
}

fn progress_bar(cells: usize) -> ProgressBar {
    let target = if std::io::stderr().is_terminal() {
        ProgressDrawTarget::stderr()
    } else {
        ProgressDrawTarget::hidden()
    };
    let bar = ProgressBar::with_draw_target(Some(cells as u64), target);
    if let Ok(style) = ProgressStyle::with_template(
        "{bar:40} {pos}/{len} cells, {elapsed} elapsed, about {eta} left",
    ) {
        bar.set_style(style);
    }
    bar
}

/// Runs `forcetrack sweep` with the run settings `base` and `config`.
pub fn sweep(args: &SweepArgs, base: Params, config: SimConfig) -> Result<(), Failure> {
    let input = |e: &dyn std::fmt::Display| Failure::Input(e.to_string());
    let x = Axis::parse(&args.x).map_err(|e| input(&format!("--x: {e}")))?;
    let y = Axis::parse(&args.y).map_err(|e| input(&format!("--y: {e}")))?;
    check_whole_values("--x", &args.x, &x)?;
    check_whole_values("--y", &args.y, &y)?;
    // An axis replaces the value an option gave: which was meant is a guess.
    for (flag, text, axis) in [("--x", &args.x, &x), ("--y", &args.y, &y)] {
        if let Some((_, option)) = args.set_by_options.iter().find(|(n, _)| *n == axis.name) {
            return Err(Failure::Input(format!(
                "{option} and {flag} {text} both set {}: give one of them (the axis gives every value)",
                axis.name
            )));
        }
    }
    // An axis of noise, delay or seed changes nothing unless the controller
    // is sampled, in the base or on the other axis.
    if x.name != "ts" && y.name != "ts" {
        let sampled_only: Vec<String> = [("--x", x.name), ("--y", y.name)]
            .into_iter()
            .filter(|(_, name)| crate::SAMPLED_ONLY.contains(name))
            .map(|(flag, name)| format!("{flag} {name}"))
            .collect();
        crate::note_sampled_only(&sampled_only, &base);
    }
    let sweep = Sweep::new(x, y, base, config).map_err(|e| input(&e))?;
    let threads = match args.threads {
        Some(n) if !(1..=MAX_THREADS).contains(&n) => {
            return Err(Failure::Input(format!(
                "--threads {n} is out of range: allowed 1 to {MAX_THREADS}"
            )))
        }
        Some(n) => n,
        None => std::thread::available_parallelism().map_or(1, |n| n.get()),
    };
    let (shard, shards) = match &args.shard {
        Some(text) => parse_shard(text)?,
        None => (1, 1),
    };
    let rows = shard_rows(sweep.y.count, shard, shards).map_err(|e| input(&e))?;
    let cells = sweep.cells_of_rows(rows);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| Failure::Run(format!("could not start {threads} threads: {e}")))?;

    let mut out = Output::open(args.output.as_deref()).map_err(Failure::Input)?;
    let name = out.name();
    // On a write error nothing is kept (a file is removed) and the sweep stops.
    let fail = |out: Output, error: std::io::Error| {
        out.discard();
        Failure::from(OutputError::from_io(&error, &name))
    };
    // The header once, at the top of the first shard: shards concatenated
    // in order are the whole sweep.
    if shard == 1 {
        if let Err(error) = out.write_all(header(&sweep).as_bytes()) {
            return Err(fail(out, error));
        }
    }
    let started = Instant::now();
    let bar = progress_bar(cells.len());
    let chunk = threads * CELLS_PER_THREAD_AND_CHUNK;
    let mut failed = 0;
    let mut first_failure: Option<String> = None;
    let mut text = String::new();
    let mut start = cells.start;
    while start < cells.end {
        let end = (start + chunk).min(cells.end);
        let computed: Vec<Cell> = pool.install(|| {
            (start..end)
                .into_par_iter()
                .map(|i| sweep.run_cell(i))
                .collect()
        });
        text.clear();
        for cell in &computed {
            if let Err(error) = &cell.outcome {
                failed += 1;
                first_failure.get_or_insert_with(|| {
                    format!(
                        "{} = {}, {} = {}: {error}",
                        sweep.x.name,
                        float(cell.x),
                        sweep.y.name,
                        float(cell.y)
                    )
                });
            }
            row(cell, &mut text);
        }
        if let Err(error) = out.write_all(text.as_bytes()) {
            bar.abandon();
            return Err(fail(out, error));
        }
        bar.inc((end - start) as u64);
        start = end;
    }
    bar.finish_and_clear();
    out.commit()?;
    let total = cells.len();
    if std::io::stderr().is_terminal() {
        let _ = writeln!(
            std::io::stderr(),
            "{total} cells ({failed} failed) in {} s on {threads} threads",
            number((started.elapsed().as_secs_f64() * 1e3).round() / 1e3)
        );
    } else if failed > 0 && (failed < total || shards > 1) {
        // Said also when stderr is a file or a pipe: a failed cell is easy
        // to miss in a long CSV.
        let _ = writeln!(
            std::io::stderr(),
            "note: {failed} of {total} cells failed (their reasons are in the status column)"
        );
    }
    // A shard is a part: one whose rows all failed may sit beside others that
    // did not, so only a whole grid with no cell computed is a failed sweep.
    if shards == 1 && total > 0 && failed == total {
        // The CSV is written (with every reason), but nothing was computed.
        return Err(Failure::Run(format!(
            "every cell failed ({failed} of {total}); the first: {}",
            first_failure.unwrap_or_default()
        )));
    }
    Ok(())
}

/// Refuses an axis of a whole-number parameter (`delay_samples`, `seed`)
/// that would give a value that is not whole between its ends (its ends
/// were checked by [`Axis::parse`]): every such cell would fail.
fn check_whole_values(flag: &str, text: &str, axis: &Axis) -> Result<(), Failure> {
    let whole = schema::spec(axis.name).is_ok_and(|spec| spec.whole);
    if !whole {
        return Ok(());
    }
    match (0..axis.count).map(|i| axis.value(i)).find(|v| v.fract() != 0.0) {
        None => Ok(()),
        Some(value) => Err(Failure::Input(format!(
            "{flag} {text}: the axis would give {} = {}, not a whole number: {} takes whole numbers (choose LO, HI and N so that every value is whole, e.g. N = HI − LO + 1 on a linear axis)",
            axis.name,
            float(value),
            axis.name
        ))),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_are_parsed_and_checked() {
        assert!(matches!(parse_shard("3/8"), Ok((3, 8))));
        for (text, needle) in [
            ("0/4", "I = 0 is out of range: allowed 1 to 4"),
            ("5/4", "I = 5 is out of range"),
            ("1/0", "N = 0"),
            ("a/4", "I 'a' is not a whole number"),
            ("3", "expected I/N"),
        ] {
            match parse_shard(text) {
                Err(Failure::Input(message)) => assert!(message.contains(needle), "{message}"),
                _ => panic!("{text} accepted"),
            }
        }
    }

    #[test]
    fn a_failed_cell_quotes_its_reason_and_leaves_the_metrics_empty() {
        let cell = Cell {
            x: 1.5,
            y: 2.0,
            outcome: Err(forcetrack_core::ParamError::Inconsistent {
                what: "a \"quoted\" reason, with a comma".to_string(),
            }
            .into()),
        };
        let mut line = String::new();
        row(&cell, &mut line);
        assert_eq!(
            line,
            format!(
                "1.5,2,\"a \"\"quoted\"\" reason, with a comma\"{}\n",
                ",".repeat(METRICS.len())
            )
        );
    }
}
