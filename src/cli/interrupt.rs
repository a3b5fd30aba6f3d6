//! Ctrl-C and termination signals: what a command leaves behind when it is stopped early.
//!
//! [`Interrupt::install`] starts one thread that waits for SIGINT, SIGTERM and SIGHUP (through
//! the `signal-hook` crate, so no work happens inside a signal handler). A command that can stop
//! between units of work (`train` after an episode, `scale` after a member) calls
//! [`Interrupt::finish_work_on_first`]: the first Ctrl-C then only raises a flag, read with
//! [`Interrupt::requested`], and the command writes what it has and exits with 130. Any other
//! signal, a second Ctrl-C, or a Ctrl-C in any other command stops the process at once with exit
//! code 128 + the signal's number (130 for Ctrl-C), after killing the child processes and removing
//! the temporary files held here ([`HeldChild`], [`HeldFile`]).
//!
//! Invariants: a temporary file is registered for as long as it exists under its temporary name,
//! a child for as long as it has not been reaped; creating, renaming and removing those files and
//! spawning and reaping those children all happen under one lock, which the stopping thread takes
//! and keeps until the process has exited, so nothing is created, renamed or reaped between the
//! clean-up and the exit (and no reaped child's process id, free for reuse, is ever killed).
//! Children run in their own process group, so a Ctrl-C typed at a terminal reaches only bolt,
//! which decides what happens to them. Costs: one idle thread; one lock per file written and per
//! look at a running child.

use std::collections::BTreeMap;
use std::ffi::OsString;
use std::fs::{File, Permissions};
use std::io;
use std::os::unix::process::CommandExt;
use std::path::{Path, PathBuf};
use std::process::{Child, ChildStderr, ChildStdout, Command, ExitStatus};
use std::sync::atomic::{AtomicBool, AtomicU32, Ordering};
use std::sync::{Arc, Mutex, MutexGuard, PoisonError};

use signal_hook::consts::{SIGHUP, SIGINT, SIGTERM};
use signal_hook::iterator::Signals;

/// The exit code of a run stopped by Ctrl-C (128 + SIGINT), whether it wrote what it had or not.
pub const INTERRUPTED: u8 = 130;

/// How the process reacts to Ctrl-C, and what it must undo when stopped. Cloning shares it.
#[derive(Clone, Default)]
pub struct Interrupt {
    shared: Arc<Shared>,
}

#[derive(Default)]
struct Shared {
    /// Ctrl-Cs received.
    interrupts: AtomicU32,
    /// The first Ctrl-C lets the command finish its current unit of work.
    patient: AtomicBool,
    held: Mutex<Held>,
}

/// What must not outlive the process, by registration number.
#[derive(Default)]
struct Held {
    next: u64,
    files: BTreeMap<u64, PathBuf>,
    children: BTreeMap<u64, Child>,
}

impl Held {
    fn key(&mut self) -> u64 {
        self.next += 1;
        self.next
    }
}

impl Shared {
    fn lock(&self) -> MutexGuard<'_, Held> {
        // A panic while the lock was held leaves consistent maps (each change is one insert or
        // remove), so a poisoned lock is still usable.
        self.held.lock().unwrap_or_else(PoisonError::into_inner)
    }

    fn on_signal(&self, signal: i32) {
        if signal == SIGINT {
            let count = self.interrupts.fetch_add(1, Ordering::SeqCst) + 1;
            if count == 1 && self.patient.load(Ordering::SeqCst) {
                eprintln!(
                    "\ninterrupted: finishing the work in progress, then writing what is done \
                     (Ctrl-C again to stop at once)"
                );
                return;
            }
        }
        self.stop(128 + signal)
    }

    /// Kill the children, remove the temporary files and exit, keeping the lock to the end.
    fn stop(&self, code: i32) -> ! {
        let mut held = self.lock();
        for child in held.children.values_mut() {
            // Killing a child that already exited does nothing; `wait` reaps it.
            let _ = child.kill();
            let _ = child.wait();
        }
        for path in held.files.values() {
            let _ = std::fs::remove_file(path);
        }
        eprintln!("interrupted: stopped");
        std::process::exit(code)
    }
}

impl Interrupt {
    /// Watch for SIGINT, SIGTERM and SIGHUP on a thread of its own for the rest of the process.
    pub fn install() -> io::Result<Interrupt> {
        let interrupt = Interrupt::default();
        let mut signals = Signals::new([SIGINT, SIGTERM, SIGHUP])?;
        let shared = Arc::clone(&interrupt.shared);
        std::thread::Builder::new()
            .name("bolt-signals".to_owned())
            .spawn(move || {
                for signal in signals.forever() {
                    shared.on_signal(signal);
                }
            })?;
        Ok(interrupt)
    }

    /// From now on the first Ctrl-C only raises [`Interrupt::requested`]; the second stops.
    pub fn finish_work_on_first(&self) {
        self.shared.patient.store(true, Ordering::SeqCst);
    }

    /// Whether Ctrl-C was pressed (only ever seen by a command that asked to finish its work).
    pub fn requested(&self) -> bool {
        self.shared.interrupts.load(Ordering::SeqCst) > 0
    }

