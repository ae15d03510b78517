//! `--output` as a user meets it: a symbolic link is never replaced (its
//! target is written), a directory is refused before any work, for every
//! command that has the option.

// Not every helper is used here.
#[allow(dead_code)]
mod common;

use std::os::unix::fs::symlink;
use std::path::Path;

use common::{entries, forcetrack, scratch_dir, stderr, stdout};

/// `path`'s text, for an argument.
fn arg(path: &Path) -> &str {
    path.to_str().expect("a UTF-8 path")
}

/// Asserts `path` is still a symbolic link pointing at `to`.
fn assert_link(path: &Path, to: &str) {
    let meta = std::fs::symlink_metadata(path).expect("the link");
    assert!(meta.file_type().is_symlink(), "{path:?} was replaced");
    assert_eq!(std::fs::read_link(path).unwrap(), Path::new(to));
}

#[test]
fn a_symlinked_output_writes_its_target_and_stays_a_link() {
    let dir = scratch_dir("output-link");
    let (real, link) = (dir.join("real.csv"), dir.join("link.csv"));
    std::fs::write(&real, "old\n").unwrap();
    symlink("real.csv", &link).unwrap();
    let expected = stdout(&forcetrack(&["simulate", "--dt", "1"]));
    let output = forcetrack(&["simulate", "--dt", "1", "--output", arg(&link)]);
    assert!(output.status.success(), "{}", stderr(&output));
    assert!(output.stdout.is_empty());
    assert_link(&link, "real.csv");
    assert_eq!(std::fs::read_to_string(&real).unwrap(), expected);
    assert_eq!(entries(&dir), ["link.csv", "real.csv"], "a temporary left");

    // A chain of links ends at the same file; a failed run leaves it as it was.
    let chain = dir.join("chain.csv");
    symlink("link.csv", &chain).unwrap();
    std::fs::write(&real, "old\n").unwrap();
    let output = forcetrack(&["simulate", "--set", "alpha=1e-12", "--output", arg(&chain)]);
    assert_eq!(output.status.code(), Some(1), "{}", stderr(&output));
    assert_eq!(std::fs::read_to_string(&real).unwrap(), "old\n");
    let output = forcetrack(&["simulate", "--dt", "1", "--output", arg(&chain)]);
    assert!(output.status.success(), "{}", stderr(&output));
    assert_link(&chain, "link.csv");
    assert_link(&link, "real.csv");
    assert_eq!(std::fs::read_to_string(&real).unwrap(), expected);
    assert_eq!(entries(&dir), ["chain.csv", "link.csv", "real.csv"]);
}

#[test]
fn a_dangling_link_gets_its_target_created() {
    let dir = scratch_dir("output-dangling");
    let link = dir.join("new.csv");
    symlink("made.csv", &link).unwrap();
    let output = forcetrack(&[
        "sweep",
        "--x",
        "k=5:100:2",
        "--y",
        "bt=1:2:2",
        "--output",
        arg(&link),
    ]);
    assert!(output.status.success(), "{}", stderr(&output));
    assert_link(&link, "made.csv");
    let made = dir.join("made.csv");
    assert!(std::fs::symlink_metadata(&made).unwrap().is_file());
    let expected = stdout(&forcetrack(&[
        "sweep",
        "--x",
        "k=5:100:2",
        "--y",
        "bt=1:2:2",
    ]));
    assert_eq!(std::fs::read_to_string(&made).unwrap(), expected);
    assert_eq!(entries(&dir), ["made.csv", "new.csv"]);
}

