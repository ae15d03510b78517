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
