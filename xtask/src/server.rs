//! A tiny static file server for `www/`, std only: GET and HEAD only, one
//! request per connection (`Connection: close`), one thread per connection,
//! no path may leave the served directory. Enough for a local demo and the
//! browser tests; not meant to face a network.
//!
//! Why not `tiny_http` (tried, December 2026, 0.12.0): under CPU load (two
//! busy loops beside the e2e test, or a build running) headless Chromium's
//! page load stalled with it: every request was answered, yet the page's
//! module script never ran and `load` never came, and 14 of 17 e2e checks
//! failed in every loaded run; Python's `http.server` and this server pass
//! the same loaded runs. Its `Connection` header cannot be set (it drops it),
//! so keep-alive could not be turned off to work around it.

use std::fs;
use std::io::{self, Read, Write};
use std::net::{SocketAddr, TcpListener, TcpStream};
use std::path::{Path, PathBuf};
use std::thread;
use std::time::Duration;

use crate::TaskResult;

/// Requests larger than this (headers included) are refused.
const MAX_REQUEST_BYTES: usize = 16 * 1024;

/// Binds 127.0.0.1:`port` (0 picks a free port).
pub fn bind(port: u16) -> TaskResult<TcpListener> {
    TcpListener::bind(("127.0.0.1", port))
        .map_err(|e| format!("could not listen on 127.0.0.1:{port}: {e}"))
}

/// The address the server listens on (the real port when bound to port 0).
pub fn local_addr(listener: &TcpListener) -> TaskResult<SocketAddr> {
    listener
        .local_addr()
        .map_err(|e| format!("the server has no local address: {e}"))
}

/// Accepts connections until the process ends, one thread per connection.
pub fn serve_forever(listener: TcpListener, root: PathBuf) {
    let root = fs::canonicalize(&root).unwrap_or(root);
    for stream in listener.incoming() {
        let Ok(stream) = stream else { continue };
        let root = root.clone();
        thread::spawn(move || {
            match handle(stream, &root) {
                // The browser went away mid-reply (page closed, preload
                // cancelled): nothing is wrong with the server.
                Err(e)
                    if matches!(
                        e.kind(),
                        io::ErrorKind::BrokenPipe
                            | io::ErrorKind::ConnectionReset
                            | io::ErrorKind::ConnectionAborted
                    ) => {}
                Err(e) => eprintln!("serve: {e}"),
                Ok(()) => {}
            }
        });
    }
}

fn handle(mut stream: TcpStream, root: &Path) -> io::Result<()> {
    stream.set_read_timeout(Some(Duration::from_secs(10)))?;
    let Some(head) = read_request_head(&mut stream)? else {
        return respond(&mut stream, 400, "text/plain", b"bad request\n", true);
    };
    let mut parts = head.lines().next().unwrap_or("").split_whitespace();
    let (method, target) = (parts.next().unwrap_or(""), parts.next().unwrap_or(""));
    let with_body = method == "GET";
    if !with_body && method != "HEAD" {
        return respond(&mut stream, 405, "text/plain", b"only GET and HEAD\n", true);
    }
    let Some(path) = resolve(root, target) else {
        return respond(&mut stream, 400, "text/plain", b"bad path\n", with_body);
    };
    // Symlinks inside www/ must not lead outside it either.
    match fs::canonicalize(&path) {
        Ok(real) if real.starts_with(root) && real.is_file() => {
            let body = fs::read(&real)?;
            respond(&mut stream, 200, mime_type(&real), &body, with_body)
        }
        Ok(real) if !real.starts_with(root) => {
            respond(&mut stream, 403, "text/plain", b"forbidden\n", with_body)
        }
        _ => respond(&mut stream, 404, "text/plain", b"not found\n", with_body),
    }
}

/// Reads up to the blank line ending the headers; `None` if malformed.
fn read_request_head(stream: &mut TcpStream) -> io::Result<Option<String>> {
    let mut buffer = Vec::with_capacity(1024);
    let mut chunk = [0u8; 1024];
    while !buffer.windows(4).any(|w| w == b"\r\n\r\n") {
        let read = stream.read(&mut chunk)?;
        if read == 0 || buffer.len() + read > MAX_REQUEST_BYTES {
            return Ok(None);
        }
        buffer.extend_from_slice(&chunk[..read]);
    }
    Ok(String::from_utf8(buffer).ok())
}

fn respond(
    stream: &mut TcpStream,
    status: u16,
    content_type: &str,
    body: &[u8],
    with_body: bool,
) -> io::Result<()> {
    let reason = match status {
        200 => "OK",
        400 => "Bad Request",
        403 => "Forbidden",
        404 => "Not Found",
        _ => "Method Not Allowed",
    };
    let allow = if status == 405 {
        "Allow: GET, HEAD\r\n"
    } else {
        ""
    };
    let head = format!(
        "HTTP/1.1 {status} {reason}\r\nContent-Type: {content_type}\r\n\
         Content-Length: {}\r\n{allow}Cache-Control: no-store\r\n\
         X-Content-Type-Options: nosniff\r\nConnection: close\r\n\r\n",
        body.len()
    );
    stream.write_all(head.as_bytes())?;
    if with_body {
        stream.write_all(body)?;
    }
    stream.flush()
}

