//! The `forcetrack` binary as a user meets it: output format, exit codes,
//! one-line errors, and no partial CSV on failure.

use std::process::Command;

use forcetrack_core::error::rounded;
use forcetrack_tests::{Table, COLUMNS};

// Not every helper is used here.
#[allow(dead_code)]
mod common;

use common::{forcetrack, scratch_dir, stderr, stdout, with_closed_stdout, with_full_stdout};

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
    // x*_r is where Kelvin–Voigt tissue rests with F_e = F_d = 0.3 N:
    // x_e + F_d/k_e (not the Hunt–Crossley (F_d/k_e)^(1/n)).
    let x_r_star = table.column("x_r_star")[0];
    assert!((x_r_star - (0.1 + 0.3 / 40.0)).abs() < 1e-12, "{x_r_star}");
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
    for key in [
        "runs=3",
        "per_run_us=",
        "steps=",
        "rhs_evals=",
        "rhs_ns=",
        "rhs_v_chain_ns=",
    ] {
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
            "ke = ∞ is not a finite number",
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
        (
            &["simulate", "--preset", "trial-c"],
            "[possible values: trial-a, trial-b]",
        ),
        (
            &["simulate", "--tissue", "jelly"],
            "[possible values: hunt-crossley, kelvin-voigt]",
        ),
        (
            &["bench", "--runs", "0"],
            "--runs 0 is out of range: allowed 1 to 1000000",
        ),
        (
            &["bench", "--runs", "1000001"],
            "--runs 1000001 is out of range: allowed 1 to 1000000",
        ),
        (
            &["bench", "--runs", "18446744073709551615"],
            "allowed 1 to 1000000",
        ),
        (
            &["bench", "--runs", "18446744073709551616"],
            "18446744073709551616 is not a whole number from 1 to 1000000",
        ),
        (
            &["bench", "--runs", "-3"],
            "-3 is not a whole number from 1 to 1000000",
        ),
        (
            &[
                "sweep",
                "--x",
                "k=1:2:2",
                "--y",
                "bt=1:2:2",
                "--threads",
                "1e99",
            ],
            "1e99 is not a whole number from 1 to 1024",
        ),
        (
            &["simulate", "--seed", "-1"],
            "-1 is not a whole number from 0 to 4294967295",
        ),
        (
            &["plot", "--output", "never.svg", "--width", "99999999999"],
            "99999999999 is not a whole number from 100 to 8000",
        ),
        (
            &["simulate", "--t-end", "10000", "--dt", "1e-7"],
            "rows: allowed at most 100000000",
        ),
        (
            &["simulate", "--set", "k_hat_min=40"],
            "k_hat_min = 40 N/mⁿ is out of range: allowed 1e-6 to 37.5 N/mⁿ",
        ),
        (
            &["simulate", "--set", "t_end=0"],
            "t_end = 0 s is out of range",
        ),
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
fn failed_run_exits_1_with_its_reason_and_leaves_no_file() {
    // An adaptation gain of 1/α = 1e12 rings faster than any step can follow.
    let dir = std::env::temp_dir().join(format!("forcetrack-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("run.csv");
    let output = forcetrack(&[
        "simulate",
        "--set",
        "alpha=1e-12",
        "--output",
        path.to_str().unwrap(),
    ]);
    let message = stderr(&output);
    assert_eq!(output.status.code(), Some(1), "{message}");
    assert!(message.contains("t = "), "{message}");
    // The cause, and only the remedy that addresses it.
    assert!(message.contains("raise α (now 1e-12"), "{message}");
    assert!(!message.contains("lower K"), "{message}");
    assert_eq!(message.lines().count(), 1);
    assert!(!path.exists(), "a failed run left {path:?}");
    assert_eq!(
        std::fs::read_dir(&dir).unwrap().count(),
        0,
        "temporary left"
    );
    // On stdout the rows streamed so far stay, and the exit code says it failed.
    let output = forcetrack(&["simulate", "--set", "alpha=1e-12"]);
    assert_eq!(output.status.code(), Some(1));
    assert!(stdout(&output).starts_with("t,x,v,"));
    // A good run writes the file whole, equal to stdout's output.
    let output = forcetrack(&[
        "simulate",
        "--dt",
        "0.01",
        "--output",
        path.to_str().unwrap(),
    ]);
    assert!(output.status.success(), "{}", stderr(&output));
    assert!(output.stdout.is_empty());
    let streamed = forcetrack(&["simulate", "--dt", "0.01"]);
    assert_eq!(std::fs::read(&path).unwrap(), streamed.stdout);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn an_unwritable_output_path_is_bad_input() {
    let output = forcetrack(&["simulate", "--output", "/nonexistent-dir/run.csv"]);
    assert_eq!(output.status.code(), Some(2));
    assert!(stderr(&output).contains("/nonexistent-dir/run.csv"));
}

/// The acceptance runs: K = 1 over 20 s and k_e = 2 complete, with
/// the floor of k̂_e keeping x_r defined (before it, both failed with "step
/// size too small" as k̂_e fell to ~0).
#[test]
fn low_gain_and_soft_tissue_runs_complete() {
    let metric = |text: &str, name: &str| -> f64 {
        let line = text
            .lines()
            .find(|l| l.starts_with(&format!("{name}=")))
            .unwrap_or_else(|| panic!("no {name} in {text}"));
        line[name.len() + 1..].parse().unwrap()
    };
    let output = forcetrack(&["metrics", "--set", "k=1", "--t-end", "20"]);
    assert!(output.status.success(), "{}", stderr(&output));
    let error = metric(&stdout(&output), "final_force_error");
    assert!(error.abs() < 0.01, "|F_e − F_d| = {error} at 20 s");
    for args in [["--set", "ke=2"], ["--set", "ke=1"]] {
        let mut all = vec!["metrics"];
        all.extend(args);
        let output = forcetrack(&all);
        assert!(output.status.success(), "{args:?}: {}", stderr(&output));
    }
}

/// Every horizon the schema allows is reachable for both presets: the step
/// budget grows with the horizon.
#[test]
fn the_longest_allowed_horizon_is_reachable() {
    for preset in ["trial-a", "trial-b"] {
        let output = forcetrack(&["metrics", "--preset", preset, "--t-end", "10000"]);
        assert!(output.status.success(), "{preset}: {}", stderr(&output));
    }
}

/// Metrics come from the integrator's steps, not the output grid: `--dt`
/// changes nothing, and a two-row grid still has a settling time.
#[test]
fn metrics_do_not_depend_on_the_output_grid() {
    let fine = forcetrack(&["metrics"]);
    let coarse = forcetrack(&["metrics", "--dt", "5"]);
    assert!(fine.status.success() && coarse.status.success());
    assert_eq!(stdout(&fine), stdout(&coarse));
    assert!(!stdout(&coarse).contains("settling_time=none"));
}

#[test]
fn params_lists_every_schema_parameter_with_unit_range_default_and_meaning() {
    let output = forcetrack(&["params"]);
    assert!(output.status.success(), "{}", stderr(&output));
    let text = stdout(&output);
    for spec in forcetrack_core::schema::PARAMS {
        let line = text
            .lines()
            .find(|l| l.split_whitespace().next() == Some(spec.name))
            .unwrap_or_else(|| panic!("{} missing", spec.name));
        let fields: Vec<&str> = line.split_whitespace().collect();
        let unit = if spec.unit.is_empty() { "-" } else { spec.unit };
        assert_eq!(fields[1], unit, "{line}");
        assert_eq!(fields[2].parse::<f64>().unwrap(), spec.min, "{line}");
        assert_eq!(fields[3].parse::<f64>().unwrap(), spec.max, "{line}");
        assert!(line.ends_with(spec.meaning), "{line}");
    }
    // --help lists the names too (from the same table).
    let help = stdout(&forcetrack(&["simulate", "--help"]));
    assert!(
        help.contains("k_hat0_pct") && help.contains("xe_model"),
        "{help}"
    );
}

/// A reader that goes away (`forcetrack simulate | head -2`) ends the
/// command quietly, at once: rows are streamed, not held until the end.
#[test]
fn a_closed_stdout_ends_quietly_for_every_command() {
    use std::io::{BufRead, BufReader};
    use std::process::Stdio;
    // 10⁷ rows: held in memory first, this would take seconds and a GB.
    let mut child = Command::new(env!("CARGO_BIN_EXE_forcetrack"))
        .args(["simulate", "--t-end", "100", "--dt", "1e-5"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut reader = BufReader::new(child.stdout.take().unwrap());
    let mut line = String::new();
    reader.read_line(&mut line).unwrap();
    assert!(line.starts_with("t,x,v"));
    drop(reader);
    let output = child.wait_with_output().unwrap();
    assert!(output.status.success(), "{}", stderr(&output));
    assert!(stderr(&output).is_empty(), "{}", stderr(&output));
    // Every command, with its stdout closed before it writes.
    for args in [
        &["simulate", "--dt", "0.01"][..],
        &["metrics"],
        &["params"],
        &["bench", "--runs", "2", "--dt", "5"],
        &["poles"],
        &["sweep", "--x", "k=5:100:3", "--y", "bt=1:2:2"],
        &["--help"],
    ] {
        let output = with_closed_stdout(args);
        assert!(output.status.success(), "{args:?}: {}", stderr(&output));
        assert!(!stderr(&output).contains("panicked"), "{args:?}");
    }
}

/// A full disk is an error of one line and exit 1, never a panic.
#[test]
fn a_full_stdout_is_an_error_of_one_line() {
    for args in [
        &["simulate", "--dt", "0.01"][..],
        &["metrics"],
        &["params"],
        &["bench", "--runs", "2", "--dt", "5"],
        &["poles"],
        &["sweep", "--x", "k=5:100:3", "--y", "bt=1:2:2"],
        &["--help"],
        &["--version"],
        &["simulate", "--help"],
    ] {
        let output = with_full_stdout(args);
        let message = stderr(&output);
        assert_eq!(output.status.code(), Some(1), "{args:?}: {message}");
        assert_eq!(message.lines().count(), 1, "{args:?}: {message}");
        assert!(message.contains("No space left"), "{args:?}: {message}");
    }
}

#[test]
fn poles_prints_the_equilibrium_then_one_eigenvalue_a_line() {
    let output = forcetrack(&["poles"]);
    assert!(output.status.success(), "{}", stderr(&output));
    let text = stdout(&output);
    let (named, poles): (Vec<&str>, Vec<&str>) = text.lines().partition(|l| l.contains('='));
    let value = |name: &str| -> f64 {
        let line = named
            .iter()
            .find(|l| l.starts_with(&format!("{name}=")))
            .unwrap();
        line.split_once('=').unwrap().1.parse().unwrap()
    };
    assert_eq!(value("f_d"), 1.0);
    assert!((value("k_hat") - 50.0).abs() < 1e-9);
    assert!((value("predicted_settling_time") - 2.0126).abs() < 1e-3);
    assert!(value("measured_settling_time") > 2.0);
    // Four eigenvalues, `re,im`, and no other line with a comma.
    assert_eq!(poles.len(), 4, "{text}");
    let parsed: Vec<(f64, f64)> = poles
        .iter()
        .map(|l| {
            let (re, im) = l.split_once(',').unwrap();
            (re.parse().unwrap(), im.parse().unwrap())
        })
        .collect();
    assert!(parsed[0].0.abs() < 1e-9 && parsed[0].1 == 0.0);
    assert!((parsed[1].0 + 1.9874).abs() < 5e-5);
    assert!((parsed[2].0 + 12.531).abs() < 5e-4 && (parsed[2].1 - 62.195).abs() < 5e-4);
    assert!(named.iter().all(|l| !l.contains(',')));
    // A run that never reaches the tissue has no equilibrium to linearise: exit 2, one line.
    let output = forcetrack(&["poles", "--t-end", "0.01"]);
    assert_eq!(output.status.code(), Some(2), "{}", stderr(&output));
    assert_eq!(stderr(&output).lines().count(), 1);
    assert!(
        stderr(&output).contains("out of contact"),
        "{}",
        stderr(&output)
    );
}

/// Asserts `args` exits 2 with one line on stderr containing `expected` and
/// nothing on stdout.
fn assert_bad_input(args: &[&str], expected: &str) {
    let output = forcetrack(args);
    let message = stderr(&output);
    assert_eq!(output.status.code(), Some(2), "{args:?}: {message}");
    assert_eq!(message.lines().count(), 1, "{args:?}: {message:?}");
    assert!(
        message.contains(expected),
        "{args:?}: {message:?} lacks {expected:?}"
    );
    assert!(output.stdout.is_empty(), "{args:?}: nothing on stdout");
}

/// `-inf`, `-nan` and negative values of the float options reach the range
/// checks (not clap's "unexpected argument '-i'"), with or without `=`.
#[test]
fn float_options_take_values_starting_with_a_minus() {
    let cases: &[(&[&str], &str)] = &[
        (
            &["simulate", "--t-end", "-inf"],
            "t_end = −∞ is not a finite number: allowed 0.001 to 10000 s",
        ),
        (
            &["simulate", "--t-end", "-nan"],
            "t_end = NaN is not a finite number",
        ),
        (
            &["simulate", "--dt", "-inf"],
            "dt = −∞ is not a finite number",
        ),
        (
            &["metrics", "--rtol", "-1"],
            "rtol = -1 is out of range: allowed 1e-13 to 1",
        ),
        (
            &["metrics", "--atol", "-inf"],
            "atol = −∞ is not a finite number",
        ),
        (
            &["plot", "--output", "never.svg", "--scale", "-1"],
            "scale = -1 is out of range: allowed 0.5 to 4",
        ),
        (
            &["plot", "--output", "never.svg", "--scale", "-inf"],
            "scale = −∞ is not a finite number: allowed 0.5 to 4",
        ),
    ];
    for (args, expected) in cases {
        assert_bad_input(args, expected);
    }
    assert!(!std::path::Path::new("never.svg").exists());
}

/// `--dt` is checked by every command that takes it, as `simulate` checks
/// it, even where it changes nothing (`metrics`, `poles`, `sweep`).
#[test]
fn dt_is_checked_by_every_command() {
    let sweep = ["sweep", "--x", "k=5:100:2", "--y", "bt=1:2:2"];
    for command in [
        &["metrics"][..],
        &["poles"],
        &sweep,
        &["bench", "--runs", "1"],
    ] {
        for (dt, expected) in [
            (
                "nan",
                "dt = NaN is not a finite number: allowed 1e-7 to 5 s",
            ),
            ("-1", "dt = -1 s is out of range: allowed 1e-7 to 5 s"),
            ("1e308", "dt = 1e308 s is out of range: allowed 1e-7 to 5 s"),
            ("0", "dt = 0 s is out of range"),
        ] {
            let mut args = command.to_vec();
            args.extend(["--dt", dt]);
            assert_bad_input(&args, expected);
        }
    }
}

/// `forcetrack` alone prints the help (the commands), exit 2.
#[test]
fn no_arguments_print_the_help() {
    let output = forcetrack(&[]);
    assert_eq!(output.status.code(), Some(2));
    let help = stderr(&output);
    assert!(help.contains("Usage: forcetrack <COMMAND>"), "{help}");
    for command in [
        "simulate", "metrics", "sweep", "poles", "plot", "params", "bench",
    ] {
        assert!(
            help.contains(&format!("  {command} ")),
            "{command} missing: {help}"
        );
    }
}

/// Off the paper's case (a finite f_max, a moving set-point) bench has no
/// paper-case evaluation to time: `rhs_paper_ns=n/a`, said why on stderr;
/// every other value is a finite number, never NaN.
#[test]
fn bench_prints_no_nan_off_the_paper_case() {
    for (extra, paper_case) in [
        (&["--set", "f_max=5"][..], false),
        (&["--setpoint", "sine"], false),
        (&[], true),
    ] {
        let mut args = vec!["bench", "--ode45", "--dt", "5", "--runs", "1"];
        args.extend(extra);
        let output = forcetrack(&args);
        assert!(output.status.success(), "{args:?}: {}", stderr(&output));
        let text = stdout(&output);
        for pair in text.split_whitespace() {
            let (key, value) = pair.split_once('=').expect("key=value");
            if key == "rhs_paper_ns" && !paper_case {
                assert_eq!(value, "n/a", "{args:?}");
                continue;
            }
            let number: f64 = value
                .parse()
                .unwrap_or_else(|_| panic!("{args:?}: {pair} is not a number"));
            assert!(number.is_finite(), "{args:?}: {pair}");
        }
        assert!(text.contains("rhs_paper_ns="), "{text}");
        assert_eq!(
            stderr(&output).contains("rhs_paper_ns=n/a: this run is not the paper's case"),
            !paper_case,
            "{args:?}: {}",
            stderr(&output)
        );
    }
}

/// `poles` gives the sampled loop's stability limit and its map's spectral
/// radius at the run's `ts`: trial B is stable sampled at 2.8 ms, not at
/// 2.9 ms (as simulation finds, tests/sampled.rs).
#[test]
fn poles_give_the_sampled_stability_limit_and_the_spectral_radius_at_ts() {
    let named = |args: &[&str]| -> Vec<(String, String)> {
        let output = forcetrack(args);
        assert!(output.status.success(), "{args:?}: {}", stderr(&output));
        stdout(&output)
            .lines()
            .filter_map(|l| l.split_once('='))
            .map(|(n, v)| (n.to_string(), v.to_string()))
            .collect()
    };
    let value = |lines: &[(String, String)], name: &str| -> String {
        lines
            .iter()
            .find(|(n, _)| n == name)
            .unwrap_or_else(|| panic!("no {name} in {lines:?}"))
            .1
            .clone()
    };
    let continuous = named(&["poles"]);
    assert_eq!(value(&continuous, "spectral_radius"), "none");
    let limit: f64 = value(&continuous, "ts_stability_limit").parse().unwrap();
    assert!((0.0028..0.0029).contains(&limit), "{limit}");
    for (ts, stable) in [("0.0028", true), ("0.0029", false)] {
        let sampled = named(&["poles", "--set", &format!("ts={ts}")]);
        // The same limit: the sampled loop rests where the continuous one does.
        assert_eq!(value(&sampled, "ts_stability_limit"), limit.to_string());
        let radius: f64 = value(&sampled, "spectral_radius").parse().unwrap();
        assert_eq!(radius < 1.0, stable, "ts = {ts}: spectral radius {radius}");
    }
}

/// A run that no robot could make says so on stderr, its output unchanged:
/// 50 ms sampling (past trial B's limit; F_in at 2e5 N) and F_d = 1000 N
/// (F_in near 1 MN, the robot 3.85 m deep). Trial B says nothing.
#[test]
fn physically_absurd_runs_say_so_on_stderr() {
    for command in ["simulate", "metrics"] {
        let output = forcetrack(&[command, "--dt", "0.01"]);
        assert!(output.status.success());
        assert_eq!(stderr(&output), "", "{command}");
        let slow = forcetrack(&[command, "--dt", "0.01", "--set", "ts=0.05"]);
        assert!(slow.status.success(), "{}", stderr(&slow));
        let notes = stderr(&slow);
        assert!(
            notes.contains(
                "note: T_s = 0.05 s is past the sampled loop's stability limit, 0.002805 s"
            ),
            "{notes}"
        );
        assert!(notes.contains("note: |F_in| reaches 204815 N"), "{notes}");
        let hard = forcetrack(&[command, "--dt", "0.01", "--set", "fd=1000"]);
        let notes = stderr(&hard);
        assert!(notes.contains("over 100 times F_d = 1000 N"), "{notes}");
        assert!(notes.contains("the robot ends 3.85 m deep"), "{notes}");
    }
}

/// `anti_windup` without an actuator limit changes nothing: a note says so.
#[test]
fn anti_windup_without_an_actuator_limit_is_noted() {
    let alone = forcetrack(&["metrics", "--set", "anti_windup=1"]);
    assert!(alone.status.success());
    assert!(
        stderr(&alone).contains("note: --set anti_windup takes effect only with an actuator limit"),
        "{}",
        stderr(&alone)
    );
    assert_eq!(stdout(&alone), stdout(&forcetrack(&["metrics"])));
    let limited = forcetrack(&["metrics", "--set", "anti_windup=1", "--set", "f_max=5"]);
    assert_eq!(stderr(&limited), "");
}

/// The frozen-estimate controller has poles too: its estimates are
/// constants, so only the robot's two states are linearised, at the rest
/// point the run reaches.
#[test]
fn poles_of_the_fixed_controller_are_the_robots_two() {
    let output = forcetrack(&["poles", "--controller", "fixed", "--t-end", "20"]);
    assert!(output.status.success(), "{}", stderr(&output));
    let text = stdout(&output);
    let (named, poles): (Vec<&str>, Vec<&str>) = text.lines().partition(|l| l.contains('='));
    let value = |name: &str| -> f64 {
        let line = named
            .iter()
            .find(|l| l.starts_with(&format!("{name}=")))
            .unwrap_or_else(|| panic!("no {name} in {text}"));
        line.split_once('=').unwrap().1.parse().unwrap()
    };
    assert_eq!(value("k_hat"), 37.5, "frozen at 75 % of trial B's 50");
    // The equilibrium is where the run rests.
    let run = Table::parse(&stdout(&forcetrack(&[
        "simulate",
        "--controller",
        "fixed",
        "--t-end",
        "20",
        "--dt",
        "1",
    ])));
    let x_end = *run.column("x").last().unwrap();
    assert!(
        (value("x") - x_end).abs() < 1e-9,
        "{} vs {x_end}",
        value("x")
    );
    assert_eq!(poles.len(), 2, "{text}");
    for pole in poles {
        let (re, _) = pole.split_once(',').unwrap();
        assert!(re.parse::<f64>().unwrap() < 0.0, "{pole} does not decay");
    }
    assert!(value("predicted_settling_time") > 0.0);
}

/// A run that has not settled, from whose end Newton's steps leave the
/// projection interval: the message names the state the run reached (its
/// last row), not Newton's iterate (it said "k̂_e = -15791 N/mⁿ" for
/// `b_hat0=-100000`, a value the run never had), and the interval, with ∞
/// for no upper bound, as "outside" it (not "on a bound").
#[test]
fn poles_blame_the_state_the_run_reached_not_newtons_iterate() {
    for (set, interval) in [("b_hat0=-100000", "[3.75, ∞]"), ("ke=0.01", "[0.00075, ∞]")] {
        let run = Table::parse(&stdout(&forcetrack(&[
            "simulate", "--set", set, "--dt", "1",
        ])));
        let last = |column: &str| rounded(*run.column(column).last().unwrap());
        assert_bad_input(
            &["poles", "--set", set],
            &format!(
                "no equilibrium found near the final state (x = {} m, k̂_e = {} N/mⁿ): Newton's steps from it took k̂_e outside its projection interval {interval} N/mⁿ",
                last("x"),
                last("k_hat")
            ),
        );
    }
    assert!(!stderr(&forcetrack(&["poles", "--set", "b_hat0=-100000"])).contains("15791"));
}

/// `metrics` and `poles` print the shortest text that reads back, with an
/// exponent for tiny magnitudes (not `-0.00000000000000033306690738754696`).
#[test]
fn metrics_and_poles_numbers_read_back_and_tiny_ones_have_an_exponent() {
    let metrics = stdout(&forcetrack(&["metrics", "--t-end", "10000"]));
    let poles = stdout(&forcetrack(&["poles"]));
    let values: Vec<&str> = metrics
        .lines()
        .chain(poles.lines())
        .flat_map(|line| line.split_once('=').map_or(line, |(_, v)| v).split(','))
        .filter(|v| *v != "none")
        .collect();
    assert!(values.len() > 20, "{metrics}{poles}");
    let mut tiny = 0;
    for text in values {
        let value: f64 = text.parse().unwrap_or_else(|_| panic!("{text}"));
        let is_tiny = value != 0.0 && value.abs() < 1e-4;
        tiny += usize::from(is_tiny);
        assert_eq!(is_tiny, text.contains('e'), "{text}");
        assert!(text.len() <= 24, "{text}");
    }
    // The final force error at 10,000 s and the zero pole are tiny.
    assert!(tiny >= 2, "{metrics}{poles}");
}

/// An option and `--set` of the same parameter together are refused: which
/// should win would be a guess.
#[test]
fn an_option_and_set_of_the_same_parameter_are_refused() {
    for command in ["simulate", "metrics", "poles"] {
        assert_bad_input(
            &[command, "--t-end", "1", "--set", "t_end=2"],
            "--t-end 1 and --set t_end=2 both set t_end: give one of them",
        );
        assert_bad_input(
            &[command, "--seed", "5", "--set", "seed=7"],
            "--seed 5 and --set seed=7 both set seed: give one of them",
        );
    }
}

/// One name given twice to `--set` is refused (the last used to win,
/// silently), for every command that takes `--set`, naming both.
#[test]
fn a_repeated_set_of_one_name_is_refused() {
    let figure = scratch_dir("repeated-set").join("never.svg");
    let plot = ["plot", "--output", figure.to_str().unwrap()];
    for command in [
        &["simulate"][..],
        &["metrics"],
        &["poles"],
        &plot,
        &["bench"],
    ] {
        assert_bad_input(
            &[
                command,
                &["--set", "k=10", "--set", "bt=3", "--set", "k=20"],
            ]
            .concat(),
            "--set k=10 and --set k=20 both set k: give one of them",
        );
        assert_bad_input(
            &[command, &["--set", "k=10", "--set", " k = 10"]].concat(),
            "--set k=10 and --set  k = 10 both set k",
        );
    }
    assert!(!figure.exists());
    assert_bad_input(
        &[
            "sweep",
            "--x",
            "bt=1:2:2",
            "--y",
            "alpha=1e-9:1e-8:2",
            "--set",
            "k=10",
            "--set",
            "k=20",
        ],
        "--set k=10 and --set k=20 both set k",
    );
}

/// Noise, delay, seed and the velocity source change nothing without a
/// sampled controller: a note says so on stderr, the output is the same.
#[test]
fn settings_of_the_sampled_controller_are_noted_when_ts_is_0() {
    let plain = forcetrack(&["metrics", "--t-end", "1"]);
    assert!(plain.status.success());
    assert!(stderr(&plain).is_empty(), "{}", stderr(&plain));
    for (extra, named) in [
        (&["--set", "noise_x=1e-4"][..], "--set noise_x"),
        (&["--set", "noise_v=1e-3"], "--set noise_v"),
        (&["--set", "delay_samples=1"], "--set delay_samples"),
        (&["--seed", "5"], "--seed"),
        (&["--velocity", "difference"], "--velocity difference"),
    ] {
        let mut args = vec!["metrics", "--t-end", "1"];
        args.extend(extra);
        let output = forcetrack(&args);
        assert!(output.status.success(), "{args:?}: {}", stderr(&output));
        assert_eq!(output.stdout, plain.stdout, "{args:?}: the output changed");
        let note = stderr(&output);
        assert_eq!(note.lines().count(), 1, "{args:?}: {note}");
        assert!(
            note.starts_with(&format!(
                "note: {named} takes effect only with a sampled controller (--set ts="
            )),
            "{args:?}: {note}"
        );
        // Sampled, they take effect and nothing is noted.
        args.extend(["--set", "ts=0.001"]);
        let output = forcetrack(&args);
        assert!(output.status.success(), "{args:?}: {}", stderr(&output));
        assert!(stderr(&output).is_empty(), "{args:?}: {}", stderr(&output));
    }
}

/// A bound derived with rounding error (k̂_e(0) = 33 % of 0.7 =
/// 0.23099999999999998) accepts the value a person writes for it and is
/// shown as one (0.231, not 17 digits).
#[test]
fn a_derived_bound_accepts_and_shows_its_rounded_value() {
    let base = [
        "metrics",
        "--t-end",
        "0.5",
        "--set",
        "ke=0.7",
        "--set",
        "k_hat0_pct=33",
    ];
    let output = forcetrack(&[&base[..], &["--set", "k_hat_min=0.231"]].concat());
    assert!(output.status.success(), "{}", stderr(&output));
    assert_bad_input(
        &[&base[..], &["--set", "k_hat_min=0.2311"]].concat(),
        "k_hat_min = 0.2311 N/mⁿ is out of range: allowed 1e-6 to 0.231 N/mⁿ",
    );
    assert_bad_input(
        &[&base[..], &["--set", "k_hat_max=0.2309"]].concat(),
        "k_hat_max = 0.2309 N/mⁿ is out of range: allowed 0.231 to 1e9 N/mⁿ",
    );
}

#[test]
fn max_steps_sets_the_step_budget_within_its_range() {
    // k_e = 0.5 N/mⁿ needs more than 50,000 steps at rtol 1e-9 (the page's
    // budget) and fewer than the CLI's default 200,000.
    let base = ["metrics", "--set", "ke=0.5"];
    let finished = forcetrack(&base);
    assert!(finished.status.success(), "{}", stderr(&finished));
    let steps: usize = stdout(&finished)
        .lines()
        .find_map(|line| line.strip_prefix("steps="))
        .and_then(|n| n.parse().ok())
        .expect("steps= line");
    let rejected: usize = stdout(&finished)
        .lines()
        .find_map(|line| line.strip_prefix("rejected_steps="))
        .and_then(|n| n.parse().ok())
        .expect("rejected_steps= line");
    assert!(steps + rejected > 50_000, "{steps} + {rejected} steps");
    let short = forcetrack(&[&base[..], &["--max-steps", "50000"]].concat());
    assert_eq!(short.status.code(), Some(1), "{}", stdout(&short));
    assert!(
        stderr(&short).starts_with("error: step budget of 50000 steps exhausted at t = "),
        "{}",
        stderr(&short)
    );
    for bad in ["0", "100000001"] {
        let refused = forcetrack(&["metrics", "--max-steps", bad]);
        assert_eq!(refused.status.code(), Some(2), "--max-steps {bad}");
        assert_eq!(
            stderr(&refused).trim(),
            format!("error: max_steps = {bad} is out of range: allowed 1 to 100000000")
        );
    }
}

#[test]
fn the_order_of_the_sets_never_changes_the_run() {
    let sets = [
        ["--set", "k_hat0=30"],
        ["--set", "k_hat0_pct=50"],
        ["--set", "b_hat0=2"],
    ];
    let mut outputs = Vec::new();
    for order in [[0, 1, 2], [1, 0, 2], [2, 1, 0], [1, 2, 0]] {
        let mut args = vec!["metrics", "--t-end", "0.5"];
        for i in order {
            args.extend(sets[i]);
        }
        let output = forcetrack(&args);
        assert!(output.status.success(), "{}", stderr(&output));
        outputs.push(stdout(&output));
    }
    assert!(outputs.iter().all(|o| o == &outputs[0]), "{outputs:?}");
    // The explicit estimate beats the fraction: k̂_e(0) = 30, not 50 % of 50.
    let output = forcetrack(&[
        "simulate",
        "--t-end",
        "0.01",
        "--dt",
        "0.01",
        "--set",
        "k_hat0_pct=50",
        "--set",
        "k_hat0=30",
    ]);
    let table = Table::parse(&stdout(&output));
    assert_eq!(table.column("k_hat")[0], 30.0);
}

#[test]
fn metrics_say_when_k_hat_ends_held_at_a_bound() {
    let held = |args: &[&str]| {
        let output = forcetrack(&[&["metrics"], args].concat());
        assert!(output.status.success(), "{}", stderr(&output));
        let text = stdout(&output);
        let line = text
            .lines()
            .find_map(|l| l.strip_prefix("k_hat_at_bound="))
            .unwrap_or_else(|| panic!("no k_hat_at_bound in {text}"))
            .to_string();
        (line, stderr(&output))
    };
    // k̂_e(0) = 1000: the default floor is 100 > k_e = 50, and k̂_e stays there.
    let (at, note) = held(&["--set", "k_hat0=1000", "--t-end", "20"]);
    assert_eq!(at, "floor");
    assert!(
        note.contains("k_hat_min") && note.contains("floor"),
        "{note}"
    );
    let (at, _) = held(&[
        "--set",
        "k_hat0=20",
        "--set",
        "k_hat_max=30",
        "--t-end",
        "5",
    ]);
    assert_eq!(at, "ceiling");
    let (at, note) = held(&[]);
    assert_eq!(at, "none");
    assert!(!note.contains("floor"), "{note}");
    // A ceiling where k_e is: held there, and the force settles all the same.
    let (at, note) = held(&["--set", "k_hat_max=50", "--t-end", "30"]);
    assert_eq!(at, "ceiling");
    assert!(!note.contains("cannot settle"), "{note}");
}

#[test]
fn a_failed_run_advises_only_what_was_tried_and_completes_it() {
    let output = forcetrack(&["metrics", "--set", "ke=0.5", "--max-steps", "50000"]);
    assert_eq!(output.status.code(), Some(1));
    let message = stderr(&output);
    let steps = message
        .split("tried, it completes with --max-steps ")
        .nth(1)
        .and_then(|rest| rest.split(|c: char| !c.is_ascii_digit()).next())
        .unwrap_or_else(|| panic!("no budget advised: {message}"));
    assert!(!message.contains("raise rtol"), "{message}");
    let output = forcetrack(&["metrics", "--set", "ke=0.5", "--max-steps", steps]);
    assert!(
        output.status.success(),
        "--max-steps {steps}: {}",
        stderr(&output)
    );
    if message.contains("--ode45") {
        let output = forcetrack(&[
            "metrics",
            "--set",
            "ke=0.5",
            "--max-steps",
            "50000",
            "--ode45",
        ]);
        assert!(output.status.success(), "{}", stderr(&output));
    }
}
