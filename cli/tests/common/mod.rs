//! What the CLI's integration tests share: running the binary, reading
//! its streams, a scratch directory for the files it writes.

use std::path::{Path, PathBuf};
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

/// A fresh directory for one test's files, removed when the test ends
/// (passed or failed).
pub struct Scratch(PathBuf);

impl std::ops::Deref for Scratch {
    type Target = Path;

    fn deref(&self) -> &Path {
        &self.0
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// `forcetrack-<name>-<pid>` in the system's temporary directory, empty.
pub fn scratch_dir(name: &str) -> Scratch {
    let dir = std::env::temp_dir().join(format!("forcetrack-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("create a scratch directory");
    Scratch(dir)
}

/// The names in `dir` (hidden ones too), sorted.
pub fn entries(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .expect("read dir")
        .map(|entry| {
            entry
                .expect("entry")
                .file_name()
                .to_string_lossy()
                .into_owned()
        })
        .collect();
    names.sort();
    names
}
