//! `cargo xtask bench-page`: `e2e/bench.mjs` round after round at issue 9's
//! two window sizes (1366 × 768 at 1×, then 1920 × 1080 at 2×, in turn),
//! then the gain map's benchmark once. Each target's figure is the minimum
//! over rounds of the round's median, printed with the spread over rounds
//! and how many rounds met the target: on this machine, whose speed drifts
//! by up to 1.7× from one minute to the next, one round shows the phase it
//! ran in, not the page.

use std::ffi::OsString;

use serde_json::Value;

use crate::bench_core::spread;
use crate::tools::Tools;
use crate::{build_web, run_page_script, run_page_script_with, TaskResult};

/// The window of a round's run: `BENCH_SIZE`, `BENCH_DPR` of `e2e/bench.mjs`.
const SIZES: [(&str, &str); 2] = [("1366x768", "1"), ("1920x1080", "2")];

/// A figure of a round at one size.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Figure {
    /// A number of `bench.mjs`'s report.
    Key(&'static str),
    /// The p95 of input → frame over its median.
    TailRatio,
}

/// One of issue 9's speed targets: what, at which size (an index of
/// [`SIZES`]), the bound and its unit as printed after a number.
struct Target {
    what: &'static str,
    size: usize,
    figure: Figure,
    at_most: f64,
    unit: &'static str,
}

const TARGETS: [Target; 7] = [
    Target {
        what: "first plot painted (warm, median of 7 loads), 1366×768 at 1×",
        size: 0,
        figure: Figure::Key("first_plot_ms"),
        at_most: 200.0,
        unit: " ms",
    },
    Target {
        what: "slider input → frame drawn, median, 1366×768 at 1×",
        size: 0,
        figure: Figure::Key("input_to_frame_median_ms"),
        at_most: 4.0,
        unit: " ms",
    },
    Target {
        what: "its p95 ÷ median, 1366×768 at 1×",
        size: 0,
        figure: Figure::TailRatio,
        at_most: 2.0,
        unit: "×",
    },
    Target {
        what: "slider input → frame drawn, median, 1920×1080 at 2×",
        size: 1,
        figure: Figure::Key("input_to_frame_median_ms"),
        at_most: 8.0,
        unit: " ms",
    },
    Target {
        what: "its p95 ÷ median, 1920×1080 at 2×",
        size: 1,
        figure: Figure::TailRatio,
        at_most: 2.0,
        unit: "×",
    },
    Target {
        what: "a 60 s horizon at α = 1e-9, per update, median, 1366×768",
        size: 0,
        figure: Figure::Key("long_horizon_update_median_ms"),
        at_most: 16.0,
        unit: " ms",
    },
    Target {
        what: "time cursor moved, median, 1366×768 (issue 8)",
        size: 0,
        figure: Figure::Key("cursor_median_ms"),
        at_most: 2.0,
        unit: " ms",
    },
];

/// The JSON report `bench.mjs` prints as its last line starting with `{`.
fn report_of(output: &str) -> TaskResult<Value> {
    let line = output
        .lines()
        .rev()
        .find(|line| line.starts_with('{'))
        .ok_or("e2e/bench.mjs printed no JSON report")?;
    serde_json::from_str(line).map_err(|e| format!("e2e/bench.mjs's report is not JSON: {e}"))
}

/// A figure of one report; an error names what is missing.
fn figure_of(report: &Value, figure: Figure) -> TaskResult<f64> {
    let key = |key: &str| {
        report[key]
            .as_f64()
            .ok_or_else(|| format!("e2e/bench.mjs's report has no number `{key}`"))
    };
    match figure {
        Figure::Key(name) => key(name),
        Figure::TailRatio => Ok(key("input_to_frame_p95_ms")? / key("input_to_frame_median_ms")?),
    }
}

/// `(lowest, highest, rounds at most `at_most`)` of a target's per-round figures.
fn summary(values: &[f64], at_most: f64) -> (f64, f64, usize) {
    let (lo, hi) = spread(values);
    (lo, hi, values.iter().filter(|&&v| v <= at_most).count())
}

/// Decimals of a figure: whole milliseconds from 20 ms on (the first
/// plot's hundreds), else two.
fn digits(target: &Target, lo: f64) -> usize {
    if target.unit == " ms" && lo >= 20.0 {
        0
    } else {
        2
    }
}

/// One line of the closing table.
fn summary_line(target: &Target, values: &[f64]) -> String {
    let (lo, hi, met) = summary(values, target.at_most);
    let digits = digits(target, lo);
    let unit = target.unit;
    format!(
        "  {}: {lo:.digits$}{unit} ({lo:.digits$}–{hi:.digits$}); ≤ {}{unit} in {met} of {} rounds",
        target.what,
        target.at_most,
        values.len(),
    )
}

pub fn bench_page(rounds: usize) -> TaskResult {
    let tools = Tools::new()?;
    build_web(&tools)?;
    let browser = tools.browser()?;
    tools.npm_packages()?;
    let mut reports: [Vec<Value>; SIZES.len()] = Default::default();
    for round in 1..=rounds {
        for (size, (window, ratio)) in SIZES.iter().enumerate() {
            println!("\n==> round {round} of {rounds}, {window} at {ratio}×");
            let env = [
                ("BENCH_SIZE", OsString::from(window)),
                ("BENCH_DPR", OsString::from(ratio)),
            ];
            let output = run_page_script_with(&browser, "bench.mjs", &env)?;
            reports[size].push(report_of(&output)?);
        }
    }
    println!("\nissue 9's targets over {rounds} interleaved rounds (the minimum of the rounds' medians, the spread over rounds, rounds that met it):");
    let mut rows = Vec::new();
    for target in &TARGETS {
        let values = reports[target.size]
            .iter()
            .map(|report| figure_of(report, target.figure))
            .collect::<TaskResult<Vec<f64>>>()?;
        println!("{}", summary_line(target, &values));
        rows.push(table_row(target, &values));
    }
    crate::bench_doc::write_table("bench-page", &rows)?;
    let map = report_of(&run_page_script(&browser, "bench-map.mjs")?)?;
    crate::bench_doc::write_table(MAP_TABLE, &map_rows(&map)?)
}

