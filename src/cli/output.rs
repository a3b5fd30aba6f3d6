//! Where a command's results go: standard output, or a file named by `-o`/`--out`, written so
//! that nothing a user owns is destroyed and nothing is left half-written.
//!
//! A file target ([`Target::new`]) is looked at before any work: symbolic links are followed to
//! the name they lead to (the links stay links), and then
//! - a regular file, or a name that does not exist yet, is written to a new, uniquely named
//!   temporary file in the same directory (`.NAME.XXXXXX.bolt-tmp`, created exclusively, so
//!   concurrent runs never share one), flushed to disk, and renamed over the target only when
//!   everything succeeded; a replaced file keeps its permissions. On any failure — an error, a
//!   panic, a signal (see [`super::interrupt`]) — the temporary file is removed and the target is
//!   as it was;
//! - anything else that opens for writing (a FIFO, a device such as `/dev/null`), and any file
//!   under `/dev` or `/proc` (`/dev/stdout` may be a file opened for appending), is written
//!   straight into, as a shell redirection does: renaming over it would replace the node itself.
//!   What was written before a failure stays written there;
//! - a directory, or a name in a directory that does not exist, is an error.
//!
//! A closed standard output (`bolt … | head`) is the reader's choice. Where the exit code is a
//! verdict (`check`, `eval`) the command writes through [`stdout_to_the_end`], which drops what
//! is written after the reader left, so that it still finishes and its exit code is the one it
//! would have had; the other commands write through [`stdout`] and stop at the first failed
//! write, which `main` ends quietly (exit code 0).
//!
//! Every writer is buffered; the caller's closure writes into `&mut dyn Write` and returns its
//! own errors, which become errors naming the file.

use std::fs::{OpenOptions, Permissions};
use std::io::{self, BufWriter, StdoutLock, Write};
use std::os::unix::fs::PermissionsExt;
use std::path::{Path, PathBuf};

use anyhow::{Context, bail};

use super::interrupt::Interrupt;

/// Links followed before giving up (Linux's own limit).
const MAX_LINKS: usize = 40;

/// Where results go: standard output or a file.
pub enum Sink {
    /// Standard output ([`stdout`]).
    Stdout,
    /// A file, see [`Target`].
    File(Target),
}

impl Sink {
    /// Standard output for `None`, else the checked file target.
    pub fn new(path: Option<&Path>) -> anyhow::Result<Sink> {
        Ok(match path {
            None => Sink::Stdout,
            Some(p) => Sink::File(Target::new(p)?),
        })
    }

    /// Run `body` on a buffered writer into the sink, see the module documentation.
    pub fn write(
        &self,
        interrupt: &Interrupt,
        body: impl FnOnce(&mut dyn Write) -> anyhow::Result<()>,
    ) -> anyhow::Result<()> {
        match self {
            Sink::Stdout => {
                let mut out = BufWriter::new(stdout());
                body(&mut out)?;
                out.flush()?;
                Ok(())
            }
            Sink::File(target) => target.write(interrupt, body),
        }
    }
}

/// A file to write, checked and resolved.
pub struct Target {
    /// The name as given, for messages.
    shown: PathBuf,
    kind: Kind,
}

enum Kind {
    /// Write a temporary file beside `path` and rename it over `path`.
    Replace {
        path: PathBuf,
        /// Those of the file replaced, if there is one.
        permissions: Option<Permissions>,
    },
    /// Open `path` and write into it.
    Straight(PathBuf),
}

impl Target {
    /// Check that `path` can be written and decide how (see the module documentation).
    pub fn new(path: &Path) -> anyhow::Result<Target> {
        let shown = path.to_owned();
        let kind = match std::fs::metadata(path) {
            Ok(m) if m.is_dir() => bail!("{}: is a directory, not a file", path.display()),
            // `/dev/stdout`, `/dev/fd/N`, `/proc/self/fd/N` name an open file of the process
            // (perhaps one opened for appending): it is written into, never replaced.
            Ok(m) if m.is_file() && !is_process_file(path) => Kind::Replace {
                path: std::fs::canonicalize(path).with_context(|| path.display().to_string())?,
                permissions: Some(m.permissions()),
            },
            Ok(_) => Kind::Straight(path.to_owned()),
            Err(e) if e.kind() == io::ErrorKind::NotFound => {
                // A missing name, or a link to one: the file is created where the links lead.
                let resolved = follow_links(path).with_context(|| path.display().to_string())?;
                let dir = parent(&resolved);
                if !dir.is_dir() {
                    bail!(
                        "{}: the directory {} does not exist",
                        path.display(),
                        dir.display()
                    );
                }
                if resolved.file_name().is_none() {
                    bail!("{}: not a file name", path.display());
                }
                Kind::Replace {
                    path: resolved,
                    permissions: None,
                }
            }
            Err(e) => return Err(e).with_context(|| path.display().to_string()),
        };
        Ok(Target { shown, kind })
    }

