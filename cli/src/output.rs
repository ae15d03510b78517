//! Where a command's output goes: stdout (streamed; a reader that closes
//! early ends the command quietly) or a file written atomically (a
//! temporary file beside it, renamed into place only when the command
//! succeeded, removed otherwise).
//!
//! What `--output PATH` is decides how it is written, all checked when the
//! output is opened, before any work:
//!
//! - a regular file, or nothing yet in an existing directory: atomically,
//!   as above;
//! - a symbolic link: never replaced. Its chain of links is followed to
//!   the end and that end is written atomically when it is a regular file
//!   or does not exist yet (the link then points at the new file); a link
//!   to something else is treated as that thing;
//! - a link inside `/proc` (`/dev/stdout` → `/proc/self/fd/1`, `/dev/fd/N`,
//!   the kernel's "magic" links to open files), a device, a FIFO or a
//!   socket: written to directly, as it is (a rename would replace the
//!   device, pipe or link with a file). Such an output is not atomic: what
//!   a failed run wrote stays, as on stdout. A `/proc` link is opened for
//!   appending, so `> out.csv 2>&1` keeps stderr's lines too;
//! - a directory, or a path ending in `/`: refused (bad input), naming it.
//!
//! Interrupted (Ctrl-C, SIGTERM), the command removes the temporary of a
//! file being written before it ends ([`remove_temporary_on_interrupt`]):
//! a long run stopped by hand left a hidden file of hundreds of MB.

use std::fs::{self, File};
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// An output failure, already worded for the one line on stderr; `None`
/// when stdout's reader went away (not an error).
#[derive(Debug)]
pub struct OutputError(pub Option<String>);

impl OutputError {
    /// Classifies a write error on `what` ("stdout" or a file name).
    pub fn from_io(error: &io::Error, what: &str) -> Self {
        if error.kind() == io::ErrorKind::BrokenPipe {
            OutputError(None)
        } else {
            OutputError(Some(format!("writing to {what}: {error}")))
        }
    }
}

/// A buffered destination.
#[derive(Debug)]
pub enum Output {
    /// Standard output.
    Stdout(BufWriter<io::Stdout>),
    /// Something that is not a regular file, written to as it is.
    Device {
        writer: BufWriter<File>,
        target: PathBuf,
    },
    /// A temporary file that becomes `target` on [`Output::commit`].
    File {
        /// The temporary file being written.
        writer: BufWriter<File>,
        /// Its path.
        temporary: PathBuf,
        /// Where it goes when complete (the end of `given`'s links).
        target: PathBuf,
        /// The path as given, for messages.
        given: PathBuf,
    },
}

/// The temporary file being written, if any: what an interrupt removes.
static TEMPORARY: Mutex<Option<PathBuf>> = Mutex::new(None);

/// Notes `path` as the temporary being written (`None`: none any more).
fn note_temporary(path: Option<&Path>) {
    if let Ok(mut temporary) = TEMPORARY.lock() {
        *temporary = path.map(Path::to_path_buf);
    }
}

/// Installs the handler of Ctrl-C and SIGTERM: it removes the temporary
/// of an `--output` file being written, then ends the process with exit
/// code 130 (the shell's code for a run stopped by Ctrl-C). Called once, at
/// the start of `main`; where no handler can be installed, the command
/// runs without one.
pub fn remove_temporary_on_interrupt() {
    let _ = ctrlc::set_handler(|| {
        if let Ok(temporary) = TEMPORARY.lock() {
            if let Some(path) = temporary.as_ref() {
                let _ = fs::remove_file(path);
            }
        }
        std::process::exit(130);
    });
}

/// Most symbolic links followed from `--output` to a file: Linux's own
/// limit (`ELOOP` beyond it).
const MAX_LINKS: usize = 40;

/// What an `--output` path turned out to be.
#[derive(Debug, PartialEq)]
enum Destination {
    /// Written to directly: a device, FIFO or socket, or (`proc_link`) a
    /// `/proc` link to an open file.
    Special {
        /// Reached through a link inside `/proc`.
        proc_link: bool,
    },
    /// A directory: no file can be written there.
    Directory,
    /// A regular file, or nothing yet: written atomically at this path (the
    /// end of the chain of symbolic links, if the path was one).
    File(PathBuf),
}

/// True when `path` lies inside `/proc` once its directory is resolved:
/// there a symbolic link is the kernel's handle on an open file (a pipe, a
/// terminal, a deleted file), not a name a file can be renamed onto.
fn is_in_proc(path: &Path) -> bool {
    let directory = match path.parent() {
        Some(parent) if !parent.as_os_str().is_empty() => parent,
        _ => Path::new("."),
    };
    fs::canonicalize(directory).is_ok_and(|resolved| resolved.starts_with("/proc"))
}

