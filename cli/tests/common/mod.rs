//! What the CLI's integration tests share: running the binary and reading
//! its streams.

use std::process::{Command, Output, Stdio};

/// Runs `forcetrack` with `args` (no stdin) to completion.
pub fn forcetrack(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_forcetrack"))
        .args(args)
        .stdin(Stdio::null())
        .output()
        .expect("run forcetrack")
}

/// stdout as text.
pub fn stdout(output: &Output) -> String {
    String::from_utf8(output.stdout.clone()).expect("utf-8")
}

/// stderr as text.
pub fn stderr(output: &Output) -> String {
    String::from_utf8(output.stderr.clone()).expect("utf-8")
}

/// Runs `forcetrack` with `args`, its stdout a pipe closed before it writes.
pub fn with_closed_stdout(args: &[&str]) -> Output {
    let mut child = Command::new(env!("CARGO_BIN_EXE_forcetrack"))
        .args(args)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("run forcetrack");
    drop(child.stdout.take());
    child.wait_with_output().expect("wait for forcetrack")
}

/// Runs `forcetrack` with `args`, its stdout a full disk (`/dev/full`, Linux).
pub fn with_full_stdout(args: &[&str]) -> Output {
    let full = std::fs::OpenOptions::new()
        .write(true)
        .open("/dev/full")
        .expect("/dev/full is needed for this test (Linux)");
    Command::new(env!("CARGO_BIN_EXE_forcetrack"))
        .args(args)
        .stdin(Stdio::null())
        .stdout(full)
        .output()
        .expect("run forcetrack")
}