    /// Run `body` on a buffered writer into the file, see the module documentation.
    pub fn write(
        &self,
        interrupt: &Interrupt,
        body: impl FnOnce(&mut dyn Write) -> anyhow::Result<()>,
    ) -> anyhow::Result<()> {
        self.write_inner(interrupt, body)
            .with_context(|| format!("writing {}", self.shown.display()))
    }

    fn write_inner(
        &self,
        interrupt: &Interrupt,
        body: impl FnOnce(&mut dyn Write) -> anyhow::Result<()>,
    ) -> anyhow::Result<()> {
        match &self.kind {
            Kind::Straight(path) => {
                // Appending: a file behind /dev/stdout may be one opened with `>>`.
                let file = OpenOptions::new().append(true).open(path)?;
                let mut out = BufWriter::new(file);
                body(&mut out)?;
                out.flush()?;
            }
            Kind::Replace { path, permissions } => {
                let name = path.file_name().unwrap_or(path.as_os_str());
                let mode = permissions
                    .clone()
                    .unwrap_or_else(|| Permissions::from_mode(0o666));
                let mut temp = interrupt.temp_file(parent(path), name, mode)?;
                let file = temp.file()?;
                if let Some(p) = permissions {
                    // Creation applied the umask; the replaced file's bits are kept exactly.
                    file.set_permissions(p.clone())?;
                }
                let mut out = BufWriter::new(&mut *file);
                body(&mut out)?;
                out.flush()?;
                drop(out);
                file.sync_all()?;
                temp.persist(path)?;
            }
        }
        Ok(())
    }
}

/// The directory of `path` (`.` for a bare name).
fn parent(path: &Path) -> &Path {
    match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    }
}

/// Whether `path` is under `/dev` or `/proc` (devices and the process's own open files).
fn is_process_file(path: &Path) -> bool {
    let absolute = std::path::absolute(path).unwrap_or_else(|_| path.to_owned());
    absolute.starts_with("/dev") || absolute.starts_with("/proc")
}

/// `path` with every symbolic link at its end followed (the result may not exist: a link may
/// name a file still to be written).
fn follow_links(path: &Path) -> io::Result<PathBuf> {
    let mut current = path.to_owned();
    for _ in 0..MAX_LINKS {
        match std::fs::symlink_metadata(&current) {
            Ok(m) if m.file_type().is_symlink() => {
                let next = std::fs::read_link(&current)?;
                current = if next.is_absolute() {
                    next
                } else {
                    parent(&current).join(next)
                };
            }
            _ => return Ok(current),
        }
    }
    Err(io::Error::other("too many levels of symbolic links"))
}

/// Standard output, locked; a closed pipe is an error of kind `BrokenPipe`.
pub fn stdout() -> StdoutLock<'static> {
    io::stdout().lock()
}

/// Standard output, locked, whose writes succeed, dropped, once the reader has left: for a
/// command whose exit code must not depend on the reader.
pub fn stdout_to_the_end() -> ClosedPipeOk<StdoutLock<'static>> {
    ClosedPipeOk(io::stdout().lock())
}

/// A writer whose writes succeed, doing nothing, once the reading end of a pipe was closed.
pub struct ClosedPipeOk<W>(W);

