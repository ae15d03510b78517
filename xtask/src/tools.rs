//! Finding, and when missing installing, the external tools the tasks need.
//! Each check is cheap and idempotent: present tools are left alone.

use std::env;
use std::ffi::OsStr;
use std::fs;
use std::path::{Path, PathBuf};
use std::process::Command;

use crate::{repo_root, step, TaskResult, WASM_TARGET};

/// The cargo that runs us (so the pinned toolchain is used), and helpers.
#[derive(Debug)]
pub struct Tools {
    cargo: PathBuf,
}

/// Paths of the browser and its WebDriver.
#[derive(Debug)]
pub struct Browser {
    pub chromium: PathBuf,
    pub chromedriver: PathBuf,
}

impl Tools {
    pub fn new() -> TaskResult<Self> {
        let cargo = env::var_os("CARGO").map_or_else(|| PathBuf::from("cargo"), PathBuf::from);
        Ok(Self { cargo })
    }

    pub fn cargo(&self) -> PathBuf {
        self.cargo.clone()
    }

    /// `rustup target add wasm32-unknown-unknown` unless already installed.
    pub fn wasm_target(&self) -> TaskResult {
        let installed = capture(Command::new("rustup").args(["target", "list", "--installed"]))
            .map_err(|e| format!("rustup is needed to add the {WASM_TARGET} target: {e}"))?;
        if installed.lines().any(|line| line.trim() == WASM_TARGET) {
            return Ok(());
        }
        let mut add = Command::new("rustup");
        add.current_dir(repo_root())
            .args(["target", "add", WASM_TARGET]);
        step("install the wasm32 target", add)
    }

    /// wasm-bindgen-cli at exactly the wasm-bindgen version in Cargo.lock (the
    /// CLI refuses to process output of any other version). Returns the path
    /// of `wasm-bindgen`.
    pub fn wasm_bindgen_cli(&self) -> TaskResult<PathBuf> {
        let lock_path = repo_root().join("Cargo.lock");
        if !lock_path.exists() {
            let mut generate = Command::new(&self.cargo);
            generate.current_dir(repo_root()).arg("generate-lockfile");
            step("create Cargo.lock", generate)?;
        }
        let lock =
            fs::read_to_string(&lock_path).map_err(|e| format!("{}: {e}", lock_path.display()))?;
        let wanted = locked_version(&lock, "wasm-bindgen")
            .ok_or("Cargo.lock has no `wasm-bindgen` package (is forcetrack-web a member?)")?;

        let installed = find_on_path("wasm-bindgen")
            .and_then(|path| capture(Command::new(&path).arg("--version")).ok())
            .and_then(|out| out.split_whitespace().nth(1).map(str::to_owned));
        let has_runner = find_on_path("wasm-bindgen-test-runner").is_some();
        if installed.as_deref() != Some(wanted.as_str()) || !has_runner {
            if let Some(other) = &installed {
                println!("    wasm-bindgen {other} is installed; Cargo.lock wants {wanted}");
            }
            // Not `--locked`: the CLI's own lockfile pins crates the registry
            // here lacks (see /work/shared/TOOLCHAIN.md).
            let mut install = Command::new(&self.cargo);
            install.args([
                "install",
                "wasm-bindgen-cli",
                "--version",
                &wanted,
                "--force",
            ]);
            step(&format!("install wasm-bindgen-cli {wanted}"), install)?;
        }
        find_on_path("wasm-bindgen").ok_or_else(|| {
            "wasm-bindgen was installed but is not on PATH (add ~/.cargo/bin)".into()
        })
    }

    /// Debian's `chromium` and `chromedriver`, installed with apt when missing.
    pub fn browser(&self) -> TaskResult<Browser> {
        if find_on_path("chromium").is_none() || find_on_path("chromedriver").is_none() {
            apt_install(&["chromium", "chromium-driver"])?;
        }
        let chromium = find_on_path("chromium").ok_or("`chromium` is not on PATH after apt-get")?;
        let chromedriver =
            find_on_path("chromedriver").ok_or("`chromedriver` is not on PATH after apt-get")?;
        Ok(Browser {
            chromium,
            chromedriver,
        })
    }

    /// `npm ci` in `e2e/` unless the pinned playwright-core is already there.
    pub fn npm_packages(&self) -> TaskResult {
        if find_on_path("node").is_none() || find_on_path("npm").is_none() {
            apt_install(&["nodejs", "npm"])?;
        }
        let e2e = repo_root().join("e2e");
        let manifest = e2e.join("package.json");
        let manifest_text =
            fs::read_to_string(&manifest).map_err(|e| format!("{}: {e}", manifest.display()))?;
        let wanted = json_string_field(&manifest_text, "playwright-core");
        let installed = fs::read_to_string(e2e.join("node_modules/playwright-core/package.json"))
            .ok()
            .and_then(|text| json_string_field(&text, "version"));
        if installed.is_some() && installed == wanted {
            return Ok(());
        }
        let mut ci = Command::new("npm");
        ci.current_dir(&e2e).args(["ci", "--no-audit", "--no-fund"]);
        step("npm ci in e2e/", ci)
    }
}