/// The gain map's table in docs/benchmarks.md (its markers' name).
const MAP_TABLE: &str = "bench-page, its gain map";

/// The rows of `e2e/bench-map.mjs`'s report.
fn map_rows(report: &Value) -> TaskResult<Vec<crate::bench_doc::Row>> {
    let number = |path: &[&str]| {
        path.iter()
            .fold(report, |value, key| &value[*key])
            .as_f64()
            .ok_or_else(|| {
                format!(
                    "e2e/bench-map.mjs's report has no number `{}`",
                    path.join(".")
                )
            })
    };
    Ok(vec![
        (
            "request → 64 × 64 map, rtol 1e-9 (min of 3)".into(),
            "< 1 s".into(),
            format!("{:.0} ms", number(&["map_accurate", "min_ms"])?),
        ),
        (
            "the same at ode45's tolerances".into(),
            String::new(),
            format!("{:.0} ms", number(&["map_ode45", "min_ms"])?),
        ),
        (
            "request → first 8 × 8".into(),
            "< 150 ms".into(),
            format!("{:.1} ms", number(&["map_accurate", "first_min_ms"])?),
        ),
        (
            "input → frame while mapping, median (p90): K (an axis) / F_d".into(),
            "< 16 ms".into(),
            format!(
                "{:.1} ({:.1}) / {:.1} ({:.1}) ms",
                number(&["input_to_frame_axis_slider_median_ms"])?,
                number(&["input_to_frame_axis_slider_p90_ms"])?,
                number(&["input_to_frame_other_slider_median_ms"])?,
                number(&["input_to_frame_other_slider_p90_ms"])?
            ),
        ),
    ])
}

/// A target's row in docs/benchmarks.md: what, the bound, the minimum of
/// the rounds' medians with their spread and the rounds that met it.
fn table_row(target: &Target, values: &[f64]) -> crate::bench_doc::Row {
    let (lo, hi, met) = summary(values, target.at_most);
    let digits = digits(target, lo);
    let unit = target.unit;
    (
        target.what.to_owned(),
        format!("≤ {}{unit}", target.at_most),
        format!(
            "{lo:.digits$}{unit} ({lo:.digits$}–{hi:.digits$}), {met} of {} rounds",
            values.len()
        ),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_report_is_the_last_json_line() {
        let output = "first plot painted: 190 ms\n{\"first_plot_ms\": 1}\nwindow\n{\"first_plot_ms\": 189.5, \"input_to_frame_median_ms\": 2.5, \"input_to_frame_p95_ms\": 6.0}\ndone\n";
        let report = report_of(output).unwrap();
        assert_eq!(figure_of(&report, Figure::Key("first_plot_ms")), Ok(189.5));
        assert_eq!(figure_of(&report, Figure::TailRatio), Ok(2.4));
        let missing = figure_of(&report, Figure::Key("cursor_median_ms")).unwrap_err();
        assert!(missing.contains("cursor_median_ms"), "{missing}");
        assert!(report_of("no report here\n").is_err());
        assert!(report_of("{not json\n").is_err());
    }

    #[test]
    fn a_target_counts_the_rounds_that_met_it() {
        // At the bound counts as met; the spread is over all rounds.
        assert_eq!(
            summary(&[210.0, 189.0, 200.0, 222.0], 200.0),
            (189.0, 222.0, 2)
        );
        let line = summary_line(&TARGETS[0], &[210.0, 189.0, 200.0]);
        assert_eq!(
            line,
            "  first plot painted (warm, median of 7 loads), 1366×768 at 1×: 189 ms (189–210); ≤ 200 ms in 2 of 3 rounds"
        );
        let line = summary_line(&TARGETS[2], &[1.71, 2.59]);
        assert!(
            line.ends_with(": 1.71× (1.71–2.59); ≤ 2× in 1 of 2 rounds"),
            "{line}"
        );
    }

    #[test]
    fn the_map_rows_read_bench_map_s_report() {
        let report: Value = serde_json::from_str(
            r#"{"map_accurate": {"min_ms": 586.2, "first_min_ms": 17.94}, "map_ode45": {"min_ms": 954},
                "input_to_frame_axis_slider_median_ms": 1.7, "input_to_frame_axis_slider_p90_ms": 6.4,
                "input_to_frame_other_slider_median_ms": 1.5, "input_to_frame_other_slider_p90_ms": 2.1}"#,
        )
        .unwrap();
        let rows = map_rows(&report).unwrap();
        let measured: Vec<&str> = rows.iter().map(|row| row.2.as_str()).collect();
        assert_eq!(
            measured,
            ["586 ms", "954 ms", "17.9 ms", "1.7 (6.4) / 1.5 (2.1) ms"]
        );
        let missing = map_rows(&serde_json::json!({"map_accurate": {}})).unwrap_err();
        assert!(missing.contains("map_accurate.min_ms"), "{missing}");
    }

    #[test]
    fn every_target_reads_a_size_that_is_run() {
        assert!(TARGETS.iter().all(|target| target.size < SIZES.len()));
    }
}
