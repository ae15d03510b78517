//! The page's end-to-end tests (`e2e/tests/*.test.mjs`, one file per
//! feature on `node:test`) and the type-check of its JavaScript.
//!
//! `cargo xtask e2e [FILE…] [--name PATTERN]` builds the page, assembles
//! `dist/`, serves it with `python3 -m http.server` and runs the given files
//! (all of them by default) with `node --test`, one file at a time (two
//! Chromium instances at once only slow each other on a small machine).
//! `--name` runs only the tests whose name matches (node's
//! `--test-name-pattern`). Success is read from node's own TAP summary
//! (`# pass N`, `# fail N`), not from its exit status alone.

use std::ffi::OsString;
use std::path::{Path, PathBuf};
use std::process::Command;

use crate::tools::{Browser, Tools};
use crate::{build_web, dist, docs, node_for_page, repo_root, run_streamed, step, TaskResult};

/// Where the test files live, relative to `e2e/`.
const TESTS_DIR: &str = "tests";
/// A test that has not finished in this long is failed (the gain map's
/// checks wait up to 90 s for a map on a loaded machine).
const TEST_TIMEOUT_MS: u32 = 300_000;
/// The type-check's projects: the page's modules, and the map's worker (a
/// worker's global scope), each against the wasm-bindgen `.d.ts`.
const TSCONFIGS: [&str; 2] = ["e2e/tsconfig.www.json", "e2e/tsconfig.worker.json"];

/// `cargo xtask e2e [FILE…] [--name PATTERN]`.
pub fn e2e(args: &[String]) -> TaskResult {
    let (files, name) = parse_args(args)?;
    let tools = Tools::new()?;
    build_web(&tools)?;
    let cli = docs::build_cli(&tools)?;
    let browser = tools.browser()?;
    tools.npm_packages()?;
    type_check_www()?;
    let files = if files.is_empty() {
        all_test_files()?
    } else {
        files
    };
    run_on_dist(&browser, &cli, &files, name.as_deref())
}

/// Assembles and checks `dist/`, serves it, runs `files` against it and
/// fails unless node's summary says every test passed.
pub fn run_on_dist(
    browser: &Browser,
    cli: &Path,
    files: &[PathBuf],
    name: Option<&str>,
) -> TaskResult {
    let dist_dir = dist::assemble()?;
    dist::check(&dist_dir)?;
    let python = dist::PythonServer::start(&dist_dir)?;
    let output = run_node_tests(
        browser,
        &python.url,
        &[("FORCETRACK_CLI", cli.into())],
        files,
        name,
    )?;
    drop(python);
    let summary = TapSummary::parse(&output)?;
    summary.require_all_passed()
}

/// `e2e/tests/*.test.mjs`, sorted.
pub fn all_test_files() -> TaskResult<Vec<PathBuf>> {
    let dir = repo_root().join("e2e").join(TESTS_DIR);
    let mut files = Vec::new();
    for entry in std::fs::read_dir(&dir).map_err(|e| format!("{}: {e}", dir.display()))? {
        let path = entry.map_err(|e| e.to_string())?.path();
        if path
            .file_name()
            .and_then(|name| name.to_str())
            .is_some_and(|name| name.ends_with(".test.mjs"))
        {
            files.push(path);
        }
    }
    files.sort();
    if files.is_empty() {
        return Err(format!("no *.test.mjs in {}", dir.display()));
    }
    Ok(files)
}

/// `tsc --noEmit` over `www/*.js` (`// @ts-check`) and the `.d.ts` that
/// wasm-bindgen generated (so after [`build_web`]), with the TypeScript
/// pinned in `e2e/package-lock.json`.
pub fn type_check_www() -> TaskResult {
    let root = repo_root();
    for project in TSCONFIGS {
        let mut tsc = Command::new("node");
        tsc.current_dir(&root)
            .arg(root.join("e2e/node_modules/typescript/bin/tsc"))
            .args(["-p", project]);
        step(
            &format!("type-check of www/*.js ({project}: tsc --noEmit against www/pkg/forcetrack_web.d.ts)"),
            tsc,
        )?;
    }
    Ok(())
}