    /// Create a temporary file `.NAME.XXXXXX.bolt-tmp` in `dir` (a new, unique name, created
    /// exclusively) with `permissions` (less the umask), removed unless it is persisted.
    pub fn temp_file(
        &self,
        dir: &Path,
        name: &std::ffi::OsStr,
        permissions: Permissions,
    ) -> io::Result<HeldFile> {
        let mut prefix = OsString::from(".");
        prefix.push(name);
        prefix.push(".");
        let mut held = self.shared.lock();
        let file = tempfile::Builder::new()
            .prefix(&prefix)
            .suffix(".bolt-tmp")
            .permissions(permissions)
            .tempfile_in(dir)?;
        let key = held.key();
        held.files.insert(key, file.path().to_owned());
        Ok(HeldFile {
            file: Some(file),
            key,
            interrupt: self.clone(),
        })
    }

    /// Spawn `command` in its own process group; the child is killed if the process is stopped,
    /// or when the returned handle is dropped while it runs.
    pub fn spawn(&self, command: &mut Command) -> io::Result<HeldChild> {
        command.process_group(0);
        let mut held = self.shared.lock();
        let mut child = command.spawn()?;
        let (stdout, stderr) = (child.stdout.take(), child.stderr.take());
        let key = held.key();
        held.children.insert(key, child);
        Ok(HeldChild {
            stdout,
            stderr,
            key,
            interrupt: self.clone(),
        })
    }
}

/// A temporary file that is removed unless [`HeldFile::persist`] renames it into place.
pub struct HeldFile {
    /// `Some` until persisted.
    file: Option<tempfile::NamedTempFile>,
    key: u64,
    interrupt: Interrupt,
}

impl HeldFile {
    /// Where the file is, for writers that open it by name.
    pub fn path(&self) -> io::Result<&Path> {
        self.file
            .as_ref()
            .map(tempfile::NamedTempFile::path)
            .ok_or_else(|| io::Error::other("the temporary file is gone"))
    }

    /// The open file, to write into.
    pub fn file(&mut self) -> io::Result<&mut File> {
        self.file
            .as_mut()
            .map(tempfile::NamedTempFile::as_file_mut)
            .ok_or_else(|| io::Error::other("the temporary file is gone"))
    }

    /// Rename the file to `target`, replacing what is there.
    pub fn persist(mut self, target: &Path) -> io::Result<()> {
        let mut held = self.interrupt.shared.lock();
        let file = self
            .file
            .take()
            .ok_or_else(|| io::Error::other("the temporary file is gone"))?;
        // On failure the error owns the file, and dropping it removes the file.
        let renamed = file.persist(target).map(drop).map_err(|e| e.error);
        held.files.remove(&self.key);
        renamed
    }
}

impl Drop for HeldFile {
    fn drop(&mut self) {
        if let Some(file) = self.file.take() {
            let mut held = self.interrupt.shared.lock();
            drop(file);
            held.files.remove(&self.key);
        }
    }
}

/// A running child process, killed if the process is stopped or the handle dropped.
pub struct HeldChild {
    /// The child's standard output, if it was piped.
    pub stdout: Option<ChildStdout>,
    /// The child's standard error, if it was piped.
    pub stderr: Option<ChildStderr>,
    key: u64,
    interrupt: Interrupt,
}

impl HeldChild {
    /// The child's exit status if it has exited (it is then reaped), without waiting.
    pub fn try_wait(&self) -> io::Result<Option<ExitStatus>> {
        let mut held = self.interrupt.shared.lock();
        match held.children.get_mut(&self.key) {
            Some(child) => child.try_wait(),
            None => Err(io::Error::other("the child process is gone")),
        }
    }

    /// Kill the child and reap it.
    pub fn kill(&self) -> io::Result<()> {
        let mut held = self.interrupt.shared.lock();
        if let Some(child) = held.children.get_mut(&self.key) {
            child.kill()?;
            child.wait()?;
        }
        Ok(())
    }
}

impl Drop for HeldChild {
    fn drop(&mut self) {
        let mut held = self.interrupt.shared.lock();
        if let Some(mut child) = held.children.remove(&self.key) {
            let _ = child.kill();
            let _ = child.wait();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::os::unix::fs::PermissionsExt;

    #[test]
    fn a_dropped_temporary_file_is_removed_and_a_persisted_one_renamed() {
        let dir = tempfile::tempdir().unwrap();
        let interrupt = Interrupt::default();
        let perms = Permissions::from_mode(0o644);
        let dropped = interrupt
            .temp_file(dir.path(), "x.dot".as_ref(), perms.clone())
            .unwrap();
        drop(dropped);
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
        let mut kept = interrupt
            .temp_file(dir.path(), "x.dot".as_ref(), perms)
            .unwrap();
        io::Write::write_all(kept.file().unwrap(), b"digraph {}").unwrap();
        let target = dir.path().join("x.dot");
        kept.persist(&target).unwrap();
        assert_eq!(std::fs::read_to_string(&target).unwrap(), "digraph {}");
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
        assert!(interrupt.shared.lock().files.is_empty());
    }

    #[test]
    fn temporary_names_are_unique() {
        let dir = tempfile::tempdir().unwrap();
        let interrupt = Interrupt::default();
        let files: Vec<HeldFile> = (0..50)
            .map(|_| {
                interrupt
                    .temp_file(dir.path(), "r".as_ref(), Permissions::from_mode(0o600))
                    .unwrap()
            })
            .collect();
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 50);
        drop(files);
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
    }

    #[test]
    fn a_dropped_child_is_killed() {
        let interrupt = Interrupt::default();
        let child = interrupt.spawn(Command::new("sleep").arg("30")).unwrap();
        assert!(child.try_wait().unwrap().is_none());
        let started = std::time::Instant::now();
        drop(child);
        assert!(interrupt.shared.lock().children.is_empty());
        assert!(started.elapsed() < std::time::Duration::from_secs(10));
    }
}
