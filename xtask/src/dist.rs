//! `cargo xtask dist`: `dist/`, the page as any static web server can host
//! it (a course page, GitHub Pages): `www/`'s page, styles and modules, the
//! release wasm and its wasm-bindgen glue, and nothing else. The page's
//! Content-Security-Policy is a `<meta>` element of `index.html`, so it
//! holds on a server that sets no headers.
//!
//! `cargo xtask test` builds it, checks it ([`check`]) and runs the
//! end-to-end test against it served by `python3 -m http.server`
//! ([`PythonServer`]), a server that knows nothing of this project.

use std::collections::BTreeSet;
use std::fs;
use std::net::{Ipv4Addr, SocketAddrV4, TcpListener, TcpStream};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use crate::tools::Tools;
use crate::{build_web, repo_root, TaskResult, WEB_OUT_DIR};

/// Where the copy goes, relative to the repository root.
pub const DIST_DIR: &str = "dist";

/// What of `www/pkg/` the page loads (wasm-bindgen also writes type
/// declarations, which no browser reads).
const PKG_FILES: [&str; 2] = ["forcetrack_web.js", "forcetrack_web_bg.wasm"];

/// Top-level files of `www/` that are the page (by extension).
const PAGE_EXTENSIONS: [&str; 3] = ["html", "js", "css"];

/// `cargo xtask dist`: the release build, the copy and its check.
pub fn dist() -> TaskResult {
    let tools = Tools::new()?;
    build_web(&tools)?;
    let dist = assemble()?;
    check(&dist)?;
    println!(
        "\n{} is ready: copy it to any static web server (`python3 -m http.server --directory {DIST_DIR}` serves it here).",
        dist.display()
    );
    Ok(())
}

/// Replaces `dist/` with a fresh copy of the page and the built `www/pkg`
/// (which [`build_web`] must have made); returns its path.
pub fn assemble() -> TaskResult<PathBuf> {
    let root = repo_root();
    let www = root.join("www");
    let dist = root.join(DIST_DIR);
    if dist.exists() {
        fs::remove_dir_all(&dist).map_err(|e| format!("{}: {e}", dist.display()))?;
    }
    fs::create_dir_all(dist.join("pkg")).map_err(|e| format!("{}: {e}", dist.display()))?;
    let mut bytes = 0;
    for relative in page_files(&www)? {
        let from = www.join(&relative);
        let to = dist.join(&relative);
        bytes += fs::copy(&from, &to).map_err(|e| {
            format!(
                "{}: {e} (is www/pkg built? `cargo xtask build-web`)",
                from.display()
            )
        })?;
    }
    println!(
        "\n==> {DIST_DIR}/: {} KB ({} files)",
        bytes / 1024,
        list_files(&dist)?.len()
    );
    Ok(dist)
}

/// The page's files relative to `www/`: its top-level HTML, JS and CSS, and
/// [`PKG_FILES`] under `pkg/`.
fn page_files(www: &Path) -> TaskResult<Vec<PathBuf>> {
    let mut files = Vec::new();
    for entry in fs::read_dir(www).map_err(|e| format!("{}: {e}", www.display()))? {
        let path = entry.map_err(|e| e.to_string())?.path();
        let is_page = path.is_file()
            && path
                .extension()
                .and_then(|ext| ext.to_str())
                .is_some_and(|ext| PAGE_EXTENSIONS.contains(&ext));
        if is_page {
            files.push(PathBuf::from(path.file_name().unwrap_or_default()));
        }
    }
    files.sort();
    let pkg = Path::new(WEB_OUT_DIR)
        .strip_prefix("www")
        .unwrap_or(Path::new("pkg"));
    files.extend(PKG_FILES.iter().map(|name| pkg.join(name)));
    Ok(files)
}

