//! The static file server for `www/`, on `tiny_http` (HTTP parsing, keep-alive,
//! HEAD without a body, connections handled off the accepting thread). What is
//! ours is the policy: GET and HEAD only, only files under the served
//! directory (no `..`, no escaping symlinks), percent-decoded paths with the
//! query ignored, the MIME types browsers insist on, and `Cache-Control:
//! no-store` so a rebuilt `www/pkg` is never shadowed by a cached copy.
//! Binds 127.0.0.1 only: enough for a local demo and the browser tests; not
//! meant to face a network.

use std::fs::{self, File};
use std::io::{self, Read};
use std::net::SocketAddr;
use std::path::{Path, PathBuf};
use std::thread;

use tiny_http::{Header, Method, Request, Response, Server, StatusCode};

use crate::TaskResult;

/// Binds 127.0.0.1:`port`; 0 picks a free port (read it with [`local_addr`]),
/// which is how `bench-page` and the e2e test run.
pub fn bind(port: u16) -> TaskResult<Server> {
    Server::http(("127.0.0.1", port))
        .map_err(|e| format!("could not listen on 127.0.0.1:{port}: {e}"))
}

/// The address the server listens on (the real port when bound to port 0).
pub fn local_addr(server: &Server) -> TaskResult<SocketAddr> {
    server
        .server_addr()
        .to_ip()
        .ok_or_else(|| "the server is not listening on an IP address".to_owned())
}

/// Answers requests until the process ends, each on its own thread (a slow
/// or stalled client never holds up the others).
pub fn serve_forever(server: Server, root: PathBuf) {
    let root = fs::canonicalize(&root).unwrap_or(root);
    for request in server.incoming_requests() {
        let root = root.clone();
        thread::spawn(move || {
            let target = request.url().to_owned();
            if let Err(e) = handle(request, &root) {
                if !is_client_gone(&e) {
                    eprintln!("serve: {target}: {e}");
                }
            }
        });
    }
}

/// The browser went away mid-reply (page closed, preload cancelled): nothing
/// is wrong with the server. (tiny_http already drops these errors while it
/// writes a response; this covers the rest.)
fn is_client_gone(error: &io::Error) -> bool {
    matches!(
        error.kind(),
        io::ErrorKind::BrokenPipe
            | io::ErrorKind::ConnectionReset
            | io::ErrorKind::ConnectionAborted
            | io::ErrorKind::UnexpectedEof
    )
}

fn handle(request: Request, root: &Path) -> io::Result<()> {
    if !matches!(request.method(), Method::Get | Method::Head) {
        let reply =
            text_reply(405, "only GET and HEAD\n").with_header(header("Allow", "GET, HEAD"));
        return request.respond(reply);
    }
    let Some(path) = resolve(root, request.url()) else {
        return request.respond(text_reply(400, "bad path\n"));
    };
    // Symlinks inside www/ must not lead outside it either.
    let real = match fs::canonicalize(&path) {
        Ok(real) if !real.starts_with(root) => {
            return request.respond(text_reply(403, "forbidden\n"))
        }
        Ok(real) if real.is_file() => real,
        _ => return request.respond(text_reply(404, "not found\n")),
    };
    let file = match File::open(&real) {
        Ok(file) => file,
        Err(e) if e.kind() == io::ErrorKind::NotFound => {
            return request.respond(text_reply(404, "not found\n"))
        }
        Err(e) => return Err(e),
    };
    request.respond(with_common_headers(
        Response::from_file(file),
        mime_type(&real),
    ))
}

fn text_reply(status: u16, body: &str) -> Response<io::Cursor<Vec<u8>>> {
    with_common_headers(Response::from_string(body), "text/plain; charset=utf-8")
        .with_status_code(StatusCode(status))
}

/// The headers every reply carries. Files keep their `Content-Length`
/// (tiny_http would switch anything over 32 KB, the wasm included, to
/// chunked transfer).
fn with_common_headers<R: Read>(response: Response<R>, content_type: &str) -> Response<R> {
    response
        .with_header(header("Content-Type", content_type))
        .with_header(header("Cache-Control", "no-store"))
        .with_header(header("X-Content-Type-Options", "nosniff"))
        .with_chunked_threshold(usize::MAX)
}