/// `apt-get update && apt-get install -y <packages>`, through sudo when not root.
fn apt_install(packages: &[&str]) -> TaskResult {
    let is_root = capture(Command::new("id").arg("-u")).is_ok_and(|uid| uid.trim() == "0");
    let apt = |args: &[&str]| {
        let mut command = if is_root {
            Command::new("apt-get")
        } else {
            let mut sudo = Command::new("sudo");
            sudo.arg("apt-get");
            sudo
        };
        command.args(args).env("DEBIAN_FRONTEND", "noninteractive");
        command
    };
    step("apt-get update", apt(&["update"]))?;
    let mut install_args = vec!["install", "-y"];
    install_args.extend_from_slice(packages);
    step(
        &format!("apt-get install {}", packages.join(" ")),
        apt(&install_args),
    )
}

/// The version of `package` in a Cargo.lock (the first one, if several).
pub fn locked_version(lock: &str, package: &str) -> Option<String> {
    let wanted_name = format!("name = \"{package}\"");
    let mut lines = lock.lines().map(str::trim);
    while let Some(line) = lines.next() {
        if line == wanted_name {
            let version = lines
                .next()?
                .strip_prefix("version = \"")?
                .strip_suffix('"')?;
            return Some(version.to_owned());
        }
    }
    None
}

/// The string value of the first `"key": "value"` in a JSON text. Enough for
/// package.json files; avoids a JSON dependency in the task runner.
fn json_string_field(json: &str, key: &str) -> Option<String> {
    let quoted_key = format!("\"{key}\"");
    let after_key = &json[json.find(&quoted_key)? + quoted_key.len()..];
    let after_colon = after_key.trim_start().strip_prefix(':')?.trim_start();
    let value = after_colon.strip_prefix('"')?;
    Some(value[..value.find('"')?].to_owned())
}

/// Puts cargo's install directory (`$CARGO_HOME/bin`, else `~/.cargo/bin`)
/// on this process's PATH if it is missing, so that a freshly installed
/// `wasm-bindgen` and `wasm-bindgen-test-runner` are found by us and by the
/// commands we start, whatever the caller's PATH.
pub fn put_cargo_bin_on_path() {
    let cargo_home = env::var_os("CARGO_HOME")
        .map(PathBuf::from)
        .or_else(|| env::var_os("HOME").map(|home| PathBuf::from(home).join(".cargo")));
    let Some(bin) = cargo_home.map(|home| home.join("bin")) else {
        return;
    };
    let mut paths: Vec<PathBuf> = env::var_os("PATH")
        .map(|p| env::split_paths(&p).collect())
        .unwrap_or_default();
    if paths.contains(&bin) {
        return;
    }
    paths.push(bin);
    if let Ok(joined) = env::join_paths(paths) {
        env::set_var("PATH", joined);
    }
}

/// Like `command -v`: the first executable file called `name` on PATH.
pub fn find_on_path(name: impl AsRef<OsStr>) -> Option<PathBuf> {
    let paths = env::var_os("PATH")?;
    env::split_paths(&paths)
        .map(|dir| dir.join(name.as_ref()))
        .find(|candidate| is_executable(candidate))
}

fn is_executable(path: &Path) -> bool {
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        fs::metadata(path)
            .is_ok_and(|meta| meta.is_file() && meta.permissions().mode() & 0o111 != 0)
    }
    #[cfg(not(unix))]
    {
        path.is_file()
    }
}

/// Runs a command and returns its stdout when it succeeds.
fn capture(command: &mut Command) -> Result<String, String> {
    let output = command.output().map_err(|e| e.to_string())?;
    if !output.status.success() {
        return Err(format!("exited with {}", output.status));
    }
    String::from_utf8(output.stdout).map_err(|e| e.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_the_wasm_bindgen_version_not_a_similarly_named_crate() {
        let lock = r#"
[[package]]
name = "wasm-bindgen-backend"
version = "0.2.99"

[[package]]
name = "wasm-bindgen"
version = "0.2.130"
source = "registry+https://github.com/rust-lang/crates.io-index"
"#;
        assert_eq!(
            locked_version(lock, "wasm-bindgen").as_deref(),
            Some("0.2.130")
        );
        assert_eq!(locked_version(lock, "js-sys"), None);
    }

    #[test]
    fn reads_pinned_npm_versions() {
        let manifest = r#"{ "dependencies": { "playwright-core" : "1.66.0" } }"#;
        assert_eq!(
            json_string_field(manifest, "playwright-core").as_deref(),
            Some("1.66.0")
        );
        assert_eq!(json_string_field(manifest, "left-pad"), None);
    }
}
