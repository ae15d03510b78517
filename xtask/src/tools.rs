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
    target_dir: PathBuf,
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
        let target_dir = target_directory(&cargo)?;
        Ok(Self { cargo, target_dir })
    }

    pub fn cargo(&self) -> PathBuf {
        self.cargo.clone()
    }

    /// Cargo's target directory for this workspace, as cargo itself resolves
    /// it (`CARGO_TARGET_DIR`, `build.target-dir` in a config file, else
    /// `<workspace>/target`): where to look for build outputs.
    pub fn target_dir(&self) -> &Path {
        &self.target_dir
    }

    /// Makes sure the wasm32 standard library is installed, with `rustup
    /// target add` when it is not. Every task calls this before its first
    /// wasm32 compilation: `rust-toolchain.toml` lists the target, but rustup
    /// (1.29) adds a listed target to an already-installed toolchain only
    /// when it may auto-install; with `RUSTUP_AUTO_INSTALL=0` (set on the dev
    /// machine) it does not, and the build fails with E0463 "can't find crate
    /// for `core`". A toolchain not managed by rustup never gets it.
    pub fn wasm_target(&self) -> TaskResult {
        if wasm_std_installed() {
            return Ok(());
        }
        // Same directory and environment as our cargo (rustup's proxies pass
        // RUSTUP_TOOLCHAIN down), so the target goes to the toolchain in use.
        let mut add = Command::new("rustup");
        add.current_dir(repo_root())
            .args(["target", "add", WASM_TARGET]);
        step(&format!("install the {WASM_TARGET} target"), add).map_err(|e| {
            format!("{e}\n    (without rustup, install the {WASM_TARGET} standard library for this rustc by hand)")
        })?;
        if wasm_std_installed() {
            Ok(())
        } else {
            Err(format!(
                "`rustup target add {WASM_TARGET}` succeeded but rustc still has no {WASM_TARGET} `core`"
            ))
        }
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
        let wanted = match locked_versions(&lock, "wasm-bindgen").as_slice() {
            [one] => one.clone(),
            [] => {
                return Err(
                    "Cargo.lock has no `wasm-bindgen` package (is forcetrack-web a member?)".into(),
                )
            }
            several => {
                return Err(format!(
                    "Cargo.lock has several wasm-bindgen versions ({}); wasm-bindgen-cli can match only one",
                    several.join(", ")
                ))
            }
        };

        let installed = find_on_path("wasm-bindgen")
            .and_then(|path| capture(Command::new(&path).arg("--version")).ok())
            .and_then(|out| out.split_whitespace().nth(1).map(str::to_owned));
        let has_runner = find_on_path("wasm-bindgen-test-runner").is_some();
        if installed.as_deref() != Some(wanted.as_str()) || !has_runner {
            if let Some(other) = &installed {
                println!("    wasm-bindgen {other} is installed; Cargo.lock wants {wanted}");
            }
            self.install_wasm_bindgen_cli(&wanted)?;
        }
        find_on_path("wasm-bindgen").ok_or_else(|| {
            "wasm-bindgen was installed but is not on PATH (add ~/.cargo/bin)".into()
        })
    }

    /// `cargo install wasm-bindgen-cli --version <version>`, and when that
    /// fails, the same crate installed from a copy of its source without its
    /// packaged Cargo.lock, so that its dependencies resolve afresh against
    /// the registry in use.
    ///
    /// Why the second way: cargo 1.95 resolved `cargo install` (without
    /// `--locked`) against the Cargo.lock inside wasm-bindgen-cli 0.2.130's
    /// package, which locks webpki-roots 1.0.11; the registry mirror on the
    /// dev machine has only up to 1.0.10, so the plain install failed with
    /// "failed to select a version for the requirement `webpki-roots =
    /// \"^1.0.10\"` (locked to 1.0.11)". A fresh resolution picks 1.0.10.
    fn install_wasm_bindgen_cli(&self, version: &str) -> TaskResult {
        let mut install = Command::new(&self.cargo);
        install.current_dir(repo_root()).args([
            "install",
            "wasm-bindgen-cli",
            "--version",
            version,
            "--force",
        ]);
        let Err(first) = step(&format!("install wasm-bindgen-cli {version}"), install) else {
            return Ok(());
        };
        println!(
            "    {first}\n    retrying from the crate's source with its dependencies resolved afresh"
        );
        let scratch = env::temp_dir().join(format!(
            "xtask-wasm-bindgen-cli-{version}-{}",
            std::process::id()
        ));
        let result = self.install_fresh(version, &scratch);
        fs::remove_dir_all(&scratch).ok();
        result.map_err(|second| format!("{first}\n  and then: {second}"))
    }

    fn install_fresh(&self, version: &str, scratch: &Path) -> TaskResult {
        // A throwaway package depending on exactly this version makes cargo
        // download it; `cargo metadata` then says where its source is.
        let probe = scratch.join("probe");
        fs::create_dir_all(probe.join("src")).map_err(|e| format!("{}: {e}", probe.display()))?;
        let manifest = format!(
            "[package]\nname = \"xtask-probe\"\nversion = \"0.0.0\"\nedition = \"2021\"\n\
             publish = false\n\n[dependencies]\nwasm-bindgen-cli = \"={version}\"\n\n[workspace]\n"
        );
        fs::write(probe.join("Cargo.toml"), manifest)
            .and_then(|()| fs::write(probe.join("src/lib.rs"), ""))
            .map_err(|e| format!("{}: {e}", probe.display()))?;
        let metadata = capture(
            Command::new(&self.cargo)
                .current_dir(&probe)
                .args(["metadata", "--format-version", "1", "--manifest-path"])
                .arg(probe.join("Cargo.toml")),
        )
        .map_err(|e| format!("`cargo metadata` for wasm-bindgen-cli {version}: {e}"))?;
        let metadata: serde_json::Value = serde_json::from_str(&metadata)
            .map_err(|e| format!("cargo metadata printed invalid JSON: {e}"))?;
        let source = package_source_dir(&metadata, "wasm-bindgen-cli", version)?;

        let copy = scratch.join(format!("wasm-bindgen-cli-{version}"));
        copy_dir(&source, &copy)
            .map_err(|e| format!("copying {} to {}: {e}", source.display(), copy.display()))?;
        fs::remove_file(copy.join("Cargo.lock")).ok();
        let mut install = Command::new(&self.cargo);
        install
            .current_dir(repo_root())
            .args(["install", "--force", "--path"])
            .arg(&copy);
        step(
            &format!("install wasm-bindgen-cli {version} (dependencies resolved afresh)"),
            install,
        )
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

    /// `npm ci` in `e2e/` unless every package it locks for the tasks
    /// (playwright-core, typescript) is already installed at its locked version.
    pub fn npm_packages(&self) -> TaskResult {
        if find_on_path("node").is_none() || find_on_path("npm").is_none() {
            apt_install(&["nodejs", "npm"])?;
        }
        let e2e = repo_root().join("e2e");
        let lock_path = e2e.join("package-lock.json");
        let lock = read_json(&lock_path).map_err(|e| format!("{}: {e}", lock_path.display()))?;
        let mut current = true;
        for package in NPM_PACKAGES {
            let wanted = npm_locked_version(&lock, package)
                .map_err(|e| format!("{}: {e}", lock_path.display()))?;
            let manifest = e2e.join("node_modules").join(package).join("package.json");
            let installed = read_json(&manifest)
                .ok()
                .and_then(|manifest| manifest["version"].as_str().map(str::to_owned));
            current &= installed.as_deref() == Some(wanted.as_str());
        }
        if current {
            return Ok(());
        }
        let mut ci = Command::new("npm");
        ci.current_dir(&e2e).args(["ci", "--no-audit", "--no-fund"]);
        step("npm ci in e2e/", ci)
    }
}

