//! `forcetrack sweep` as a user meets it: a cell is the single run, threads
//! and shards change no byte, bad axes are one line and exit 2, closed and
//! full outputs are handled.

// Not every helper is used here.
#[allow(dead_code)]
mod common;

use common::{forcetrack, stderr, stdout, with_closed_stdout, with_full_stdout};

/// A small grid with a failed row: with α = 1e-12 (a very fast stiffness
/// adaptation) no K finishes 2 s within the step budget (`k̂_e` chatters
/// on its floor). K = 10⁴ was left out of the row: there the
/// transient is so ill-conditioned that whether it finishes depends on the
/// last bits of the step sequence (it did with one version of the stiffness
/// switch and not with the next).
const GRID: [&str; 8] = [
    "sweep",
    "--x",
    "k=25:500:3:log",
    "--y",
    "alpha=1e-12:1e-7:2:log",
    "--ode45",
    "--t-end",
    "2",
];

#[test]
fn every_cell_equals_forcetrack_metrics_for_its_two_values() {
    let output = forcetrack(&GRID);
    assert!(output.status.success(), "{}", stderr(&output));
    let text = stdout(&output);
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(&header[..3], ["k", "alpha", "status"]);
    let rows: Vec<&str> = lines.collect();
    assert_eq!(rows.len(), 6);
    let (mut ok, mut checked) = (0, 0);
    let mut previous_y = None;
    for (i, line) in rows.iter().enumerate() {
        let fields: Vec<&str> = line.splitn(3, ',').collect();
        let (x, y) = (fields[0], fields[1]);
        // Row-major, y outer: y changes every 3 rows.
        if i % 3 == 0 {
            assert_ne!(Some(y), previous_y);
            previous_y = Some(y);
        } else {
            assert_eq!(Some(y), previous_y);
        }
        let single = forcetrack(&[
            "metrics",
            "--ode45",
            "--t-end",
            "2",
            "--set",
            &format!("k={x}"),
            "--set",
            &format!("alpha={y}"),
        ]);
        let rest = fields[2];
        if let Some(values) = rest.strip_prefix("ok,") {
            ok += 1;
            assert!(single.status.success(), "{x},{y}: {}", stderr(&single));
            let printed: Vec<String> = stdout(&single)
                .lines()
                .take(header.len() - 3)
                .map(|line| line.split_once('=').unwrap().1.to_string())
                .collect();
            assert_eq!(values.split(',').collect::<Vec<_>>(), printed, "{x},{y}");
        } else {
            // A failed cell: quoted reason = the single run's message, empty metrics.
            assert!(rest.starts_with('"'), "{rest}");
            assert!(!single.status.success());
            let reason = stderr(&single);
            let reason = reason.trim().strip_prefix("error: ").unwrap();
            // A single run also tries the numerical remedies and says which
            // complete it; a sweep's cell gives the failure alone.
            let reason = reason.split("; tried, it completes with").next().unwrap();
            assert!(rest.contains(reason), "{rest} vs {reason}");
            assert!(rest.ends_with(&",".repeat(header.len() - 3)));
        }
        checked += 1;
    }
    assert_eq!(checked, 6);
    assert_eq!(ok, 3, "the grid has one failed row and one that runs");
}

#[test]
fn threads_and_shards_change_no_byte() {
    let whole = forcetrack(&[&GRID[..], &["--threads", "1"]].concat());
    assert!(whole.status.success(), "{}", stderr(&whole));
    for threads in ["2", "3", "7"] {
        let other = forcetrack(&[&GRID[..], &["--threads", threads]].concat());
        assert_eq!(stdout(&other), stdout(&whole), "--threads {threads}");
    }
    // 2 rows in 2, 3 and 5 shards (some of them empty).
    for shards in [2, 3, 5] {
        let mut joined = String::new();
        for shard in 1..=shards {
            let part =
                forcetrack(&[&GRID[..], &["--shard", &format!("{shard}/{shards}")]].concat());
            assert!(part.status.success(), "{}", stderr(&part));
            joined.push_str(&stdout(&part));
        }
        assert_eq!(joined, stdout(&whole), "{shards} shards");
    }
}