/// Checks a `dist/` as a host would get it: `index.html` carries the CSP
/// as a `<meta>` element, every file a page file names (`href`, `src`,
/// imports, `new URL(…)`) is there, and every file there is named by one
/// (nothing else is shipped).
pub fn check(dist: &Path) -> TaskResult {
    let index = fs::read_to_string(dist.join("index.html"))
        .map_err(|e| format!("{}/index.html: {e}", dist.display()))?;
    if !index.contains("<meta http-equiv=\"Content-Security-Policy\"") {
        return Err(format!(
            "{DIST_DIR}/index.html has no Content-Security-Policy <meta> element: a static host sends no CSP header"
        ));
    }
    let files = list_files(dist)?;
    let mut named = BTreeSet::from([PathBuf::from("index.html")]);
    for file in files.iter().filter(|f| is_text(f)) {
        let text = fs::read_to_string(dist.join(file))
            .map_err(|e| format!("{}: {e}", dist.join(file).display()))?;
        let dir = file.parent().unwrap_or(Path::new(""));
        for reference in references(&text) {
            let target = normalise(&dir.join(reference));
            if !files.contains(&target) {
                return Err(format!(
                    "{DIST_DIR}/{} names `{reference}`, which is not in {DIST_DIR}/",
                    file.display()
                ));
            }
            named.insert(target);
        }
    }
    if let Some(extra) = files.iter().find(|f| !named.contains(*f)) {
        return Err(format!(
            "{DIST_DIR}/{} is named by no file of the page: it should not be shipped",
            extra.display()
        ));
    }
    println!(
        "    {DIST_DIR}/: {} files, each named by the page, CSP in a <meta> element",
        files.len()
    );
    Ok(())
}

fn is_text(path: &Path) -> bool {
    path.extension()
        .and_then(|ext| ext.to_str())
        .is_some_and(|ext| PAGE_EXTENSIONS.contains(&ext))
}

/// Every file under `dir`, relative to it, sorted.
fn list_files(dir: &Path) -> TaskResult<BTreeSet<PathBuf>> {
    let mut out = BTreeSet::new();
    let mut pending = vec![PathBuf::new()];
    while let Some(relative) = pending.pop() {
        let full = dir.join(&relative);
        for entry in fs::read_dir(&full).map_err(|e| format!("{}: {e}", full.display()))? {
            let entry = entry.map_err(|e| e.to_string())?;
            let path = relative.join(entry.file_name());
            if entry.file_type().map_err(|e| e.to_string())?.is_dir() {
                pending.push(path);
            } else {
                out.insert(path);
            }
        }
    }
    Ok(out)
}

/// The relative file paths a page file names: quoted strings (either
/// quote) of path characters ending in one of the page's extensions or
/// `.wasm`, not URLs with a scheme and not absolute.
fn references(text: &str) -> Vec<&str> {
    // Every piece between two quotes of one kind, not only alternate ones:
    // an apostrophe in a comment would shift the pairs. A piece outside
    // quotes is prose or code, never only path characters.
    // A string followed by `:` is an object's key, not a file (the glue's
    // import object names its module "./forcetrack_web_bg.js").
    let mut found = Vec::new();
    for quote in ['"', '\''] {
        let pieces: Vec<&str> = text.split(quote).collect();
        for pair in pieces.windows(2).skip(1) {
            if is_relative_file(pair[0]) && !pair[1].starts_with(':') {
                found.push(pair[0]);
            }
        }
    }
    found
}

fn is_relative_file(text: &str) -> bool {
    let path_chars = !text.is_empty()
        && text
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || "._-/".contains(c));
    let ext = text.rsplit_once('.').map(|(_, ext)| ext);
    path_chars
        && !text.starts_with('/')
        && ext.is_some_and(|ext| ext == "wasm" || PAGE_EXTENSIONS.contains(&ext))
}

/// `a/./b` → `a/b`; `a/../b` → `b`.
fn normalise(path: &Path) -> PathBuf {
    let mut out = PathBuf::new();
    for part in path.components() {
        match part {
            std::path::Component::CurDir => {}
            std::path::Component::ParentDir => {
                out.pop();
            }
            other => out.push(other),
        }
    }
    out
}

/// `python3 -m http.server` serving a directory on a free port of
/// 127.0.0.1, stopped when dropped.
#[derive(Debug)]
pub struct PythonServer {
    child: Child,
    pub url: String,
}