/// Files given on the command line (relative to the repository root or
/// absolute) and the `--name` pattern.
fn parse_args(args: &[String]) -> TaskResult<(Vec<PathBuf>, Option<String>)> {
    let root = repo_root();
    let mut files = Vec::new();
    let mut name = None;
    let mut rest = args.iter();
    while let Some(arg) = rest.next() {
        if arg == "--name" {
            let pattern = rest
                .next()
                .ok_or("e2e: --name needs a pattern (a test name or a regular expression)")?;
            name = Some(pattern.clone());
        } else if let Some(pattern) = arg.strip_prefix("--name=") {
            name = Some(pattern.to_owned());
        } else if arg.starts_with('-') {
            return Err(format!(
                "e2e: unknown option `{arg}` (allowed: FILE…, --name PATTERN)"
            ));
        } else {
            let path = root.join(arg);
            if !path.is_file() {
                return Err(format!(
                    "e2e: no test file {arg} (give e.g. e2e/tests/pins.test.mjs)"
                ));
            }
            files.push(path);
        }
    }
    Ok((files, name))
}

/// Runs `node --test` on `files` against the page at `url`, one file at a
/// time, with the TAP reporter. Streams its output and returns it.
fn run_node_tests(
    browser: &Browser,
    url: &str,
    env: &[(&str, OsString)],
    files: &[PathBuf],
    name: Option<&str>,
) -> TaskResult<String> {
    println!(
        "\n==> node --test ({} file{}) against {url}",
        files.len(),
        if files.len() == 1 { "" } else { "s" }
    );
    let mut node = node_for_page(browser, url, env);
    node.args([
        "--test",
        "--test-concurrency=1",
        "--test-reporter=tap",
        &format!("--test-timeout={TEST_TIMEOUT_MS}"),
    ])
    .args(name.map(|pattern| format!("--test-name-pattern={pattern}")))
    .args(files);
    let (output, status) = run_streamed(node, "node --test")?;
    // A failing test makes node exit non-zero; the summary says how many.
    if !status.success() && TapSummary::parse(&output).is_err() {
        return Err(format!(
            "`node --test` failed ({status}) and printed no summary"
        ));
    }
    Ok(output)
}

/// The counts of the summary node's TAP reporter closes with.
#[derive(Debug, PartialEq, Eq)]
pub struct TapSummary {
    pub pass: u32,
    pub fail: u32,
    pub cancelled: u32,
}

impl TapSummary {
    /// Reads the last `# pass N`, `# fail N` and `# cancelled N` lines
    /// (top-level: no indentation, as node prints the run's summary).
    pub fn parse(output: &str) -> TaskResult<Self> {
        let count = |key: &str| {
            output
                .lines()
                .rev()
                .find_map(|line| line.strip_prefix(&format!("# {key} ")))
                .and_then(|n| n.trim().parse::<u32>().ok())
        };
        match (count("pass"), count("fail")) {
            (Some(pass), Some(fail)) => Ok(Self {
                pass,
                fail,
                cancelled: count("cancelled").unwrap_or(0),
            }),
            _ => Err("the end-to-end tests printed no `# pass N` and `# fail N` summary".into()),
        }
    }

    /// Fails on any failed or cancelled test, or when none passed.
    pub fn require_all_passed(&self) -> TaskResult {
        let Self {
            pass,
            fail,
            cancelled,
        } = self;
        if *fail > 0 || *cancelled > 0 || *pass == 0 {
            Err(format!(
                "end-to-end tests: {pass} passed, {fail} failed, {cancelled} cancelled"
            ))
        } else {
            println!("    end-to-end tests: {pass} passed, 0 failed");
            Ok(())
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_summary_is_read_from_the_last_top_level_counts() {
        let output = "TAP version 13\n# Subtest: a\nok 1 - a\n# tests 66\n# suites 0\n# pass 65\n# fail 1\n# cancelled 0\n";
        let summary = TapSummary::parse(output).unwrap();
        assert_eq!(
            summary,
            TapSummary {
                pass: 65,
                fail: 1,
                cancelled: 0
            }
        );
        assert!(summary.require_all_passed().is_err());
        let passed = TapSummary::parse("# pass 66\n# fail 0\n").unwrap();
        assert!(passed.require_all_passed().is_ok());
        assert!(TapSummary::parse("# pass 0\n# fail 0\n")
            .unwrap()
            .require_all_passed()
            .is_err());
        assert!(TapSummary::parse("# pass 3\n# fail 0\n# cancelled 1\n")
            .unwrap()
            .require_all_passed()
            .is_err());
        // A test's own indented output is not the summary.
        assert!(TapSummary::parse("    # pass 3\n    # fail 0\n").is_err());
        assert!(TapSummary::parse("").is_err());
    }
}
