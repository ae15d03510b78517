//! Where a command's output goes: stdout (streamed; a reader that closes
//! early ends the command quietly) or a file written atomically (a
//! temporary file beside it, renamed into place only when the command
//! succeeded, removed otherwise). A path that exists and is not a regular
//! file (`/dev/stdout`, a FIFO, `/dev/null`) is written to directly: a
//! rename would replace the device or pipe with a file.

use std::fs::{self, File};
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};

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
        /// Where it goes when complete.
        target: PathBuf,
    },
}

impl Output {
    /// Stdout, or a temporary file beside `path` (created now, so a path
    /// that cannot be written fails before any work).
    pub fn open(path: Option<&Path>) -> Result<Self, String> {
        let Some(target) = path else {
            return Ok(Output::Stdout(BufWriter::with_capacity(
                1 << 16,
                io::stdout(),
            )));
        };
        let special = fs::metadata(target).is_ok_and(|meta| !meta.is_file() && !meta.is_dir());
        if special {
            let file = fs::OpenOptions::new()
                .write(true)
                .open(target)
                .map_err(|e| format!("--output {}: cannot write there: {e}", target.display()))?;
            return Ok(Output::Device {
                writer: BufWriter::with_capacity(1 << 16, file),
                target: target.to_path_buf(),
            });
        }
        let name = target
            .file_name()
            .ok_or_else(|| format!("--output {}: not a file name", target.display()))?;
        let mut temporary_name = std::ffi::OsString::from(".");
        temporary_name.push(name);
        temporary_name.push(format!(".{}.tmp", std::process::id()));
        let temporary = target.with_file_name(temporary_name);
        let file = File::create(&temporary).map_err(|e| {
            format!(
                "--output {}: cannot create a file there: {e}",
                target.display()
            )
        })?;
        Ok(Output::File {
            writer: BufWriter::with_capacity(1 << 16, file),
            temporary,
            target: target.to_path_buf(),
        })
    }

    /// What this output is called in messages.
    pub fn name(&self) -> String {
        match self {
            Output::Stdout(_) => "stdout".to_string(),
            Output::File { target, .. } | Output::Device { target, .. } => {
                target.display().to_string()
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
            } => {
                let result = (|| {
                    let file = writer.into_inner().map_err(|e| e.into_error())?;
                    file.sync_all()?;
                    drop(file);
                    fs::rename(&temporary, &target)
                })();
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
