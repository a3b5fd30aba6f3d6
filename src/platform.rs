//! The operating system's controls that bolt uses: whether this process backs large tables with
//! transparent huge pages.
//!
//! The direct translation's BDD manager (oxidd) asks the kernel for transparent huge pages on
//! every table of 2 MiB or more (`madvise(MADV_HUGEPAGE)`). Whether that pays depends on the
//! machine. Huge pages cut the TLB misses of oxidd's unique-table probes, a third of a long
//! progression; but on some virtual machines (Firecracker, for one) the first touch of a huge
//! page is far slower per byte than that of 4 KiB pages (a C program touching 2 GiB: about 20 s
//! against 1.3 s), and turning them off makes nth_last n = 20–24 4–35 % faster there. On others
//! huge pages fault in faster than small ones (about 0.5 s against 1.1 s for the same 2 GiB) and
//! keeping them makes nth_last n = 24 7–12 % faster. So the `bolt` command leaves the choice to
//! the system (the kernel's `transparent_hugepage` setting) unless `BOLT_HUGE_PAGES=0`, which
//! turns them off for it and the processes it starts; a library user chooses by calling
//! [`disable_huge_pages`] or not.
//!
//! The switch is the process's own (Linux `PR_SET_THP_DISABLE`): it does not change what bolt
//! computes, only how fast, and it is inherited by child processes.

/// Stop this process (and the processes it starts later) from being given transparent huge
/// pages; `Ok(false)` where the system has no such switch (not Linux).
///
/// ```
/// // Affects only speed: translations give the same automata either way.
/// let switched = bolt::platform::disable_huge_pages().unwrap();
/// assert_eq!(switched, cfg!(target_os = "linux"));
/// ```
pub fn disable_huge_pages() -> std::io::Result<bool> {
    #[cfg(target_os = "linux")]
    {
        // SAFETY: PR_SET_THP_DISABLE takes plain integer arguments and touches no memory of ours.
        let rc = unsafe { libc::prctl(libc::PR_SET_THP_DISABLE, 1, 0, 0, 0) };
        if rc != 0 {
            return Err(std::io::Error::last_os_error());
        }
        Ok(true)
    }
    #[cfg(not(target_os = "linux"))]
    Ok(false)
}

/// Whether huge pages are off for this process (`false` where there is no switch).
///
/// ```
/// bolt::platform::disable_huge_pages().unwrap();
/// assert_eq!(bolt::platform::huge_pages_disabled(), cfg!(target_os = "linux"));
/// ```
pub fn huge_pages_disabled() -> bool {
    #[cfg(target_os = "linux")]
    {
        // SAFETY: as above; PR_GET_THP_DISABLE returns the flag.
        (unsafe { libc::prctl(libc::PR_GET_THP_DISABLE, 0, 0, 0, 0) }) == 1
    }
    #[cfg(not(target_os = "linux"))]
    false
}
