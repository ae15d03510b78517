//! `--output` as a user meets it: a symbolic link is never replaced (its
//! target is written), a directory is refused before any work, for every
//! command that has the option; a rewritten file keeps its mode and its
//! hard links; a long name is written; the temporary is private to the run
//! (nothing planted at a name is followed, two runs never share one).

// Not every helper is used here.
#[allow(dead_code)]
mod common;

use std::os::unix::fs::{symlink, MetadataExt, PermissionsExt};
use std::path::Path;
use std::process::{Command, Stdio};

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
/// removes its temporary and exits 128 + the signal (130, 143: SIGTERM
/// was 130 too); the target is not created.
#[test]
fn an_interrupted_run_leaves_no_temporary() {
    use std::time::{Duration, Instant};
    for (signal, code) in [("INT", 130), ("TERM", 143)] {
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
        // The name says what it is, for the one a SIGKILL would leave.
        let name = temporary
            .file_name()
            .unwrap()
            .to_string_lossy()
            .into_owned();
        assert!(
            name.starts_with(".long.csv.forcetrack-") && name.ends_with(".tmp"),
            "{name}"
        );
        let killed = Command::new("kill")
            .args([format!("-{signal}"), child.id().to_string()])
            .status()
            .expect("run kill");
        assert!(killed.success());
        let status = child.wait().expect("wait for forcetrack");
        assert_eq!(status.code(), Some(code), "SIG{signal}: {status:?}");
        assert!(
            entries(&dir).is_empty(),
            "SIG{signal} left {:?}",
            entries(&dir)
        );
    }
}

/// The mode bits of `path`.
fn mode(path: &Path) -> u32 {
    std::fs::metadata(path).expect("the file").mode() & 0o7777
}

/// This process's umask (Linux's /proc; std has no call for it).
fn umask() -> u32 {
    let status = std::fs::read_to_string("/proc/self/status").expect("/proc/self/status");
    let line = status
        .lines()
        .find_map(|line| line.strip_prefix("Umask:"))
        .expect("a Umask line (Linux 4.7 on)");
    u32::from_str_radix(line.trim(), 8).expect("an octal umask")
}

/// A rewritten file keeps its mode (a 0600 file became 0644); a new file
/// gets any new file's, 0666 less the umask.
#[test]
fn a_rewritten_file_keeps_its_mode() {
    let dir = scratch_dir("output-mode");
    let expected = stdout(&forcetrack(&["simulate", "--dt", "1"]));
    for kept in [0o600, 0o640, 0o604, 0o755] {
        let file = dir.join(format!("kept-{kept:o}.csv"));
        std::fs::write(&file, "old\n").unwrap();
        std::fs::set_permissions(&file, std::fs::Permissions::from_mode(kept)).unwrap();
        let output = forcetrack(&["simulate", "--dt", "1", "--output", arg(&file)]);
        assert!(output.status.success(), "{}", stderr(&output));
        assert_eq!(std::fs::read_to_string(&file).unwrap(), expected);
        assert_eq!(mode(&file), kept, "{file:?}: {:o}", mode(&file));
    }
    let new = dir.join("new.csv");
    let output = forcetrack(&["simulate", "--dt", "1", "--output", arg(&new)]);
    assert!(output.status.success(), "{}", stderr(&output));
    assert_eq!(mode(&new), 0o666 & !umask(), "{:o}", mode(&new));
    // Root rewriting another user's file leaves it theirs (where the tests
    // may give a file away: as root).
    let theirs = dir.join("theirs.csv");
    std::fs::write(&theirs, "old\n").unwrap();
    std::fs::set_permissions(&theirs, std::fs::Permissions::from_mode(0o640)).unwrap();
    if std::os::unix::fs::chown(&theirs, Some(65534), Some(65534)).is_ok() {
        let output = forcetrack(&["simulate", "--dt", "1", "--output", arg(&theirs)]);
        assert!(output.status.success(), "{}", stderr(&output));
        let meta = std::fs::metadata(&theirs).unwrap();
        assert_eq!(
            (meta.uid(), meta.gid(), mode(&theirs)),
            (65534, 65534, 0o640)
        );
    }
}

/// A file with another hard link is updated, not split from it: both names
/// show the new output (a rename gave the named one a new file and left
/// the other with the old content), and a failed run leaves both as they were.
#[test]
fn a_hard_linked_file_is_updated_through_every_link() {
    let dir = scratch_dir("output-hard-link");
    let (named, other) = (dir.join("named.csv"), dir.join("other.csv"));
    std::fs::write(&named, "old\n").unwrap();
    std::fs::hard_link(&named, &other).unwrap();
    let inode = std::fs::metadata(&named).unwrap().ino();
    let output = forcetrack(&["simulate", "--set", "alpha=1e-12", "--output", arg(&named)]);
    assert_eq!(output.status.code(), Some(1), "{}", stderr(&output));
    assert_eq!(std::fs::read_to_string(&other).unwrap(), "old\n");
    let expected = stdout(&forcetrack(&["simulate", "--dt", "1"]));
    let output = forcetrack(&["simulate", "--dt", "1", "--output", arg(&named)]);
    assert!(output.status.success(), "{}", stderr(&output));
    for path in [&named, &other] {
        let meta = std::fs::metadata(path).unwrap();
        assert_eq!((meta.ino(), meta.nlink()), (inode, 2), "{path:?} split");
        assert_eq!(std::fs::read_to_string(path).unwrap(), expected, "{path:?}");
    }
    assert_eq!(
        entries(&dir),
        ["named.csv", "other.csv"],
        "a temporary left"
    );
}