/// Maps a request target (`/pkg/a.js?v=1`) to a file under `root`, or `None`
/// if it is not an absolute path or tries to climb out (`..`, `\`, NUL).
/// A directory maps to its `index.html`.
pub fn resolve(root: &Path, target: &str) -> Option<PathBuf> {
    let path = target.split(['?', '#']).next()?;
    let decoded = percent_decode(path)?;
    let relative = decoded.strip_prefix('/')?;
    let mut file = root.to_path_buf();
    for segment in relative.split('/') {
        match segment {
            "" | "." => {}
            ".." => return None,
            s if s.contains(['\\', '\0']) => return None,
            s => file.push(s),
        }
    }
    if file.is_dir() {
        file.push("index.html");
    }
    Some(file)
}

fn percent_decode(text: &str) -> Option<String> {
    let bytes = text.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' {
            let hex = text.get(i + 1..i + 3)?;
            out.push(u8::from_str_radix(hex, 16).ok()?);
            i += 3;
        } else {
            out.push(bytes[i]);
            i += 1;
        }
    }
    String::from_utf8(out).ok()
}

/// Browsers insist on `application/wasm` for streaming compilation and on a
/// JavaScript type for ES modules.
pub fn mime_type(path: &Path) -> &'static str {
    match path.extension().and_then(|e| e.to_str()).unwrap_or("") {
        "html" => "text/html; charset=utf-8",
        "js" | "mjs" => "text/javascript; charset=utf-8",
        "wasm" => "application/wasm",
        "css" => "text/css; charset=utf-8",
        "png" => "image/png",
        "svg" => "image/svg+xml",
        "json" => "application/json",
        "ts" | "txt" => "text/plain; charset=utf-8",
        _ => "application/octet-stream",
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn climbing_out_of_the_root_is_refused() {
        let root = Path::new("/srv/www");
        for target in [
            "/../etc/passwd",
            "/pkg/../../x",
            "/%2e%2e/x",
            "/a\\..\\b",
            "relative",
            "/%00",
        ] {
            assert_eq!(resolve(root, target), None, "{target}");
        }
    }

    #[test]
    fn plain_paths_map_under_the_root_without_query() {
        let root = Path::new("/srv/www");
        assert_eq!(
            resolve(root, "/pkg/forcetrack_web.js?v=2"),
            Some(PathBuf::from("/srv/www/pkg/forcetrack_web.js"))
        );
        assert_eq!(
            resolve(root, "/a%20b.css"),
            Some(PathBuf::from("/srv/www/a b.css"))
        );
    }

    #[test]
    fn wasm_and_modules_get_the_types_browsers_require() {
        assert_eq!(mime_type(Path::new("x_bg.wasm")), "application/wasm");
        assert!(mime_type(Path::new("app.js")).starts_with("text/javascript"));
        assert!(mime_type(Path::new("index.html")).starts_with("text/html"));
        assert!(mime_type(Path::new("style.css")).starts_with("text/css"));
        assert_eq!(mime_type(Path::new("shot.png")), "image/png");
    }

    #[test]
    fn serves_files_and_refuses_other_methods() {
        let root = std::env::temp_dir().join(format!("xtask-serve-{}", std::process::id()));
        fs::create_dir_all(&root).unwrap();
        fs::write(root.join("index.html"), "<p>hi</p>").unwrap();
        let listener = bind(0).unwrap();
        let addr = listener.local_addr().unwrap();
        let served_root = root.clone();
        thread::spawn(move || serve_forever(listener, served_root));

        let request = |text: &str| {
            let mut stream = TcpStream::connect(addr).unwrap();
            stream.write_all(text.as_bytes()).unwrap();
            let mut reply = String::new();
            stream.read_to_string(&mut reply).unwrap();
            reply
        };
        let ok = request("GET / HTTP/1.1\r\nHost: x\r\n\r\n");
        assert!(ok.starts_with("HTTP/1.1 200"), "{ok}");
        assert!(
            ok.contains("text/html") && ok.ends_with("<p>hi</p>"),
            "{ok}"
        );
        let head = request("HEAD /index.html HTTP/1.1\r\n\r\n");
        assert!(
            head.starts_with("HTTP/1.1 200") && head.ends_with("\r\n\r\n"),
            "{head}"
        );
        assert!(request("POST / HTTP/1.1\r\n\r\n").starts_with("HTTP/1.1 405"));
        assert!(request("GET /missing.js HTTP/1.1\r\n\r\n").starts_with("HTTP/1.1 404"));
        assert!(request("GET /../x HTTP/1.1\r\n\r\n").starts_with("HTTP/1.1 400"));
        fs::remove_dir_all(&root).ok();
    }
}
