//! Where a command's output goes: stdout (streamed; a reader that closes
//! early ends the command quietly) or a file written atomically (a
//! temporary file beside it, renamed into place only when the command
//! succeeded, removed otherwise).
//!
//! The temporary is created exclusively under a random name (tempfile):
//! nothing planted at a name it could have is followed or shared, and two
//! runs writing one file never write one temporary (a predictable name
//! with the PID was both). Its name says what it is,
//! `.NAME.forcetrack-XXXXXX.tmp` (NAME shortened to keep it within 255
//! bytes), for the one a SIGKILL leaves behind.
//!
//! What `--output PATH` is decides how it is written, all checked when the
//! output is opened, before any work:
//!
//! - nothing yet in an existing directory: atomically, as above, the new
//!   file's mode as any new file's (0666 less the umask);
//! - a regular file: atomically, the new file keeping the replaced one's
//!   mode, and its owner and group where the user may give them (root; a
//!   group the user is in); where the group could not be kept it gets no
//!   group permissions;
//! - a regular file with other hard links: a rename would split them (the
//!   name given would get the new content, the other names keep the old),
//!   so the finished temporary is copied into the file itself, which every
//!   link then shows. A failed run still leaves the file as it was, but the
//!   copy at the end is not atomic (a reader meanwhile sees part of it);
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
//! a long run stopped by hand left a hidden file of hundreds of MB. A
//! SIGKILL cannot be caught: its temporary stays, named as above.

use std::ffi::OsStr;
use std::fs::{self, File};
use std::io::{self, BufWriter, Seek, Write};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use tempfile::NamedTempFile;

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
        /// The temporary file being written (removed when dropped).
        writer: BufWriter<NamedTempFile>,
        /// Where it goes when complete (the end of `given`'s links).
        target: PathBuf,
        /// `target` opened for writing, when it has other hard links: copied
        /// into, not renamed onto.
        linked: Option<File>,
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

/// Installs the handler of SIGINT (Ctrl-C) and SIGTERM: it removes the
/// temporary of an `--output` file being written, then ends the process
/// with the shell's code for the signal, 128 + its number (130, 143).
/// Called once, at the start of `main`; where no handler can be installed,
/// the command runs without one.
pub fn remove_temporary_on_interrupt() {
    #[cfg(unix)]
    {
        use signal_hook::consts::{SIGINT, SIGTERM};
        let Ok(mut signals) = signal_hook::iterator::Signals::new([SIGINT, SIGTERM]) else {
            return;
        };
        std::thread::spawn(move || {
            if let Some(signal) = signals.forever().next() {
                if let Ok(temporary) = TEMPORARY.lock() {
                    if let Some(path) = temporary.as_ref() {
                        let _ = fs::remove_file(path);
                    }
                }
                std::process::exit(128 + signal);
            }
        });
    }
}

/// The longest file name most file systems take (Linux's `NAME_MAX`), bytes.
const NAME_MAX: usize = 255;

/// Around the target's name in its temporary's, and the random part's length.
const TEMPORARY_PREFIX: &str = ".";
const TEMPORARY_MARK: &str = ".forcetrack-";
const TEMPORARY_SUFFIX: &str = ".tmp";
const TEMPORARY_RANDOM: usize = 6;

/// The start of the temporary's name for a target called `name`:
/// `.NAME.forcetrack-`, NAME cut (at a character) so that the whole name,
/// random part and suffix included, stays within [`NAME_MAX`] bytes.
fn temporary_prefix(name: &OsStr) -> String {
    let room = NAME_MAX
        - TEMPORARY_PREFIX.len()
        - TEMPORARY_MARK.len()
        - TEMPORARY_RANDOM
        - TEMPORARY_SUFFIX.len();
    let name = name.to_string_lossy();
    let mut end = name.len().min(room);
    while !name.is_char_boundary(end) {
        end -= 1;
    }
    format!("{TEMPORARY_PREFIX}{}{TEMPORARY_MARK}", &name[..end])
}

/// An I/O error's own text, without the ` at path "…"` tempfile appends
/// (the temporary's random name: the message names the path given).
fn reason(error: &io::Error) -> String {
    let text = error.to_string();
    match (error.get_ref(), text.split_once(" at path \"")) {
        (Some(_), Some((reason, _))) => reason.to_string(),
        _ => text,
    }
}