/// A valid name up to 255 bytes is written (one of 249 was refused: the
/// temporary's name, 9 bytes longer, was too long), leaving no temporary.
#[test]
fn a_name_of_up_to_255_bytes_is_written() {
    let dir = scratch_dir("output-long-name");
    let expected = stdout(&forcetrack(&["simulate", "--dt", "1"]));
    for length in [249, 255] {
        let name = format!("{}.csv", "x".repeat(length - 4));
        let file = dir.join(&name);
        let output = forcetrack(&["simulate", "--dt", "1", "--output", arg(&file)]);
        assert!(output.status.success(), "{length}: {}", stderr(&output));
        assert_eq!(std::fs::read_to_string(&file).unwrap(), expected);
        assert_eq!(entries(&dir), [name]);
        std::fs::remove_file(&file).unwrap();
    }
}

/// `unshare` and its options that run a command as PID 1 of a new PID
/// namespace (`-pf` as root, `-Urpf` in a user namespace otherwise), or
/// `None` where neither works here.
fn as_pid_1() -> Option<&'static [&'static str]> {
    [&["-pf"][..], &["-Urpf"]].into_iter().find(|options| {
        Command::new("unshare")
            .args(*options)
            .args(["sh", "-c", "test $$ = 1"])
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .status()
            .is_ok_and(|status| status.success())
    })
}

/// `forcetrack args` as PID 1 of its own PID namespace.
fn forcetrack_as_pid_1(options: &[&str], args: &[&str]) -> Command {
    let mut command = Command::new("unshare");
    command
        .args(options)
        .arg(env!("CARGO_BIN_EXE_forcetrack"))
        .args(args)
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::piped());
    command
}

/// A symbolic link planted where the temporary used to be (`.NAME.PID.tmp`,
/// a name anyone could predict: in a shared 1777 directory another user's
/// link made root overwrite a 0600 file) is not followed, by a failed run
/// or a good one: the file it points at keeps its content.
#[test]
fn a_link_planted_at_a_temporary_name_is_not_followed() {
    let Some(options) = as_pid_1() else {
        eprintln!("skipped: `unshare` cannot start a PID namespace here");
        return;
    };
    let dir = scratch_dir("output-planted");
    let victim = dir.join("victim");
    std::fs::write(&victim, "secret\n").unwrap();
    std::fs::set_permissions(&victim, std::fs::Permissions::from_mode(0o600)).unwrap();
    let planted = dir.join(".out.csv.1.tmp");
    symlink(&victim, &planted).unwrap();
    let out = dir.join("out.csv");
    for (args, code) in [
        (&["simulate", "--set", "alpha=1e-12"][..], 1),
        (&["simulate", "--dt", "1"], 0),
    ] {
        let output = forcetrack_as_pid_1(options, &[args, &["--output", arg(&out)]].concat())
            .output()
            .expect("run unshare");
        assert_eq!(
            output.status.code(),
            Some(code),
            "{args:?}: {}",
            stderr(&output)
        );
        let kept = std::fs::read_to_string(&victim).unwrap();
        assert!(
            kept == "secret\n",
            "{args:?}: the link's target was overwritten ({} bytes)",
            kept.len()
        );
        assert_eq!(mode(&victim), 0o600);
        assert_link(&planted, arg(&victim));
    }
    assert_eq!(entries(&dir), [".out.csv.1.tmp", "out.csv", "victim"]);
}

/// Two runs with one PID (containers on a shared volume) writing one file
/// at once: each has its own temporary, both succeed, and the file is one
/// run's whole output (they shared `.NAME.1.tmp`: one exited 0 and the file
/// mixed both runs).
#[test]
fn two_runs_with_one_pid_do_not_share_a_temporary() {
    let Some(options) = as_pid_1() else {
        eprintln!("skipped: `unshare` cannot start a PID namespace here");
        return;
    };
    let dir = scratch_dir("output-same-pid");
    let out = dir.join("same.csv");
    // 10⁵ rows each, so the two runs overlap.
    let runs = [
        [
            "simulate", "--preset", "trial-a", "--t-end", "10", "--dt", "1e-4",
        ],
        [
            "simulate", "--preset", "trial-b", "--t-end", "10", "--dt", "1e-4",
        ],
    ];
    let children: Vec<_> = runs
        .iter()
        .map(|args| {
            forcetrack_as_pid_1(options, &[&args[..], &["--output", arg(&out)]].concat())
                .spawn()
                .expect("start unshare")
        })
        .collect();
    for child in children {
        let output = child.wait_with_output().expect("wait for unshare");
        assert!(output.status.success(), "{}", stderr(&output));
    }
    let written = std::fs::read_to_string(&out).unwrap();
    let whole: Vec<String> = runs.iter().map(|args| stdout(&forcetrack(args))).collect();
    assert!(
        whole.contains(&written),
        "{} bytes, neither run's output ({} and {} bytes)",
        written.len(),
        whole[0].len(),
        whole[1].len()
    );
    assert_eq!(entries(&dir), ["same.csv"]);
}