/// Follows `given` through its symbolic links (without replacing any) to
/// what is finally there.
fn resolve(given: &Path) -> io::Result<Destination> {
    let mut current = given.to_path_buf();
    for _ in 0..=MAX_LINKS {
        let meta = match fs::symlink_metadata(&current) {
            Ok(meta) => meta,
            Err(e) if e.kind() == io::ErrorKind::NotFound => return Ok(Destination::File(current)),
            Err(e) => return Err(e),
        };
        let kind = meta.file_type();
        if kind.is_symlink() {
            if is_in_proc(&current) {
                return Ok(Destination::Special { proc_link: true });
            }
            let link = fs::read_link(&current)?;
            // A relative link is relative to the directory holding it.
            current = match current.parent() {
                Some(directory) if link.is_relative() => directory.join(link),
                _ => link,
            };
        } else if kind.is_dir() {
            return Ok(Destination::Directory);
        } else if kind.is_file() {
            return Ok(Destination::File(current));
        } else {
            return Ok(Destination::Special { proc_link: false });
        }
    }
    Err(io::Error::other(format!(
        "more than {MAX_LINKS} symbolic links in a chain"
    )))
}

/// True when the text of `path` ends in `/` (or `/.`, or is `.`/`..`):
/// a directory's name, even where no directory is.
fn ends_as_directory(path: &Path) -> bool {
    let text = path.as_os_str().as_encoded_bytes();
    text.ends_with(b"/")
        || text.ends_with(b"/.")
        || text.ends_with(b"/..")
        || text == b"."
        || text == b".."
}

impl Output {
    /// Stdout, or the file `path` (see the module's docs for links,
    /// devices and directories). A file's temporary is created now, so a
    /// path that cannot be written fails before any work; the error is
    /// worded for the one line on stderr, naming the path and why.
    pub fn open(path: Option<&Path>) -> Result<Self, String> {
        let Some(given) = path else {
            return Ok(Output::Stdout(BufWriter::with_capacity(
                1 << 16,
                io::stdout(),
            )));
        };
        let refuse = |why: String| format!("--output {}: {why}", given.display());
        if given.is_dir() {
            return Err(refuse("is a directory; give a file path".to_string()));
        }
        if ends_as_directory(given) {
            return Err(refuse(
                "ends in '/', which names a directory, but there is no directory there; give a file path"
                    .to_string(),
            ));
        }
        let destination = resolve(given).map_err(|e| refuse(format!("cannot write there: {e}")))?;
        let target = match destination {
            Destination::File(target) => target,
            // A link to a directory is a directory: refused above, unless
            // one appeared since.
            Destination::Directory => {
                return Err(refuse("is a directory; give a file path".to_string()))
            }
            Destination::Special { proc_link } => {
                let file = fs::OpenOptions::new()
                    .write(true)
                    .append(proc_link)
                    .open(given)
                    .map_err(|e| refuse(format!("cannot write there: {e}")))?;
                return Ok(Output::Device {
                    writer: BufWriter::with_capacity(1 << 16, file),
                    target: given.to_path_buf(),
                });
            }
        };
        let name = target
            .file_name()
            .ok_or_else(|| refuse("not a file name".to_string()))?;
        let mut temporary_name = std::ffi::OsString::from(".");
        temporary_name.push(name);
        temporary_name.push(format!(".{}.tmp", std::process::id()));
        let temporary = target.with_file_name(temporary_name);
        let file = File::create(&temporary)
            .map_err(|e| refuse(format!("cannot create a file there: {e}")))?;
        note_temporary(Some(&temporary));
        Ok(Output::File {
            writer: BufWriter::with_capacity(1 << 16, file),
            temporary,
            target,
            given: given.to_path_buf(),
        })
    }

    /// What this output is called in messages.
    pub fn name(&self) -> String {
        match self {
            Output::Stdout(_) => "stdout".to_string(),
            Output::File { given, .. } | Output::Device { target: given, .. } => {
                given.display().to_string()
            }
        }
    }

    /// Flushes and, for a file, syncs it and renames it into place.
    pub fn commit(self) -> Result<(), OutputError> {
        let name = self.name();
        match self {
            Output::Stdout(mut writer) => {
                writer.flush().map_err(|e| OutputError::from_io(&e, &name))
            }
            Output::Device { mut writer, .. } => {
                writer.flush().map_err(|e| OutputError::from_io(&e, &name))
            }
            Output::File {
                writer,
                temporary,
                target,
                ..
            } => {
                let result = (|| {
                    let file = writer.into_inner().map_err(|e| e.into_error())?;
                    file.sync_all()?;
                    drop(file);
                    fs::rename(&temporary, &target)
                })();
                note_temporary(None);
                result.map_err(|e| {
                    let _ = fs::remove_file(&temporary);
                    OutputError(Some(format!("writing to {name}: {e}")))
                })
            }
        }
    }

    /// Gives up: a file's temporary is removed, stdout keeps what it got.
    pub fn discard(self) {
        if let Output::File {
            writer, temporary, ..
        } = self
        {
            drop(writer.into_parts());
            let _ = fs::remove_file(&temporary);
            note_temporary(None);
        }
    }
}

impl Write for Output {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        match self {
            Output::Stdout(writer) => writer.write(buf),
            Output::File { writer, .. } | Output::Device { writer, .. } => writer.write(buf),
        }
    }

    fn flush(&mut self) -> io::Result<()> {
        match self {
            Output::Stdout(writer) => writer.flush(),
            Output::File { writer, .. } | Output::Device { writer, .. } => writer.flush(),
        }
    }
}