impl PythonServer {
    pub fn start(dir: &Path) -> TaskResult<Self> {
        if crate::tools::find_on_path("python3").is_none() {
            crate::tools::apt_install(&["python3"])?;
        }
        // A free port: bound by us, released, then given to Python.
        let port = TcpListener::bind((Ipv4Addr::LOCALHOST, 0))
            .and_then(|l| l.local_addr())
            .map_err(|e| format!("no free port: {e}"))?
            .port();
        let child = Command::new("python3")
            .args(["-m", "http.server", "--bind", "127.0.0.1", "--directory"])
            .arg(dir)
            .arg(port.to_string())
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .map_err(|e| {
                format!("could not start `python3 -m http.server` (the check of {DIST_DIR}/ serves it so): {e}")
            })?;
        let mut server = Self {
            child,
            url: format!("http://127.0.0.1:{port}/"),
        };
        let addr = SocketAddrV4::new(Ipv4Addr::LOCALHOST, port);
        let deadline = Instant::now() + Duration::from_secs(20);
        while TcpStream::connect_timeout(&addr.into(), Duration::from_millis(200)).is_err() {
            if let Ok(Some(status)) = server.child.try_wait() {
                return Err(format!("`python3 -m http.server {port}` exited ({status})"));
            }
            if Instant::now() > deadline {
                return Err(format!(
                    "`python3 -m http.server {port}` accepted no connection within 20 s"
                ));
            }
            std::thread::sleep(Duration::from_millis(50));
        }
        println!(
            "    python3 -m http.server --directory {} on {}",
            dir.display(),
            server.url
        );
        Ok(server)
    }
}

impl Drop for PythonServer {
    fn drop(&mut self) {
        // Only the process this struct started.
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn references_are_relative_files_in_quotes() {
        let js = r#"import { A } from "./map-draw.js"; new URL('forcetrack_web_bg.wasm', import.meta.url);
            fetch("https://example.org/x.js"); const s = "/abs.js"; // "a b.js" "name.csv"
            const imports = { "./forcetrack_web_bg.js": import0 };"#;
        assert_eq!(references(js), ["./map-draw.js", "forcetrack_web_bg.wasm"]);
        let html = r#"<link rel="stylesheet" href="style.css"><script type="module" src="app.js"></script>"#;
        assert_eq!(references(html), ["style.css", "app.js"]);
    }

    #[test]
    fn paths_are_normalised_against_the_naming_file() {
        assert_eq!(
            normalise(&Path::new("pkg").join("./forcetrack_web_bg.wasm")),
            PathBuf::from("pkg/forcetrack_web_bg.wasm")
        );
        assert_eq!(
            normalise(Path::new("pkg/../app.js")),
            PathBuf::from("app.js")
        );
    }

    #[test]
    fn check_refuses_a_missing_file_an_extra_one_and_no_csp() {
        let dir = std::env::temp_dir().join(format!("xtask-dist-check-{}", std::process::id()));
        let _ = fs::remove_dir_all(&dir);
        fs::create_dir_all(&dir).unwrap();
        let csp = r#"<meta http-equiv="Content-Security-Policy" content="default-src 'self'">"#;
        fs::write(
            dir.join("index.html"),
            format!(r#"{csp}<script src="app.js"></script>"#),
        )
        .unwrap();
        fs::write(dir.join("app.js"), r#"import "./view.js";"#).unwrap();
        let missing = check(&dir).unwrap_err();
        assert!(missing.contains("`./view.js`"), "{missing}");
        fs::write(dir.join("view.js"), "").unwrap();
        check(&dir).unwrap();
        fs::write(dir.join("notes.txt"), "").unwrap();
        let extra = check(&dir).unwrap_err();
        assert!(extra.contains("notes.txt"), "{extra}");
        fs::remove_file(dir.join("notes.txt")).unwrap();
        fs::write(dir.join("index.html"), r#"<script src="app.js"></script>"#).unwrap();
        assert!(check(&dir).unwrap_err().contains("Content-Security-Policy"));
        fs::remove_dir_all(&dir).unwrap();
    }
}