#[test]
fn bad_axes_threads_and_shards_exit_2_with_one_line() {
    for (args, needle) in [
        (
            &["--x", "q=1:2:3", "--y", "bt=1:2:3"][..],
            "unknown parameter 'q'",
        ),
        (
            &["--x", "k=5:5:3", "--y", "bt=1:2:3"],
            "LO = 5 must be below HI = 5",
        ),
        (
            &["--x", "k=5:10:1", "--y", "bt=1:2:3"],
            "N = 1 is out of range",
        ),
        (
            &["--x", "k=5:10:1025", "--y", "bt=1:2:3"],
            "allowed 2 to 1024",
        ),
        (
            &["--x", "k=5:10:3", "--y", "v0=-1:2:3:log"],
            "log axis needs LO > 0",
        ),
        (&["--x", "k=5:10:3", "--y", "k=1:2:3"], "both axes are k"),
        (
            &["--x", "k=5:10:3", "--y", "bt=1:2:3", "--shard", "0/2"],
            "I = 0",
        ),
        (
            &["--x", "k=5:10:3", "--y", "bt=1:2:3", "--shard", "3/2"],
            "I = 3",
        ),
        (
            &["--x", "k=5:10:3", "--y", "bt=1:2:3", "--threads", "0"],
            "--threads 0",
        ),
        (&["--x", "k=5:1e9:3", "--y", "bt=1:2:3"], "k = 1e9"),
        (&["--x", "k=5:10:3"], "--y"),
        // An axis of a parameter an option sets would drop the option's value.
        (
            &["--x", "k=5:10:3", "--y", "bt=1:2:3", "--set", "k=50"],
            "--set k=50 and --x k=5:10:3 both set k: give one of them",
        ),
        (
            &["--x", "k=5:10:3", "--y", "bt=1:2:3", "--set", "bt=4"],
            "--set bt=4 and --y bt=1:2:3 both set bt",
        ),
        (
            &["--x", "t_end=1:2:2", "--y", "bt=1:2:3", "--t-end", "3"],
            "--t-end 3 and --x t_end=1:2:2 both set t_end",
        ),
        (
            &[
                "--x",
                "k=5:10:3",
                "--y",
                "seed=1:2:2",
                "--seed",
                "4",
                "--set",
                "ts=0.001",
            ],
            "--seed 4 and --y seed=1:2:2 both set seed",
        ),
    ] {
        let output = forcetrack(&[&["sweep"][..], args].concat());
        let message = stderr(&output);
        assert_eq!(output.status.code(), Some(2), "{args:?}: {message}");
        assert_eq!(message.lines().count(), 1, "{args:?}: {message}");
        assert!(message.contains(needle), "{args:?}: {message}");
        assert!(stdout(&output).is_empty(), "{args:?}");
    }
}

#[test]
fn a_closed_or_full_stdout_is_handled() {
    let output = with_closed_stdout(&[
        "sweep",
        "--x",
        "k=5:100:64",
        "--y",
        "bt=0.5:10:64",
        "--ode45",
    ]);
    assert!(output.status.success(), "{}", stderr(&output));
    assert!(stderr(&output).is_empty(), "{}", stderr(&output));

    let output = with_full_stdout(&GRID);
    assert_eq!(output.status.code(), Some(1));
    assert_eq!(stderr(&output).lines().count(), 1, "{}", stderr(&output));
}