fn header(name: &str, value: &str) -> Header {
    Header::from_bytes(name.as_bytes(), value.as_bytes())
        .unwrap_or_else(|()| panic!("invalid header `{name}: {value}`"))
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

/// `%XX` escapes to bytes; `None` for a malformed escape or non-UTF-8 result.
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
    use std::io::Write;
    use std::net::TcpStream;
    use std::time::Duration;

    #[test]
    fn climbing_out_of_the_root_is_refused() {
        let root = Path::new("/srv/www");
        for target in [
            "/../etc/passwd",
            "/pkg/../../x",
            "/%2e%2e/x",
            "/a\\..\\b",
            "relative",
            "http://127.0.0.1/x",
            "/%00",
            "/%zz",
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
            resolve(root, "/a%20b.css#top"),
            Some(PathBuf::from("/srv/www/a b.css"))
        );
    }

    #[test]
    fn wasm_and_modules_get_the_types_browsers_require() {
        assert_eq!(mime_type(Path::new("x_bg.wasm")), "application/wasm");
        assert!(mime_type(Path::new("app.js")).starts_with("text/javascript"));
        assert!(mime_type(Path::new("e2e.mjs")).starts_with("text/javascript"));
        assert!(mime_type(Path::new("index.html")).starts_with("text/html"));
        assert!(mime_type(Path::new("style.css")).starts_with("text/css"));
        assert_eq!(mime_type(Path::new("data.json")), "application/json");
        assert_eq!(mime_type(Path::new("icon.svg")), "image/svg+xml");
        assert_eq!(mime_type(Path::new("shot.png")), "image/png");
    }

    /// One reply read off the wire: status code, lower-cased headers, body.
    #[derive(Debug)]
    struct Reply {
        status: u16,
        headers: Vec<(String, String)>,
        body: Vec<u8>,
    }

    impl Reply {
        fn header(&self, name: &str) -> Option<&str> {
            self.headers
                .iter()
                .find(|(key, _)| key == name)
                .map(|(_, value)| value.as_str())
        }
    }

    /// Sends `request` over a fresh loopback connection and reads the reply
    /// until the server closes it (every request here says `Connection: close`).
    fn send(addr: SocketAddr, request: &str) -> Reply {
        let mut stream = TcpStream::connect(addr).unwrap();
        stream
            .set_read_timeout(Some(Duration::from_secs(10)))
            .unwrap();
        stream.write_all(request.as_bytes()).unwrap();
        let mut raw = Vec::new();
        stream.read_to_end(&mut raw).unwrap();
        let split = raw
            .windows(4)
            .position(|w| w == b"\r\n\r\n")
            .unwrap_or_else(|| panic!("no end of headers in {:?}", String::from_utf8_lossy(&raw)));
        let head = String::from_utf8(raw[..split].to_vec()).unwrap();
        let mut lines = head.split("\r\n");
        let status_line = lines.next().unwrap();
        assert!(status_line.starts_with("HTTP/1.1 "), "{status_line}");
        let status = status_line[9..12].parse().unwrap();
        let headers = lines
            .map(|line| {
                let (key, value) = line.split_once(':').unwrap();
                (key.trim().to_ascii_lowercase(), value.trim().to_owned())
            })
            .collect();
        Reply {
            status,
            headers,
            body: raw[split + 4..].to_vec(),
        }
    }

    fn get(addr: SocketAddr, target: &str) -> Reply {
        send(
            addr,
            &format!("GET {target} HTTP/1.1\r\nHost: localhost\r\nConnection: close\r\n\r\n"),
        )
    }

    /// A served directory with a file outside it (and a symlink to that), and
    /// a server on a free loopback port.
    fn start(name: &str) -> (SocketAddr, PathBuf) {
        let dir = std::env::temp_dir().join(format!("xtask-serve-{name}-{}", std::process::id()));
        let root = dir.join("www");
        fs::create_dir_all(root.join("pkg")).unwrap();
        fs::write(root.join("index.html"), "<p>hi</p>").unwrap();
        fs::write(root.join("app.js"), "export {};").unwrap();
        fs::write(root.join("a b.css"), "p {}").unwrap();
        fs::write(root.join("pkg/x_bg.wasm"), b"\0asm\x01\0\0\0").unwrap();
        fs::write(root.join("big.bin"), vec![7u8; 8 << 20]).unwrap();
        fs::write(dir.join("secret.txt"), "outside").unwrap();
        #[cfg(unix)]
        std::os::unix::fs::symlink(dir.join("secret.txt"), root.join("leak.txt")).unwrap();
        let server = bind(0).unwrap();
        let addr = local_addr(&server).unwrap();
        assert!(addr.ip().is_loopback() && addr.port() != 0, "{addr}");
        thread::spawn(move || serve_forever(server, root));
        (addr, dir)
    }

    #[test]
    fn serves_files_with_their_types_and_no_store() {
        let (addr, dir) = start("files");
        let index = get(addr, "/");
        assert_eq!(index.status, 200, "{index:?}");
        assert_eq!(index.body, b"<p>hi</p>");
        assert_eq!(
            index.header("content-type"),
            Some("text/html; charset=utf-8")
        );
        assert_eq!(index.header("cache-control"), Some("no-store"));
        assert_eq!(index.header("x-content-type-options"), Some("nosniff"));
        assert_eq!(index.header("content-length"), Some("9"));

        let wasm = get(addr, "/pkg/x_bg.wasm?v=3");
        assert_eq!(wasm.status, 200, "{wasm:?}");
        assert_eq!(wasm.header("content-type"), Some("application/wasm"));
        assert_eq!(wasm.body, b"\0asm\x01\0\0\0");

        let js = get(addr, "/app.js");
        assert_eq!(
            js.header("content-type"),
            Some("text/javascript; charset=utf-8")
        );
        assert_eq!(get(addr, "/a%20b.css").body, b"p {}");

        // Large files keep a Content-Length instead of chunked transfer.
        let big = get(addr, "/big.bin");
        assert_eq!(big.header("content-length"), Some("8388608"));
        assert_eq!(big.header("transfer-encoding"), None);
        assert_eq!(big.body.len(), 8 << 20);
        fs::remove_dir_all(&dir).ok();
    }

    #[test]
    fn head_has_headers_only_and_other_methods_are_refused() {
        let (addr, dir) = start("methods");
        let head = send(
            addr,
            "HEAD /index.html HTTP/1.1\r\nHost: localhost\r\nConnection: close\r\n\r\n",
        );
        assert_eq!(head.status, 200, "{head:?}");
        assert_eq!(head.header("content-length"), Some("9"));
        assert!(head.body.is_empty(), "{head:?}");

        for method in ["POST", "PUT", "DELETE", "OPTIONS"] {
            let refused = send(
                addr,
                &format!(
                    "{method} / HTTP/1.1\r\nHost: localhost\r\nContent-Length: 0\r\nConnection: close\r\n\r\n"
                ),
            );
            assert_eq!(refused.status, 405, "{method}: {refused:?}");
            assert_eq!(refused.header("allow"), Some("GET, HEAD"));
        }
        fs::remove_dir_all(&dir).ok();
    }

    #[test]
    fn nothing_outside_the_root_is_served() {
        let (addr, dir) = start("outside");
        assert_eq!(get(addr, "/missing.js").status, 404);
        for target in [
            "/../secret.txt",
            "/pkg/../../secret.txt",
            "/%2e%2e/secret.txt",
        ] {
            let reply = get(addr, target);
            assert_eq!(reply.status, 400, "{target}: {reply:?}");
            assert!(!String::from_utf8_lossy(&reply.body).contains("outside"));
        }
        #[cfg(unix)]
        assert_eq!(get(addr, "/leak.txt").status, 403);
        fs::remove_dir_all(&dir).ok();
    }

    #[test]
    fn a_client_leaving_early_does_not_stop_the_server() {
        let (addr, dir) = start("early-close");
        for read_some in [false, true] {
            let mut stream = TcpStream::connect(addr).unwrap();
            stream
                .write_all(b"GET /big.bin HTTP/1.1\r\nHost: localhost\r\n\r\n")
                .unwrap();
            if read_some {
                let mut first = [0u8; 64];
                stream.read_exact(&mut first).unwrap();
                assert!(first.starts_with(b"HTTP/1.1 200"));
            }
            drop(stream);
        }
        // Half a request, then gone.
        TcpStream::connect(addr)
            .unwrap()
            .write_all(b"GET /index")
            .unwrap();
        thread::sleep(Duration::from_millis(100));
        assert_eq!(get(addr, "/").status, 200);
        assert!(is_client_gone(&io::Error::from(io::ErrorKind::BrokenPipe)));
        assert!(is_client_gone(&io::Error::from(
            io::ErrorKind::ConnectionReset
        )));
        assert!(!is_client_gone(&io::Error::from(
            io::ErrorKind::PermissionDenied
        )));
        fs::remove_dir_all(&dir).ok();
    }

    #[test]
    fn keep_alive_serves_several_requests_on_one_connection() {
        let (addr, dir) = start("keep-alive");
        let mut stream = TcpStream::connect(addr).unwrap();
        stream
            .set_read_timeout(Some(Duration::from_secs(10)))
            .unwrap();
        stream
            .write_all(
                b"GET /app.js HTTP/1.1\r\nHost: localhost\r\n\r\n\
                  GET /index.html HTTP/1.1\r\nHost: localhost\r\nConnection: close\r\n\r\n",
            )
            .unwrap();
        let mut raw = String::new();
        stream.read_to_string(&mut raw).unwrap();
        assert_eq!(raw.matches("HTTP/1.1 200").count(), 2, "{raw}");
        assert!(
            raw.contains("export {};") && raw.ends_with("<p>hi</p>"),
            "{raw}"
        );
        fs::remove_dir_all(&dir).ok();
    }
}