/// A directory (or a name ending in `/`) is refused before the run, exit 2,
/// naming the path and why, for every command with `--output`; nothing is
/// created.
#[test]
fn a_directory_output_is_refused_before_any_work() {
    let dir = scratch_dir("output-directory");
    let csv_dir = dir.join("out");
    let svg_dir = dir.join("fig.svg");
    std::fs::create_dir(&csv_dir).unwrap();
    std::fs::create_dir(&svg_dir).unwrap();
    std::fs::write(dir.join("file.csv"), "").unwrap();
    let link_to_dir = dir.join("to-dir.csv");
    symlink("out", &link_to_dir).unwrap();
    let trailing = format!("{}/", arg(&dir.join("file.csv")));
    let missing = format!("{}/", arg(&dir.join("missing")));
    // A long horizon: a directory found only after the run was exit 1.
    let long = ["--t-end", "1000", "--dt", "1"];
    let cases: Vec<(Vec<&str>, &str, &str)> = vec![
        (
            vec!["simulate", "--output", arg(&csv_dir)],
            arg(&csv_dir),
            "is a directory; give a file path",
        ),
        (
            vec!["simulate", "--output", arg(&link_to_dir)],
            arg(&link_to_dir),
            "is a directory",
        ),
        (
            vec!["simulate", "--output", &trailing],
            &trailing,
            "ends in '/'",
        ),
        (
            vec!["simulate", "--output", &missing],
            &missing,
            "ends in '/'",
        ),
        (
            vec![
                "sweep",
                "--x",
                "k=5:100:64",
                "--y",
                "bt=1:2:64",
                "--output",
                arg(&csv_dir),
            ],
            arg(&csv_dir),
            "is a directory",
        ),
        (
            vec!["plot", "--output", arg(&svg_dir)],
            arg(&svg_dir),
            "is a directory",
        ),
    ];
    for (mut args, path, why) in cases {
        if args[0] != "sweep" {
            args.extend(long);
        }
        let output = forcetrack(&args);
        let message = stderr(&output);
        assert_eq!(output.status.code(), Some(2), "{args:?}: {message}");
        assert_eq!(message.lines().count(), 1, "{args:?}: {message}");
        assert!(
            message.contains(&format!("--output {path}: {why}")),
            "{args:?}: {message}"
        );
        assert!(output.stdout.is_empty(), "{args:?}");
    }
    assert_eq!(entries(&dir), ["fig.svg", "file.csv", "out", "to-dir.csv"]);
    assert!(entries(&csv_dir).is_empty() && entries(&svg_dir).is_empty());
}

/// Stopped by SIGINT (Ctrl-C) or SIGTERM while it writes `--output`, a run
/// removes its temporary and exits 130; the target is not created.
#[test]
fn an_interrupted_run_leaves_no_temporary() {
    use std::process::{Command, Stdio};
    use std::time::{Duration, Instant};
    for signal in ["INT", "TERM"] {
        let dir = scratch_dir(&format!("output-interrupt-{signal}"));
        let target = dir.join("long.csv");
        // 9·10⁷ rows: minutes of writing, so the signal comes mid-run.
        let mut child = Command::new(env!("CARGO_BIN_EXE_forcetrack"))
            .args(["simulate", "--t-end", "900", "--dt", "1e-5", "--output"])
            .arg(&target)
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .expect("start forcetrack");
        // Wait until the temporary exists and has grown (the run is writing).
        let started = Instant::now();
        let temporary = loop {
            let written = std::fs::read_dir(&*dir)
                .expect("read the scratch directory")
                .filter_map(Result::ok)
                .find(|entry| entry.metadata().is_ok_and(|meta| meta.len() > 1 << 20));
            if let Some(entry) = written {
                break entry.path();
            }
            assert!(
                started.elapsed() < Duration::from_secs(30),
                "no temporary grew in 30 s: {:?}",
                entries(&dir)
            );
            std::thread::sleep(Duration::from_millis(20));
        };
        assert!(temporary
            .file_name()
            .is_some_and(|name| name.to_string_lossy().ends_with(".tmp")));
        let killed = Command::new("kill")
            .args([format!("-{signal}"), child.id().to_string()])
            .status()
            .expect("run kill");
        assert!(killed.success());
        let status = child.wait().expect("wait for forcetrack");
        assert_eq!(status.code(), Some(130), "SIG{signal}: {status:?}");
        assert!(
            entries(&dir).is_empty(),
            "SIG{signal} left {:?}",
            entries(&dir)
        );
    }
}