#[test]
fn output_is_written_atomically() {
    let dir = std::env::temp_dir().join(format!("forcetrack-sweep-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("map.csv");
    let output = forcetrack(&[&GRID[..], &["--output", path.to_str().unwrap()]].concat());
    assert!(output.status.success(), "{}", stderr(&output));
    let written = std::fs::read_to_string(&path).unwrap();
    assert_eq!(written, stdout(&forcetrack(&GRID)));
    std::fs::remove_dir_all(&dir).unwrap();
}

/// An axis of a whole-number parameter whose middle values would not be
/// whole is refused up front, naming the value; one whose values all are
/// runs.
#[test]
fn a_whole_number_axis_with_fractional_values_is_refused() {
    let output = forcetrack(&[
        "sweep",
        "--t-end",
        "0.5",
        "--x",
        "delay_samples=0:1:3",
        "--y",
        "k=10:20:2",
    ]);
    let message = stderr(&output);
    assert_eq!(output.status.code(), Some(2), "{message}");
    assert_eq!(message.lines().count(), 1, "{message}");
    assert!(
        message.contains(
            "--x delay_samples=0:1:3: the axis would give delay_samples = 0.5, not a whole number"
        ),
        "{message}"
    );
    assert!(stdout(&output).is_empty());
    let output = forcetrack(&[
        "sweep",
        "--t-end",
        "0.5",
        "--set",
        "ts=0.001",
        "--y",
        "seed=1:3:3",
        "--x",
        "delay_samples=0:1:2",
    ]);
    assert!(output.status.success(), "{}", stderr(&output));
    let text = stdout(&output);
    let rows: Vec<&str> = text.lines().skip(1).collect();
    assert_eq!(rows.len(), 6);
    assert!(
        rows.iter().all(|row| row.split(',').nth(2) == Some("ok")),
        "{text}"
    );
}

/// Failed cells are counted on stderr (a pipe here, not a terminal); a
/// sweep where every cell failed still writes its CSV but exits 1.
#[test]
fn failed_cells_are_counted_and_all_failed_exits_1() {
    let output = forcetrack(&GRID);
    assert!(output.status.success(), "{}", stderr(&output));
    assert!(
        stderr(&output).contains("note: 3 of 6 cells failed"),
        "{}",
        stderr(&output)
    );
    let output = forcetrack(&[
        "sweep",
        "--t-end",
        "0.1",
        "--x",
        "xe=-10:-9:2",
        "--y",
        "k=1:2:2",
    ]);
    let message = stderr(&output);
    assert_eq!(output.status.code(), Some(1), "{message}");
    assert_eq!(message.lines().count(), 1, "{message}");
    assert!(
        message.contains("every cell failed (4 of 4); the first: xe = -10, k = 1: "),
        "{message}"
    );
    let text = stdout(&output);
    assert_eq!(
        text.lines().count(),
        5,
        "the header and 4 failed rows: {text}"
    );
    // A sweep with no failure says nothing on stderr.
    let output = forcetrack(&["sweep", "--x", "k=5:100:2", "--y", "bt=1:2:2"]);
    assert!(output.status.success());
    assert!(stderr(&output).is_empty(), "{}", stderr(&output));
}

/// Axis values and metrics are the shortest text that reads back, with an
/// exponent for tiny values (`1e-12`, not `0.000000000001`), as
/// `forcetrack metrics` prints them.
#[test]
fn sweep_numbers_read_back_and_tiny_ones_have_an_exponent() {
    let text = stdout(&forcetrack(&GRID));
    let ys: Vec<&str> = text
        .lines()
        .skip(1)
        .map(|row| row.split(',').nth(1).unwrap())
        .collect();
    assert_eq!(ys, ["1e-12", "1e-12", "1e-12", "1e-7", "1e-7", "1e-7"]);
    for row in text.lines().skip(1).filter(|row| row.contains(",ok,")) {
        for field in row.split(',').filter(|f| *f != "ok" && *f != "none") {
            let value: f64 = field.parse().unwrap_or_else(|_| panic!("{field} in {row}"));
            assert_eq!(
                value.abs() < 1e-4 && value != 0.0,
                field.contains('e'),
                "{field}"
            );
            assert!(field.len() <= 24, "{field}");
        }
    }
}

/// An axis of a sampled controller's setting with no sampled controller is
/// noted on stderr (its cells are all alike), not with one.
#[test]
fn an_axis_of_noise_without_sampling_is_noted() {
    let args = [
        "sweep",
        "--t-end",
        "0.2",
        "--x",
        "noise_x=0:1e-4:2",
        "--y",
        "k=5:10:2",
    ];
    let output = forcetrack(&args);
    assert!(output.status.success(), "{}", stderr(&output));
    assert!(
        stderr(&output)
            .starts_with("note: --x noise_x takes effect only with a sampled controller"),
        "{}",
        stderr(&output)
    );
    let output = forcetrack(&[&args[..], &["--set", "ts=0.001"]].concat());
    assert!(output.status.success(), "{}", stderr(&output));
    assert!(stderr(&output).is_empty(), "{}", stderr(&output));
}
