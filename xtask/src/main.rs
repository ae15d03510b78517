//! Workspace tasks, run as `cargo xtask <task>` (an alias in `.cargo/config.toml`).
//!
//! - `serve [--port N]`: build the web demo and serve `www/` on 127.0.0.1.
//! - `test`: everything CI runs (`.ci/run` calls this), failing at the first error.
//! - `e2e [FILE…] [--name PATTERN]`: build, serve `dist/` and run the page's
//!   end-to-end tests (`e2e/tests/`, on `node:test`; `e2e.rs`).
//! - `bench-page [--rounds N]`: the browser benchmarks of the demo page
//!   (input→frame, memory, load) at issue 9's two sizes, round after round,
//!   minima of medians (`bench_page.rs`); then the gain map once
//!   (request→coarse/final map, input→frame while mapping).
//! - `build-web`: only build `www/pkg` (wasm + JS glue).
//! - `dist`: `dist/`, the page as any static server hosts it (`dist.rs`).
//! - `docs`: regenerate `docs/cli.md` and `docs/parameters.md` from the
//!   CLI (`docs.rs`); `test` fails when they are stale.
//! - `bench-core [--rounds N]`: scipy and forcetrack interleaved, minima of
//!   medians (`bench_core.rs`).
//! - `bench-sweep [--rounds N]`: `forcetrack sweep` on 1 and 2 threads beside
//!   one run (`bench_sweep.rs`).
//!
//! One small dependency (`serde_json`, for `cargo metadata` and
//! `e2e/package-lock.json`; the static server is std only, `server.rs` says
//! why), so the task runner builds in seconds before anything else does. Every tool it needs and finds missing
//! (wasm target, wasm-bindgen-cli, Chromium, npm packages) it installs, and it
//! skips what is already there. Build outputs are looked for in cargo's own
//! target directory (`cargo metadata`), so `CARGO_TARGET_DIR` is honoured.

mod bench_core;
mod bench_doc;
mod bench_page;
mod bench_sweep;
mod dist;
mod docs;
mod e2e;
mod server;
mod tools;

use std::env;
use std::ffi::OsString;
use std::io::{BufRead, BufReader};
use std::net::SocketAddr;
use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode, Stdio};

use tools::Tools;

/// A task failure: one line saying which step failed and why.
pub type TaskResult<T = ()> = Result<T, String>;

/// Release wasm above this size, or above the gzipped budget once gzipped,
/// fails `cargo xtask test`: what a user feels is the first plot, so the
/// bytes have room, but a bound still catches a crate pulled in by mistake.
const WASM_SIZE_BUDGET_BYTES: u64 = 600 * 1024;
const WASM_GZIP_BUDGET_BYTES: u64 = 200 * 1024;

/// Where the wasm-bindgen output lands; `www/` is what the server serves.
const WEB_OUT_DIR: &str = "www/pkg";
const WASM_TARGET: &str = "wasm32-unknown-unknown";

const USAGE: &str = "\
usage: cargo xtask <task>