/// Gives `file`, which replaces a file with metadata `replaced`, that
/// file's owner, group and mode as far as the user may (see the module's
/// docs): a rewrite does not make a 0600 file 0644.
#[cfg(unix)]
fn keep_owner_and_mode(file: &File, replaced: &fs::Metadata) -> io::Result<()> {
    use std::os::unix::fs::{fchown, MetadataExt, PermissionsExt};
    // One at a time: a user who may not give the file away may still set
    // its group. Neither is an error: the run is what was asked for.
    let _ = fchown(file, Some(replaced.uid()), None);
    let _ = fchown(file, None, Some(replaced.gid()));
    let mut mode = replaced.mode() & 0o777;
    if file.metadata()?.gid() != replaced.gid() {
        // Another group must not get the replaced group's access.
        mode &= !0o070;
    }
    file.set_permissions(fs::Permissions::from_mode(mode))
}

#[cfg(not(unix))]
fn keep_owner_and_mode(file: &File, replaced: &fs::Metadata) -> io::Result<()> {
    file.set_permissions(replaced.permissions())
}

/// The temporary for `target`, created exclusively beside it, with the
/// mode (and owner) the finished file should have; and `target` itself,
/// opened for writing (not truncated), when it is to be copied into (it
/// has other hard links): a file that cannot be written fails now.
fn create_temporary(target: &Path, name: &OsStr) -> io::Result<(NamedTempFile, Option<File>)> {
    let directory = match target.parent() {
        Some(parent) if !parent.as_os_str().is_empty() => parent,
        _ => Path::new("."),
    };
    let prefix = temporary_prefix(name);
    let mut builder = tempfile::Builder::new();
    builder
        .prefix(&prefix)
        .suffix(TEMPORARY_SUFFIX)
        .rand_bytes(TEMPORARY_RANDOM);
    let replaced = match fs::symlink_metadata(target) {
        Ok(meta) => Some(meta),
        Err(e) if e.kind() == io::ErrorKind::NotFound => None,
        Err(e) => return Err(e),
    };
    let linked = match &replaced {
        Some(meta) if has_other_links(meta) => {
            Some(fs::OpenOptions::new().write(true).open(target)?)
        }
        _ => None,
    };
    if replaced.is_none() {
        // As `File::create` would: 0666 less the umask.
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt;
            builder.permissions(fs::Permissions::from_mode(0o666));
        }
    }
    let temporary = builder.tempfile_in(directory)?;
    if let (Some(replaced), None) = (&replaced, &linked) {
        keep_owner_and_mode(temporary.as_file(), replaced)?;
    }
    Ok((temporary, linked))
}

/// True when the file of `meta` has more names than one.
fn has_other_links(meta: &fs::Metadata) -> bool {
    #[cfg(unix)]
    {
        use std::os::unix::fs::MetadataExt;
        meta.nlink() > 1
    }
    #[cfg(not(unix))]
    {
        let _ = meta;
        false
    }
}

/// Copies the finished `temporary` into `target` (a file with other hard
/// links, which a rename would split), then syncs it.
fn copy_into(temporary: &mut NamedTempFile, mut target: File) -> io::Result<()> {
    let file = temporary.as_file_mut();
    file.rewind()?;
    target.set_len(0)?;
    io::copy(file, &mut target)?;
    target.sync_all()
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
        let (temporary, linked) = create_temporary(&target, name)
            .map_err(|e| refuse(format!("cannot create a file there: {}", reason(&e))))?;
        note_temporary(Some(temporary.path()));
        Ok(Output::File {
            writer: BufWriter::with_capacity(1 << 16, temporary),
            target,
            linked,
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
                target,
                linked,
                ..
            } => {
                // The temporary is removed when dropped, on every path that
                // does not rename it.
                let result =
                    writer
                        .into_inner()
                        .map_err(|e| e.into_error())
                        .and_then(|mut temporary| match linked {
                            Some(file) => copy_into(&mut temporary, file),
                            None => {
                                temporary.as_file().sync_all()?;
                                temporary.persist(&target).map(drop).map_err(|e| e.error)
                            }
                        });
                note_temporary(None);
                result.map_err(|e| OutputError(Some(format!("writing to {name}: {}", reason(&e)))))
            }
        }
    }

    /// Gives up: a file's temporary is removed, stdout keeps what it got.
    pub fn discard(self) {
        if let Output::File { writer, .. } = self {
            // Not flushed: dropped, the temporary is removed.
            drop(writer.into_parts());
            note_temporary(None);
        }
    }
}

impl Write for Output {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        match self {
            Output::Stdout(writer) => writer.write(buf),
            Output::File { writer, .. } => writer.write(buf),
            Output::Device { writer, .. } => writer.write(buf),
        }
    }

    fn flush(&mut self) -> io::Result<()> {
        match self {
            Output::Stdout(writer) => writer.flush(),
            Output::File { writer, .. } => writer.flush(),
            Output::Device { writer, .. } => writer.flush(),
        }
    }
}
