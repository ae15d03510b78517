//! The `forcetrack` binary as a user meets it: output format, exit codes,
//! one-line errors, and no partial CSV on failure.

use std::process::{Command, Output};

use forcetrack_tests::{Table, COLUMNS};

fn forcetrack(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_forcetrack"))
        .args(args)
        .output()
        .expect("run forcetrack")
}

fn stdout(output: &Output) -> String {
    String::from_utf8(output.stdout.clone()).expect("utf-8")
}

fn stderr(output: &Output) -> String {
    String::from_utf8(output.stderr.clone()).expect("utf-8")
}

#[test]
fn simulate_writes_the_header_and_one_row_per_output_time() {
    let output = forcetrack(&["simulate"]);
    assert!(output.status.success(), "{}", stderr(&output));
    let text = stdout(&output);
    assert_eq!(text.lines().next(), Some(COLUMNS.join(",").as_str()));
    let table = Table::parse(&text);
    let t = table.column("t");
    assert_eq!(t.len(), 5001);
    assert_eq!(t[0], 0.0);
    assert_eq!(t[5000], 5.0);
    assert!((t[1234] - 1.234).abs() < 1e-12);
    let f_e = table.column("f_e");
    assert!(
        (f_e[5000] - 0.999908).abs() < 1e-6,
        "F_e(5) = {}",
        f_e[5000]
    );
}

#[test]
fn simulate_options_change_what_is_simulated() {
    let output = forcetrack(&[
        "simulate",
        "--preset",
        "trial-a",
        "--t-end",
        "2",
        "--dt",
        "0.01",
        "--ode45",
        "--controller",
        "fixed",
        "--set",
        "fd=0.3",
        "--tissue",
        "kelvin-voigt",
    ]);
    assert!(output.status.success(), "{}", stderr(&output));
    let table = Table::parse(&stdout(&output));
    assert_eq!(table.column("t").len(), 201);
    let k_hat = table.column("k_hat");
    assert!(
        k_hat.iter().all(|&k| k == 30.0),
        "frozen at 75 % of trial A's 40"
    );
    // x*_r uses the set F_d = 0.3 and k_e = 40.
    let x_r_star = table.column("x_r_star")[0];
    assert!((x_r_star - (0.1 + (0.3f64 / 40.0).powf(1.0 / 1.8))).abs() < 1e-12);
}

#[test]
fn metrics_prints_name_value_lines() {
    let output = forcetrack(&["metrics", "--preset", "trial-b"]);
    assert!(output.status.success(), "{}", stderr(&output));
    let text = stdout(&output);
    let value = |name: &str| -> f64 {
        let line = text
            .lines()
            .find(|l| l.starts_with(&format!("{name}=")))
            .unwrap_or_else(|| panic!("no {name} in {text}"));
        line[name.len() + 1..].parse().unwrap()
    };
    assert!((value("contact_time") - 0.0697).abs() < 1e-3);
    let settling = value("settling_time");
    assert!(settling > 1.0 && settling < 3.0, "{settling}");
    assert!((value("peak_force") - 0.999908).abs() < 1e-5);
    assert_eq!(value("overshoot_pct"), 0.0);
    assert!(value("final_force_error").abs() < 1e-3);
    assert!(value("final_k_hat_error").abs() < 1e-3);
    assert!(value("rhs_evals") > 100.0);
}

#[test]
fn bench_prints_one_line_of_keys() {
    let output = forcetrack(&["bench", "--ode45", "--dt", "5", "--runs", "3"]);
    assert!(output.status.success(), "{}", stderr(&output));
    let text = stdout(&output);
    assert_eq!(text.lines().count(), 1);
    for key in ["runs=3", "per_run_us=", "steps=", "rhs_evals=", "rhs_ns="] {
        assert!(text.contains(key), "{key} missing from {text}");
    }
}

/// Each bad input exits 2 with one line on stderr naming what was wrong.
#[test]
fn bad_input_exits_2_with_one_line_naming_it() {
    let cases: &[(&[&str], &str)] = &[
        (&["simulate", "--set", "stiffness=3"], "'stiffness'"),
        (&["simulate", "--set", "ke=abc"], "'abc' is not a number"),
        (
            &["simulate", "--set", "ke=NaN"],
            "ke = NaN is not a finite number",
        ),
        (
            &["simulate", "--set", "ke=inf"],
            "ke = inf is not a finite number",
        ),
        (
            &["simulate", "--set", "n=3"],
            "n = 3 is out of range: allowed 1 to 2",
        ),
        (&["simulate", "--set", "ke"], "expected NAME=VALUE"),
        (&["simulate", "--dt", "0"], "dt = 0 s is out of range"),
        (&["simulate", "--dt", "-0.1"], "dt = -0.1 s is out of range"),
        (
            &["simulate", "--t-end", "-1"],
            "t_end = -1 s is out of range",
        ),
        (&["simulate", "--t-end", "nan"], "t_end = NaN"),
        (&["simulate", "--rtol", "0"], "rtol = 0 is out of range"),
        (&["metrics", "--atol=-1e-6"], "atol = -1e-6 is out of range"),
        (&["simulate", "--dt", "fast"], "fast"),
        (&["simulate", "--preset", "trial-c"], "trial-c"),
        (&["bench", "--runs", "0"], "--runs 0"),
    ];
    for (args, expected) in cases {
        let output = forcetrack(args);
        let message = stderr(&output);
        assert_eq!(output.status.code(), Some(2), "{args:?}: {message}");
        assert_eq!(
            message.lines().count(),
            1,
            "{args:?}: one line, got {message:?}"
        );
        assert!(
            message.contains(expected),
            "{args:?}: {message:?} lacks {expected:?}"
        );
        assert!(output.stdout.is_empty(), "{args:?}: nothing on stdout");
        assert!(!message.contains("panicked"));
    }
}

#[test]
fn failed_run_exits_1_with_its_reason_and_no_partial_csv() {
    // An adaptation gain of 1/α = 1e12 rings faster than any step can follow.
    let output = forcetrack(&["simulate", "--set", "alpha=1e-12"]);
    let message = stderr(&output);
    assert_eq!(output.status.code(), Some(1), "{message}");
    assert!(message.contains("t = "), "{message}");
    assert_eq!(message.lines().count(), 1);
    assert!(output.stdout.is_empty(), "no partial CSV");
}