tasks:
  serve [--port N]   build the web demo and serve www/ on http://127.0.0.1:N (default 8000)
  test               run everything CI runs: fmt, clippy, tests, docs, wasm build,
                     generated docs current, wasm-bindgen tests in headless Chromium,
                     type-check of www/*.js, end-to-end tests against dist/
                     (python3 -m http.server), monkey, links
  e2e [FILE…] [--name PATTERN]
                     build, type-check www/*.js, serve dist/ and run the end-to-end
                     tests (e2e/tests/*.test.mjs, or the FILEs given) with node --test,
                     one file at a time; --name: only the tests whose name matches
  bench-page [--rounds N]
                     build, serve on a free port and run the browser benchmarks:
                     the page at 1366x768@1 and 1920x1080@2 in turn, N rounds
                     (default 5; minima of medians, spreads, rounds that met each
                     of issue 9's targets), then the gain map once
  build-web          build www/pkg (release wasm + wasm-bindgen JS glue)
  dist               build dist/: the page, its modules, the release wasm and its glue,
                     for any static web server (GitHub Pages, a course page)
  docs [--check]     regenerate docs/cli.md (the CLI's help) and docs/parameters.md
                     (its parameter table), or only check them; `test` fails when stale
  bench-core [--rounds N]
                     scipy, native forcetrack and the page's wasm (headless Chromium)
                     on trial B, interleaved N rounds (default 5): minima of medians,
                     ratios, overhead
  bench-sweep [--rounds N]
                     forcetrack sweep of K × B_t (64 × 64) on 1 and 2 threads and
                     4,096 cells at trial B beside one run, interleaved N rounds
";

fn main() -> ExitCode {
    tools::put_cargo_bin_on_path();
    let args: Vec<String> = env::args().skip(1).collect();
    let result = match args.first().map(String::as_str) {
        Some("serve") => parse_port(&args[1..]).and_then(serve),
        Some("test") => test_all(),
        Some("bench-page") => {
            bench_core::parse_rounds(&args[1..], "bench-page").and_then(bench_page::bench_page)
        }
        Some("bench-core") => {
            bench_core::parse_rounds(&args[1..], "bench-core").and_then(bench_core::bench_core)
        }
        Some("bench-sweep") => {
            bench_core::parse_rounds(&args[1..], "bench-sweep").and_then(bench_sweep::bench_sweep)
        }
        Some("build-web") => Tools::new().and_then(|tools| build_web(&tools).map(drop)),
        Some("e2e") => e2e::e2e(&args[1..]),
        Some("dist") => no_arguments(&args[1..], "dist").and_then(|()| dist::dist()),
        Some("docs") => docs::docs(&args[1..]),
        Some("help" | "--help" | "-h") | None => {
            print!("{USAGE}");
            return ExitCode::SUCCESS;
        }
        Some(other) => Err(format!("unknown task `{other}`\n\n{USAGE}")),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("\nxtask: error: {message}");
            ExitCode::FAILURE
        }
    }
}

/// The repository root (the parent of this crate's directory).
pub fn repo_root() -> PathBuf {
    let manifest_dir = Path::new(env!("CARGO_MANIFEST_DIR"));
    manifest_dir.parent().unwrap_or(manifest_dir).to_path_buf()
}

/// The value of the one option `flag` a task takes (`--flag N` or
/// `--flag=N`; the last one wins), or `None`; any other argument is refused.
pub(crate) fn option_value<'a>(
    args: &'a [String],
    flag: &str,
    task: &str,
) -> TaskResult<Option<&'a str>> {
    let mut found = None;
    let mut rest = args.iter();
    while let Some(arg) = rest.next() {
        found = Some(
            match arg.strip_prefix(flag).and_then(|v| v.strip_prefix('=')) {
                Some(value) => value,
                None if arg == flag => rest
                    .next()
                    .ok_or_else(|| format!("`{flag}` needs a number"))?,
                None => return Err(format!("unknown argument `{arg}` for `{task}`")),
            },
        );
    }
    Ok(found)
}

fn no_arguments(args: &[String], task: &str) -> TaskResult {
    match args.first() {
        Some(arg) => Err(format!("unknown argument `{arg}` for `{task}`")),
        None => Ok(()),
    }
}

fn parse_port(args: &[String]) -> TaskResult<u16> {
    match option_value(args, "--port", "serve")? {
        None => Ok(8000),
        Some(value) => value
            .parse()
            .map_err(|_| format!("`--port {value}`: not a port number (0-65535)")),
    }
}

fn serve(port: u16) -> TaskResult {
    let tools = Tools::new()?;
    build_web(&tools)?;
    let www = repo_root().join("www");
    let server = server::bind(port)?;
    let addr = server::local_addr(&server)?;
    println!(
        "\nServing {} at http://{addr}/  (Ctrl-C to stop)",
        www.display()
    );
    server::serve_forever(server, www);
    Ok(())
}

/// Everything CI runs, in order, stopping at the first failure.
fn test_all() -> TaskResult {
    let tools = Tools::new()?;
    let cargo = tools.cargo();

    step(
        "format",
        cargo_cmd(&cargo, &["fmt", "--all", "--", "--check"]),
    )?;
    step(
        "clippy (native, all targets)",
        cargo_cmd(
            &cargo,
            &[
                "clippy",
                "--workspace",
                "--all-targets",
                "--",
                "-D",
                "warnings",
            ],
        ),
    )?;
    // Before the first wasm32 compilation (see `Tools::wasm_target`).
    tools.wasm_target()?;
    step(
        "clippy (forcetrack-web on wasm32)",
        cargo_cmd(
            &cargo,
            &[
                "clippy",
                "--target",
                WASM_TARGET,
                "-p",
                "forcetrack-web",
                "--all-targets",
                "--",
                "-D",
                "warnings",
            ],
        ),
    )?;
    step(
        "native tests",
        cargo_cmd(
            &cargo,
            &["test", "--workspace", "--exclude", "forcetrack-tests"],
        ),
    )?;
    // Uncaptured: the reference test prints each column's worst deviation
    // and every property how many cases it really checked.
    step(
        "tests of the core (printing what they checked)",
        cargo_cmd(
            &cargo,
            &["test", "-p", "forcetrack-tests", "--", "--nocapture"],
        ),
    )?;
    // The native tests above built the CLI (debug profile): the generated
    // pages must be what it prints, and the e2e test runs the page's "Run
    // this in the CLI" command with it.
    let cli = tools.target_dir().join("debug").join("forcetrack");
    docs::check(&cli)?;
    let mut doc = cargo_cmd(
        &cargo,
        &[
            "doc",
            "--no-deps",
            "-p",
            "forcetrack-core",
            "-p",
            "forcetrack-plot",
            "-p",
            "forcetrack-web",
        ],
    );
    doc.env("RUSTDOCFLAGS", "-Dwarnings");
    step(
        "docs of forcetrack-core, forcetrack-plot and forcetrack-web (warnings are errors)",
        doc,
    )?;

    let (wasm_bytes, gzipped) = build_web(&tools)?;
    if wasm_bytes > WASM_SIZE_BUDGET_BYTES || gzipped > WASM_GZIP_BUDGET_BYTES {
        return Err(format!(
            "release wasm is {} KB ({} KB gzipped), over the {} KB ({} KB gzipped) budget",
            wasm_bytes / 1024,
            gzipped / 1024,
            WASM_SIZE_BUDGET_BYTES / 1024,
            WASM_GZIP_BUDGET_BYTES / 1024
        ));
    }

    // The page's JavaScript against the glue's types, as just generated.
    tools.npm_packages()?;
    e2e::type_check_www()?;

    let browser = tools.browser()?;
    let mut wasm_tests = cargo_cmd(
        &cargo,
        &["test", "--target", WASM_TARGET, "-p", "forcetrack-web"],
    );
    wasm_tests.env("CHROMEDRIVER", &browser.chromedriver).env(
        "CARGO_TARGET_WASM32_UNKNOWN_UNKNOWN_RUNNER",
        "wasm-bindgen-test-runner",
    );
    step("wasm-bindgen tests in headless Chromium", wasm_tests)?;

    // The end-to-end tests run against dist/, the copy a lecturer hosts,
    // served by a server that knows nothing of the project; the monkey and
    // the link storm below run against www/ as `cargo xtask serve` serves it.
    e2e::run_on_dist(&browser, &cli, &e2e::all_test_files()?, None)?;
    // 10,000 seeded random actions (sliders, random text in boxes, selects,
    // presets, pins, map clicks, the map's axes, ranges, metric and colour
    // scale, the cursor, resizes, hostile URLs).
    let monkey = run_page_script(&browser, "monkey.mjs")?;
    require_all_passed(&monkey, "monkey test")?;
    // The page's tick and scale routines over seeded degenerate ranges, and
    // the map painted with constant, failed and infinite cells.
    let ticks = run_page_script(&browser, "ticks.mjs")?;
    require_all_passed(&ticks, "tick and scale test")?;
    // 1,000 seeded hostile or random links (970 applied in the page, 30 loaded).
    let storm = run_page_script(&browser, "url-storm.mjs")?;
    require_all_passed(&storm, "hostile-link test")?;
    println!("\nAll checks passed (wasm {} KB).", wasm_bytes / 1024);
    Ok(())
}

/// Fails unless a page script's last non-empty line is `N passed, 0 failed`.
fn require_all_passed(output: &str, what: &str) -> TaskResult {
    let last = output
        .lines()
        .rev()
        .find(|line| !line.trim().is_empty())
        .unwrap_or("");
    if is_all_passed_line(last) {
        Ok(())
    } else {
        Err(format!(
            "{what}: expected a last line `N passed, 0 failed`, got `{last}`"
        ))
    }
}

/// `N passed, 0 failed` with N ≥ 1: the closing line the e2e script prints.
fn is_all_passed_line(line: &str) -> bool {
    line.trim()
        .strip_suffix(" passed, 0 failed")
        .and_then(|count| count.parse::<u32>().ok())
        .is_some_and(|count| count > 0)
}

/// Builds the release wasm and runs wasm-bindgen into `www/pkg`; returns the
/// size in bytes of the wasm the page loads, and gzipped.
pub(crate) fn build_web(tools: &Tools) -> TaskResult<(u64, u64)> {
    tools.wasm_target()?;
    let wasm_bindgen = tools.wasm_bindgen_cli()?;
    step(
        "release wasm build of forcetrack-web",
        cargo_cmd(
            &tools.cargo(),
            &[
                "build",
                "--release",
                "--target",
                WASM_TARGET,
                "-p",
                "forcetrack-web",
            ],
        ),
    )?;
    let root = repo_root();
    let wasm_in = tools
        .target_dir()
        .join(WASM_TARGET)
        .join("release/forcetrack_web.wasm");
    let mut bindgen = Command::new(wasm_bindgen);
    // The name section (function names for stack traces, ~78 KB of 411 KB
    // measured) is debug information a visitor need not download: a panic
    // still reports its message (the panic hook), only a console stack
    // shows `wasm-function[N]` instead of names. wasm-opt drops it too.
    bindgen
        .current_dir(&root)
        .args([
            "--target",
            "web",
            "--remove-name-section",
            "--out-dir",
            WEB_OUT_DIR,
        ])
        .arg(&wasm_in);
    step("wasm-bindgen --target web", bindgen)?;
    let wasm_out = root.join(WEB_OUT_DIR).join("forcetrack_web_bg.wasm");
    let bytes = std::fs::metadata(&wasm_out)
        .map_err(|e| format!("{}: {e}", wasm_out.display()))?
        .len();
    let gzipped = gzipped_bytes(&wasm_out)?;
    println!(
        "    {}: {} KB, {} KB gzipped",
        wasm_out.display(),
        bytes / 1024,
        gzipped / 1024
    );
    Ok((bytes, gzipped))
}

/// The size of `path` gzipped at level 9 (Debian's `gzip`, as a server would send it).
fn gzipped_bytes(path: &Path) -> TaskResult<u64> {
    let output = Command::new("gzip")
        .args(["-9", "-c"])
        .arg(path)
        .stderr(Stdio::inherit())
        .output()
        .map_err(|e| format!("gzip {}: {e}", path.display()))?;
    if !output.status.success() {
        return Err(format!("gzip {} failed", path.display()));
    }
    Ok(output.stdout.len() as u64)
}

/// Serves `www/` on a free port in this process and runs `e2e/<script>` with
/// node against it. Streams the script's output and returns it.
pub(crate) fn run_page_script(browser: &tools::Browser, script: &str) -> TaskResult<String> {
    run_page_script_with(browser, script, &[])
}

/// [`run_page_script`] with more environment for the script (the CLI's
/// path, for the check that the page's CSV is the CLI's).
pub(crate) fn run_page_script_with(
    browser: &tools::Browser,
    script: &str,
    env: &[(&str, OsString)],
) -> TaskResult<String> {
    let server = server::bind(0)?;
    let addr: SocketAddr = server::local_addr(&server)?;
    let www = repo_root().join("www");
    std::thread::spawn(move || server::serve_forever(server, www));
    run_page_script_at(browser, script, &format!("http://{addr}/"), env)
}

/// Runs `e2e/<script>` with node against the page served at `url`. Streams
/// the script's output and returns it.
pub(crate) fn run_page_script_at(
    browser: &tools::Browser,
    script: &str,
    url: &str,
    env: &[(&str, OsString)],
) -> TaskResult<String> {
    let root = repo_root();
    println!("\n==> e2e/{script} against {url}");
    let mut node = node_for_page(browser, url, env);
    node.arg(root.join("e2e").join(script));
    let (output, status) = run_streamed(node, &format!("node e2e/{script}"))?;
    if !status.success() {
        return Err(format!("e2e/{script} failed ({status})"));
    }
    Ok(output)
}

/// `node` run in `e2e/` with what every page script reads: the page's URL,
/// Chromium, the wasm, the artifacts folder, then `env`; stdout piped.
pub(crate) fn node_for_page(
    browser: &tools::Browser,
    url: &str,
    env: &[(&str, OsString)],
) -> Command {
    let root = repo_root();
    let mut node = Command::new("node");
    node.current_dir(root.join("e2e"))
        .env("FORCETRACK_URL", url)
        .env("CHROMIUM_PATH", &browser.chromium)
        .env(
            "FORCETRACK_WASM",
            root.join(WEB_OUT_DIR).join("forcetrack_web_bg.wasm"),
        )
        .env("FORCETRACK_ARTIFACTS", root.join("e2e-artifacts"))
        .envs(env.iter().map(|(key, value)| (*key, value)))
        .stdout(Stdio::piped());
    node
}

/// Starts `command` (`what` names it in an error), echoes its stdout line by
/// line while collecting it, and waits: the output and the exit status.
pub(crate) fn run_streamed(
    mut command: Command,
    what: &str,
) -> TaskResult<(String, std::process::ExitStatus)> {
    let mut child = command
        .spawn()
        .map_err(|e| format!("could not start `{what}`: {e}"))?;
    let mut output = String::new();
    if let Some(stdout) = child.stdout.take() {
        for line in BufReader::new(stdout).lines() {
            let line = line.map_err(|e| e.to_string())?;
            println!("{line}");
            output.push_str(&line);
            output.push('\n');
        }
    }
    let status = child.wait().map_err(|e| e.to_string())?;
    Ok((output, status))
}

pub(crate) fn cargo_cmd(cargo: &Path, args: &[&str]) -> Command {
    let mut command = Command::new(cargo);
    command.current_dir(repo_root()).args(args);
    command
}

/// Runs one named step with inherited output; a failure names the step and
/// the exact command so it can be rerun by hand.
pub fn step(name: &str, mut command: Command) -> TaskResult {
    let shown = show_command(&command);
    println!("\n==> {name}\n    $ {shown}");
    let status = command
        .status()
        .map_err(|e| format!("{name}: could not start `{shown}`: {e}"))?;
    if status.success() {
        Ok(())
    } else {
        Err(format!("{name} failed ({status}): `{shown}`"))
    }
}

fn show_command(command: &Command) -> String {
    let envs = command
        .get_envs()
        .filter_map(|(key, value)| Some(format!("{}={}", key.to_str()?, value?.to_str()?)));
    let program = std::iter::once(command.get_program().to_string_lossy().into_owned());
    let args = command
        .get_args()
        .map(|arg| arg.to_string_lossy().into_owned());
    envs.chain(program)
        .chain(args)
        .collect::<Vec<_>>()
        .join(" ")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn port_defaults_to_8000_and_accepts_both_spellings() {
        assert_eq!(parse_port(&[]), Ok(8000));
        assert_eq!(parse_port(&["--port".into(), "9001".into()]), Ok(9001));
        assert_eq!(parse_port(&["--port=0".into()]), Ok(0));
        assert!(parse_port(&["--port".into(), "99999".into()]).is_err());
        assert!(parse_port(&["--bogus".into()]).is_err());
    }

    #[test]
    fn summary_line_needs_zero_failures_and_some_passes() {
        assert!(is_all_passed_line("7 passed, 0 failed"));
        assert!(!is_all_passed_line("6 passed, 1 failed"));
        assert!(!is_all_passed_line("0 passed, 0 failed"));
        assert!(!is_all_passed_line(""));
    }
}