impl<W: Write> Write for ClosedPipeOk<W> {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        match self.0.write(buf) {
            Err(e) if e.kind() == io::ErrorKind::BrokenPipe => Ok(buf.len()),
            other => other,
        }
    }

    fn flush(&mut self) -> io::Result<()> {
        match self.0.flush() {
            Err(e) if e.kind() == io::ErrorKind::BrokenPipe => Ok(()),
            other => other,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::os::unix::fs::FileTypeExt;

    fn write(path: &Path, text: &str) -> anyhow::Result<()> {
        Sink::new(Some(path))?.write(&Interrupt::default(), |w| {
            w.write_all(text.as_bytes())?;
            Ok(())
        })
    }

    fn names(dir: &Path) -> Vec<String> {
        let mut v: Vec<String> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }

    #[test]
    fn a_new_file_is_created_and_a_regular_one_replaced_keeping_its_mode() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("r.dot");
        write(&p, "one").unwrap();
        assert_eq!(std::fs::read_to_string(&p).unwrap(), "one");
        std::fs::set_permissions(&p, Permissions::from_mode(0o640)).unwrap();
        write(&p, "two").unwrap();
        assert_eq!(std::fs::read_to_string(&p).unwrap(), "two");
        let mode = std::fs::metadata(&p).unwrap().permissions().mode() & 0o777;
        assert_eq!(mode, 0o640);
        assert_eq!(names(dir.path()), ["r.dot"]);
    }

    #[test]
    fn a_failing_body_leaves_the_target_and_no_temporary_file() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("r.dot");
        std::fs::write(&p, "kept").unwrap();
        let r = Sink::new(Some(&p))
            .unwrap()
            .write(&Interrupt::default(), |w| {
                w.write_all(b"half")?;
                bail!("the translation failed")
            });
        assert!(r.is_err());
        assert_eq!(std::fs::read_to_string(&p).unwrap(), "kept");
        assert_eq!(names(dir.path()), ["r.dot"]);
    }

    #[test]
    fn a_symlink_stays_a_link_to_the_new_contents() {
        let dir = tempfile::tempdir().unwrap();
        let target = dir.path().join("target.dot");
        std::fs::write(&target, "old").unwrap();
        let link = dir.path().join("l");
        std::os::unix::fs::symlink("target.dot", &link).unwrap();
        write(&link, "new").unwrap();
        assert!(
            std::fs::symlink_metadata(&link)
                .unwrap()
                .file_type()
                .is_symlink()
        );
        assert_eq!(std::fs::read_to_string(&target).unwrap(), "new");
        // A dangling link creates the file it names.
        let dangling = dir.path().join("d");
        std::os::unix::fs::symlink("made.dot", &dangling).unwrap();
        write(&dangling, "made").unwrap();
        assert!(
            std::fs::symlink_metadata(&dangling)
                .unwrap()
                .file_type()
                .is_symlink()
        );
        assert_eq!(
            std::fs::read_to_string(dir.path().join("made.dot")).unwrap(),
            "made"
        );
    }

    #[test]
    fn a_fifo_is_written_into_and_stays_a_fifo() {
        let dir = tempfile::tempdir().unwrap();
        let fifo = dir.path().join("f");
        let made = std::process::Command::new("mkfifo")
            .arg(&fifo)
            .status()
            .unwrap();
        assert!(made.success());
        let reader = {
            let fifo = fifo.clone();
            std::thread::spawn(move || std::fs::read_to_string(fifo).unwrap())
        };
        write(&fifo, "through").unwrap();
        assert_eq!(reader.join().unwrap(), "through");
        assert!(std::fs::metadata(&fifo).unwrap().file_type().is_fifo());
        assert_eq!(names(dir.path()), ["f"]);
    }

    #[test]
    fn a_directory_or_a_missing_directory_is_refused_before_any_work() {
        let dir = tempfile::tempdir().unwrap();
        let e = Sink::new(Some(dir.path())).err().unwrap();
        assert!(e.to_string().contains("is a directory"), "{e}");
        let e = Sink::new(Some(&dir.path().join("no/x.dot"))).err().unwrap();
        assert!(e.to_string().contains("does not exist"), "{e}");
        assert!(names(dir.path()).is_empty());
    }

    #[test]
    fn devices_and_the_process_files_are_written_into() {
        // Only the decision is looked at: nothing is written to the machine's devices.
        for path in ["/dev/null", "/dev/stdout", "/dev/stderr", "/proc/self/fd/2"] {
            let target = Target::new(Path::new(path)).unwrap();
            assert!(matches!(target.kind, Kind::Straight(_)), "{path}");
        }
    }

    #[test]
    fn a_closed_pipe_is_not_an_error() {
        struct Closed;
        impl Write for Closed {
            fn write(&mut self, _: &[u8]) -> io::Result<usize> {
                Err(io::ErrorKind::BrokenPipe.into())
            }
            fn flush(&mut self) -> io::Result<()> {
                Err(io::ErrorKind::BrokenPipe.into())
            }
        }
        let mut w = ClosedPipeOk(Closed);
        assert!(w.write_all(b"verdict").is_ok());
        assert!(w.flush().is_ok());
        struct Full;
        impl Write for Full {
            fn write(&mut self, _: &[u8]) -> io::Result<usize> {
                Err(io::Error::from_raw_os_error(28))
            }
            fn flush(&mut self) -> io::Result<()> {
                Ok(())
            }
        }
        assert!(ClosedPipeOk(Full).write_all(b"x").is_err());
    }
}
