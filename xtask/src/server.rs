//! A tiny static file server for `www/`, std only: GET and HEAD only, one
//! request per connection (`Connection: close`), one thread per connection,
//! no path may leave the served directory. Enough for a local demo and the
//! browser tests; not meant to face a network. Still, a request that never
//! completes is cut off ([`REQUEST_DEADLINE`]), a malformed one (bare LF
//! line ends, an empty or odd request line) gets a 400, and a failed
//! `accept()` (out of file descriptors) is retried after a growing pause,
//! not at once in a loop that would spin a core.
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
use std::time::{Duration, Instant};

use crate::TaskResult;

/// Requests larger than this (headers included) are refused.
const MAX_REQUEST_BYTES: usize = 16 * 1024;

/// The whole request head must arrive within this of the connection being
/// accepted (a browser sends it at once; a client trickling bytes held a
/// thread for as long as it liked), else 408.
pub const REQUEST_DEADLINE: Duration = Duration::from_secs(10);

/// Longest wait for one write of the reply to a client that does not read.
const WRITE_TIMEOUT: Duration = Duration::from_secs(10);

/// The pauses after failed `accept()`s in a row: doubling from the first
/// to the last. Out of file descriptors, the connection stays queued and
/// the next `accept()` fails at once.
const ACCEPT_PAUSE_FIRST: Duration = Duration::from_millis(10);
const ACCEPT_PAUSE_LAST: Duration = Duration::from_secs(1);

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
    let mut pause: Option<Duration> = None;
    for stream in listener.incoming() {
        let stream = match stream {
            Ok(stream) => {
                pause = None;
                stream
            }
            Err(e) => {
                if pause.is_none() {
                    eprintln!(
                        "serve: accepting a connection failed ({e}); retrying, pausing up to {} s between tries",
                        ACCEPT_PAUSE_LAST.as_secs()
                    );
                }
                let next =
                    pause.map_or(ACCEPT_PAUSE_FIRST, |last| (last * 2).min(ACCEPT_PAUSE_LAST));
                pause = Some(next);
                thread::sleep(next);
                continue;
            }
        };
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
    stream.set_write_timeout(Some(WRITE_TIMEOUT))?;
    let head = match read_request_head(&mut stream, Instant::now() + REQUEST_DEADLINE)? {
        Head::Complete(head) => head,
        Head::Malformed => return respond(&mut stream, 400, "text/plain", b"bad request\n", true),
        Head::TooSlow => {
            return respond(&mut stream, 408, "text/plain", b"request too slow\n", true)
        }
    };
    let Some((method, target)) = request_line(&head) else {
        return respond(&mut stream, 400, "text/plain", b"bad request line\n", true);
    };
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

/// What [`read_request_head`] got.
enum Head {
    /// Up to the blank line ending the headers.
    Complete(String),
    /// Closed early, too long, not UTF-8, or a line ended by a bare LF.
    Malformed,
    /// Not complete by the deadline.
    TooSlow,
}

/// Reads up to the blank line ending the headers, by `deadline`.
fn read_request_head(stream: &mut TcpStream, deadline: Instant) -> io::Result<Head> {
    let mut buffer = Vec::with_capacity(1024);
    let mut chunk = [0u8; 1024];
    while !buffer.windows(4).any(|w| w == b"\r\n\r\n") {
        let left = deadline.saturating_duration_since(Instant::now());
        if left.is_zero() {
            return Ok(Head::TooSlow);
        }
        stream.set_read_timeout(Some(left))?;
        let read = match stream.read(&mut chunk) {
            Ok(read) => read,
            Err(e)
                if matches!(
                    e.kind(),
                    io::ErrorKind::WouldBlock | io::ErrorKind::TimedOut
                ) =>
            {
                return Ok(Head::TooSlow)
            }
            Err(e) => return Err(e),
        };
        if read == 0 || buffer.len() + read > MAX_REQUEST_BYTES {
            return Ok(Head::Malformed);
        }
        let start = buffer.len();
        buffer.extend_from_slice(&chunk[..read]);
        // HTTP/1.1 lines end in CRLF; a bare LF is refused (RFC 9112 §2.2
        // allows either), not waited on for a CRLF CRLF that never comes.
        let bare_lf =
            (start..buffer.len()).any(|i| buffer[i] == b'\n' && (i == 0 || buffer[i - 1] != b'\r'));
        if bare_lf {
            return Ok(Head::Malformed);
        }
    }
    Ok(String::from_utf8(buffer).map_or(Head::Malformed, Head::Complete))
}

/// The method and target of `head`'s request line, `METHOD SP TARGET SP
/// HTTP/1.x`; `None` for anything else (an empty line among them).
fn request_line(head: &str) -> Option<(&str, &str)> {
    let line = head.split("\r\n").next()?;
    let mut parts = line.split(' ');
    let (method, target, version) = (parts.next()?, parts.next()?, parts.next()?);
    let well_formed = parts.next().is_none()
        && !method.is_empty()
        && !target.is_empty()
        && version.starts_with("HTTP/1.");
    well_formed.then_some((method, target))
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
        405 => "Method Not Allowed",
        408 => "Request Timeout",
        _ => "Error",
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

    /// A server of `root` on a free port, in a thread: its address.
    fn start(root: PathBuf) -> SocketAddr {
        let listener = bind(0).unwrap();
        let addr = listener.local_addr().unwrap();
        thread::spawn(move || serve_forever(listener, root));
        addr
    }

    /// Sends `request` and reads the reply until the server closes, for at
    /// most 5 s: `Err` when no whole reply came by then.
    fn exchange(addr: SocketAddr, request: &[u8]) -> Result<String, String> {
        let mut stream = TcpStream::connect(addr).unwrap();
        stream
            .set_read_timeout(Some(Duration::from_secs(5)))
            .unwrap();
        stream.write_all(request).unwrap();
        let mut reply = Vec::new();
        match stream.read_to_end(&mut reply) {
            Ok(_) => Ok(String::from_utf8_lossy(&reply).into_owned()),
            Err(e) => Err(format!("{e} after {:?}", String::from_utf8_lossy(&reply))),
        }
    }

    /// Bare-LF line ends and empty or odd request lines get a 400 at once
    /// (a bare LF got no reply until the read timed out; an empty request
    /// line got a 405).
    #[test]
    fn malformed_requests_get_a_400_at_once() {
        let addr = start(std::env::temp_dir());
        for request in [
            &b"GET / HTTP/1.1\n\n"[..],
            b"GET / HTTP/1.1\nHost: x\n\n",
            b"GET / HTTP/1.1\r\nHost: x\n\r\n",
            b"\n",
            b"\r\n\r\n",
            b"\r\nGET / HTTP/1.1\r\n\r\n",
            b"GET /\r\n\r\n",
            b"GET  / HTTP/1.1\r\n\r\n",
            b"GET / HTTP/1.1 x\r\n\r\n",
            b"GET / SPDY/3\r\n\r\n",
        ] {
            let shown = String::from_utf8_lossy(request);
            let reply = exchange(addr, request).unwrap_or_else(|e| panic!("{shown:?}: {e}"));
            assert!(reply.starts_with("HTTP/1.1 400"), "{shown:?}: {reply}");
        }
    }

    /// A request head that never completes is cut off at the deadline
    /// after the connection was accepted, whether the client goes silent (a
    /// 408) or trickles bytes (each read used to get its own 10 s, so a
    /// byte every second held the thread for good).
    #[test]
    fn a_request_that_never_completes_is_cut_off_at_the_deadline() {
        let addr = start(std::env::temp_dir());
        let silent = thread::spawn(move || {
            let started = Instant::now();
            let reply = exchange_slowly(addr, b"GET / HTTP/1.1\r\nHost: x\r\n", None);
            (reply, started.elapsed())
        });
        let started = Instant::now();
        let trickled = exchange_slowly(addr, b"GET / HTTP/1.1\r\n", Some(b"X: y\r\n"));
        let elapsed = started.elapsed();
        let bound = REQUEST_DEADLINE + Duration::from_secs(3);
        assert!(
            elapsed < bound,
            "a trickling client still connected after {elapsed:?}"
        );
        // The last line may cross the server's close: then its reply is
        // lost to the reset; whatever came must be the 408.
        assert!(
            trickled.is_empty() || trickled.starts_with("HTTP/1.1 408"),
            "{trickled}"
        );
        let (reply, elapsed) = silent.join().unwrap();
        assert!(
            elapsed < bound,
            "a silent client still connected after {elapsed:?}"
        );
        assert!(reply.starts_with("HTTP/1.1 408"), "{reply:?}");
    }

    /// Sends `start`, then `trickle` every 200 ms (if any), until the
    /// server replies or closes, for at most [`REQUEST_DEADLINE`] + 3 s;
    /// what it replied.
    fn exchange_slowly(addr: SocketAddr, start: &[u8], trickle: Option<&[u8]>) -> String {
        let mut stream = TcpStream::connect(addr).unwrap();
        stream
            .set_read_timeout(Some(Duration::from_millis(200)))
            .unwrap();
        stream.write_all(start).unwrap();
        let began = Instant::now();
        let mut reply = Vec::new();
        let mut chunk = [0u8; 1024];
        while began.elapsed() < REQUEST_DEADLINE + Duration::from_secs(3) {
            match stream.read(&mut chunk) {
                Ok(0) => break,
                Ok(read) => reply.extend_from_slice(&chunk[..read]),
                Err(e) if e.kind() == io::ErrorKind::WouldBlock => {}
                Err(_) => break,
            }
            if let Some(bytes) = trickle {
                if stream.write_all(bytes).is_err() {
                    break;
                }
            }
        }
        String::from_utf8_lossy(&reply).into_owned()
    }

    /// Not a check by itself: the server that
    /// `failed_accepts_pause_instead_of_spinning` runs in a process of its
    /// own (its file-descriptor limit is lowered), printing its port.
    #[test]
    #[ignore = "run by failed_accepts_pause_instead_of_spinning, in a child process"]
    fn serve_in_a_child_process() {
        let listener = bind(0).unwrap();
        println!("port {}", listener.local_addr().unwrap().port());
        serve_forever(listener, std::env::temp_dir());
    }

    /// User and system CPU time of process `pid` so far, in clock ticks.
    fn cpu_ticks(pid: u32) -> u64 {
        let stat = fs::read_to_string(format!("/proc/{pid}/stat")).unwrap();
        // After the command name's closing parenthesis: fields 3 on; utime
        // and stime are fields 14 and 15 (proc(5)).
        let fields: Vec<&str> = stat
            .rsplit_once(')')
            .unwrap()
            .1
            .split_whitespace()
            .collect();
        fields[11].parse::<u64>().unwrap() + fields[12].parse::<u64>().unwrap()
    }

    /// Out of file descriptors, `accept()` fails at once again and again
    /// (the connection stays queued): the server pauses between tries
    /// instead of spinning a core. A server whose limit leaves room for one
    /// connection is sent four; its CPU time over the next second is
    /// measured (the old loop used a whole core).
    #[test]
    fn failed_accepts_pause_instead_of_spinning() {
        use std::io::BufRead;
        use std::process::{Command, Stdio};
        if Command::new("prlimit").arg("--version").output().is_err() {
            eprintln!("skipped: no `prlimit` (util-linux) to lower a process's limit");
            return;
        }
        let mut child = Command::new(std::env::current_exe().unwrap())
            .args([
                "--ignored",
                "--exact",
                "server::tests::serve_in_a_child_process",
                "--nocapture",
            ])
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        let pid = child.id();
        let port: u16 = io::BufReader::new(child.stdout.take().unwrap())
            .lines()
            .map_while(Result::ok)
            .find_map(|line| line.strip_prefix("port ").map(str::to_string))
            .expect("the child's port")
            .parse()
            .unwrap();
        let open = fs::read_dir(format!("/proc/{pid}/fd")).unwrap().count();
        let limit = format!("--nofile={}:{}", open + 1, open + 1);
        let lowered = Command::new("prlimit")
            .args(["--pid", &pid.to_string(), &limit])
            .status()
            .unwrap();
        assert!(lowered.success(), "prlimit {limit}");
        let clients: Vec<TcpStream> = (0..4)
            .map(|_| TcpStream::connect(("127.0.0.1", port)).unwrap())
            .collect();
        thread::sleep(Duration::from_millis(300));
        let before = cpu_ticks(pid);
        thread::sleep(Duration::from_secs(1));
        let used = cpu_ticks(pid) - before;
        child.kill().unwrap();
        let output = child.wait_with_output().unwrap();
        drop(clients);
        // Clock ticks are 1/100 s on Linux: 5 is 5 % of a core (pausing, it
        // used none; the old loop used 20 with the machine's two cores
        // loaded 4×, a whole core when idle).
        assert!(used < 5, "{used} ticks of CPU in 1 s while accept() failed");
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert!(
            stderr.contains("serve: accepting a connection failed"),
            "accept() never failed: {stderr}"
        );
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