/// `apt-get update && apt-get install -y <packages>`, through sudo when not root.
pub(crate) fn apt_install(packages: &[&str]) -> TaskResult {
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

/// Every version of `package` in a Cargo.lock, in file order.
///
/// A line reader rather than the `toml` crate: cargo writes Cargo.lock itself,
/// one `key = "value"` per line inside each `[[package]]` table, and this
/// reads two of those keys; `toml` 0.9 would add six crates (toml_parser,
/// toml_datetime, toml_writer, serde_spanned, two winnows) to the task runner,
/// which has to build before anything else.
pub fn locked_versions(lock: &str, package: &str) -> Vec<String> {
    let mut versions = Vec::new();
    for table in lock.split("[[package]]").skip(1) {
        let mut name = None;
        let mut version = None;
        // The table ends at the next header (`[[patch.unused]]`, `[metadata]`).
        for line in table
            .lines()
            .skip(1)
            .take_while(|line| !line.starts_with('['))
        {
            let Some((key, value)) = line.split_once('=') else {
                continue;
            };
            let value = value
                .trim()
                .strip_prefix('"')
                .and_then(|v| v.strip_suffix('"'));
            match key.trim() {
                "name" => name = value,
                "version" => version = value,
                _ => {}
            }
        }
        if let (Some(name), Some(version)) = (name, version) {
            if name == package && !versions.iter().any(|v| v == version) {
                versions.push(version.to_owned());
            }
        }
    }
    versions
}

/// The version npm locked for `package` (`packages["node_modules/<package>"]`
/// in a v2/v3 package-lock.json, the format npm 7 and later write).
/// The npm packages the tasks use, as `e2e/package-lock.json` pins them:
/// the browser driver and the type-checker of the page's JavaScript.
const NPM_PACKAGES: [&str; 2] = ["playwright-core", "typescript"];

fn npm_locked_version(lock: &serde_json::Value, package: &str) -> TaskResult<String> {
    lock["packages"][format!("node_modules/{package}")]["version"]
        .as_str()
        .map(str::to_owned)
        .ok_or_else(|| {
            format!("no locked version of `{package}` (expected packages.\"node_modules/{package}\".version)")
        })
}

fn read_json(path: &Path) -> TaskResult<serde_json::Value> {
    let text = fs::read_to_string(path).map_err(|e| e.to_string())?;
    serde_json::from_str(&text).map_err(|e| format!("not valid JSON: {e}"))
}

/// The directory holding `name`'s source at `version`, from the `packages`
/// of a `cargo metadata` output.
fn package_source_dir(
    metadata: &serde_json::Value,
    name: &str,
    version: &str,
) -> TaskResult<PathBuf> {
    metadata["packages"]
        .as_array()
        .into_iter()
        .flatten()
        .find(|package| package["name"] == name && package["version"] == version)
        .and_then(|package| package["manifest_path"].as_str())
        .and_then(|manifest| Path::new(manifest).parent().map(Path::to_path_buf))
        .ok_or_else(|| format!("cargo metadata lists no {name} {version}"))
}

/// Copies a directory tree (files and directories; a crate's unpacked source).
fn copy_dir(from: &Path, to: &Path) -> std::io::Result<()> {
    fs::create_dir_all(to)?;
    for entry in fs::read_dir(from)? {
        let entry = entry?;
        let target = to.join(entry.file_name());
        if entry.file_type()?.is_dir() {
            copy_dir(&entry.path(), &target)?;
        } else {
            fs::copy(entry.path(), &target)?;
        }
    }
    Ok(())
}

/// `target_directory` from `cargo metadata --format-version 1 --no-deps`
/// run in the repository root: cargo's own answer, whatever the user's
/// environment or config says.
fn target_directory(cargo: &Path) -> TaskResult<PathBuf> {
    let json = capture(Command::new(cargo).current_dir(repo_root()).args([
        "metadata",
        "--format-version",
        "1",
        "--no-deps",
    ]))
    .map_err(|e| format!("`cargo metadata --format-version 1 --no-deps` failed: {e}"))?;
    parse_target_directory(&json)
}

fn parse_target_directory(metadata_json: &str) -> TaskResult<PathBuf> {
    let metadata: serde_json::Value = serde_json::from_str(metadata_json)
        .map_err(|e| format!("cargo metadata printed invalid JSON: {e}"))?;
    metadata["target_directory"]
        .as_str()
        .map(PathBuf::from)
        .ok_or_else(|| "cargo metadata has no `target_directory` string".into())
}

/// Whether this rustc has the wasm32 `core` (`rustc --print target-libdir`
/// names the directory even when it is missing, so look inside it). Uses
/// `$RUSTC` like cargo does, else `rustc` run from the repository root.
fn wasm_std_installed() -> bool {
    let rustc = env::var_os("RUSTC").unwrap_or_else(|| "rustc".into());
    let Ok(libdir) = capture(Command::new(rustc).current_dir(repo_root()).args([
        "--print",
        "target-libdir",
        "--target",
        WASM_TARGET,
    ])) else {
        return false;
    };
    fs::read_dir(libdir.trim()).is_ok_and(|entries| {
        entries.flatten().any(|entry| {
            let name = entry.file_name();
            let name = name.to_string_lossy();
            name.starts_with("libcore-") && name.ends_with(".rlib")
        })
    })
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
        let stderr = String::from_utf8_lossy(&output.stderr);
        return Err(format!("exited with {}: {}", output.status, stderr.trim()));
    }
    String::from_utf8(output.stdout).map_err(|e| e.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_the_wasm_bindgen_version_not_a_similarly_named_crate() {
        let lock = r#"
# This file is automatically @generated by Cargo.
version = 4

[[package]]
name = "wasm-bindgen-backend"
version = "0.2.99"

[[package]]
name = "wasm-bindgen"
version = "0.2.130"
source = "registry+https://github.com/rust-lang/crates.io-index"
dependencies = [
 "wasm-bindgen-macro",
]
"#;
        assert_eq!(locked_versions(lock, "wasm-bindgen"), ["0.2.130"]);
        assert!(locked_versions(lock, "js-sys").is_empty());
    }

    #[test]
    fn sees_every_locked_version_of_a_crate() {
        let lock = "[[package]]\nname = \"log\"\nversion = \"0.4.1\"\n\n\
                    [[package]]\nname = \"log\"\nversion = \"0.3.9\"\n";
        assert_eq!(locked_versions(lock, "log"), ["0.4.1", "0.3.9"]);
        let unused_patch = "[[package]]\nname = \"a\"\nversion = \"1.0.0\"\n\n\
                            [[patch.unused]]\nname = \"a\"\nversion = \"2.0.0\"\n";
        assert_eq!(locked_versions(unused_patch, "a"), ["1.0.0"]);
    }

    #[test]
    fn reads_the_npm_version_from_package_lock() {
        // The shape npm writes (lockfileVersion 3), with the same name also
        // appearing elsewhere, where a text search would find it first.
        let lock: serde_json::Value = serde_json::from_str(
            r#"{
              "name": "forcetrack-e2e",
              "lockfileVersion": 3,
              "packages": {
                "": { "dependencies": { "playwright-core": "^1.60.0" } },
                "node_modules/playwright-core": { "version": "1.66.0", "bin": { "playwright-core": "cli.js" } }
              }
            }"#,
        )
        .unwrap();
        assert_eq!(
            npm_locked_version(&lock, "playwright-core").as_deref(),
            Ok("1.66.0")
        );
        assert!(npm_locked_version(&lock, "left-pad").is_err());
    }

    #[test]
    fn the_committed_package_lock_pins_playwright_core() {
        let lock = read_json(&repo_root().join("e2e/package-lock.json")).unwrap();
        let version = npm_locked_version(&lock, "playwright-core").unwrap();
        assert!(version.split('.').count() == 3, "{version}");
    }

    #[test]
    fn finds_a_package_source_in_cargo_metadata() {
        let metadata: serde_json::Value = serde_json::from_str(
            r#"{"packages": [
                {"name": "wasm-bindgen", "version": "0.2.130",
                 "manifest_path": "/reg/wasm-bindgen-0.2.130/Cargo.toml"},
                {"name": "wasm-bindgen-cli", "version": "0.2.129",
                 "manifest_path": "/reg/wasm-bindgen-cli-0.2.129/Cargo.toml"},
                {"name": "wasm-bindgen-cli", "version": "0.2.130",
                 "manifest_path": "/reg/wasm-bindgen-cli-0.2.130/Cargo.toml"}
            ]}"#,
        )
        .unwrap();
        assert_eq!(
            package_source_dir(&metadata, "wasm-bindgen-cli", "0.2.130"),
            Ok(PathBuf::from("/reg/wasm-bindgen-cli-0.2.130"))
        );
        assert!(package_source_dir(&metadata, "wasm-bindgen-cli", "0.2.1").is_err());
        assert!(package_source_dir(&serde_json::Value::Null, "x", "1.0.0").is_err());
    }

    #[test]
    fn target_directory_comes_from_cargo_metadata() {
        let json = r#"{"packages":[],"target_directory":"/tmp/other target","version":1}"#;
        assert_eq!(
            parse_target_directory(json),
            Ok(PathBuf::from("/tmp/other target"))
        );
        assert!(parse_target_directory("{}").is_err());
        assert!(parse_target_directory("not json").is_err());
    }

    #[test]
    fn cargo_metadata_honours_cargo_target_dir() {
        let cargo = env::var_os("CARGO").map_or_else(|| PathBuf::from("cargo"), PathBuf::from);
        let wanted = env::temp_dir().join("xtask-metadata-probe");
        let json = capture(
            Command::new(&cargo)
                .current_dir(repo_root())
                .env("CARGO_TARGET_DIR", &wanted)
                .args(["metadata", "--format-version", "1", "--no-deps"]),
        )
        .unwrap();
        assert_eq!(parse_target_directory(&json), Ok(wanted));
    }
}
