//! The operating system's controls that bolt uses: whether this process backs large tables with
//! transparent huge pages, and an allocator that asks for them.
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
//!
//! The rest of bolt's large tables (the shared diagram's nodes and unique table, the minimizer's
//! rounds, vectors and hash maps of millions of states) come from the global allocator, which
//! a library leaves to its user. The `bolt` command installs [`HugePageAlloc`]: where the process
//! can have huge pages, every block of 2 MiB or more is an anonymous mapping of its own,
//! advised `MADV_HUGEPAGE` unless it was asked for zeroed. Zeroed blocks are the product's
//! sparse grids (`vec![0; n]`, paged in as pairs reach them), which huge pages would fill 2 MiB
//! at a time: advising them too cut gf_resp n = 18's faults to 2,800 but raised its peak memory
//! from 133 to 167 MiB and conj_f n = 22's from 965 to 1,291 MiB, for no time. With the
//! allocator as it is, `bolt translate F --dialect ltlf2dfa --format stats` (medians of 10 runs
//! alternating with the system allocator, on 2 cores under a load of 2–5) gives:
//!
//! | formula | wall (s) | user + system CPU (s) | page faults | peak memory (MiB) |
//! |---|---:|---:|---:|---:|
//! | gf_resp n = 18 | 0.51 → 0.36 | 0.42 → 0.33 | 63,000 → 33,500 | 133 → 133 |
//! | counter n = 16 | 1.96 → 1.74 | 1.81 → 1.54 | 97,000 → 23,400 | 282 → 281 |
//! | nth_last n = 20 | 2.28 → 2.08 | 2.17 → 1.93 | 67,600 → 9,100 | 347 → 352 |
//!
//! Formulas whose tables stay below 2 MiB (breakout_ev_r2 n = 80, sapientino n = 128) allocate
//! exactly as with the system allocator.
//!
//! Under `BOLT_HUGE_PAGES=0` (or the kernel's `never`) the advice could have no effect, and
//! mappings of their own would only lose the system allocator's reuse of freed memory (counter
//! n = 16: 132,000 faults against 104,000, 15 % more CPU), so the allocator then hands every
//! block to the system allocator and the command runs as without it.
//!
//! glibc's own switch for the same advice (`GLIBC_TUNABLES=glibc.malloc.hugetlb=1`) gives
//! similar times but is the user's environment, not the program's; mimalloc (crate 0.1.52) as
//! the global allocator gives similar times at 1.4–2.4× the peak memory.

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

/// The smallest block [`HugePageAlloc`] maps on its own: one transparent huge page.
pub const HUGE_PAGE: usize = 2 << 20;

/// A global allocator that puts large tables on transparent huge pages: a block of
/// [`HUGE_PAGE`] bytes or more (aligned to at most 4 KiB) is an anonymous mapping of its own,
/// its length rounded up to whole huge pages and, unless it was asked for zeroed, advised
/// `MADV_HUGEPAGE`; growing it moves its pages (`mremap`), never its bytes. Smaller blocks go
/// to [`System`](std::alloc::System), and so do all blocks where the process cannot have huge
/// pages: off Linux, under the kernel's `transparent_hugepage` setting `never`, or after
/// [`disable_huge_pages`]. That is decided once, at the first large block, and kept: the system
/// allocator reuses the memory of freed blocks, where fresh mappings fault on every page again.
///
/// Costs: a system call for each large block's allocation and release, and up to 2 MiB of
/// address space (not memory) per block. Zeroed blocks stay on 4 KiB pages, so a sparse table
/// costs only the pages it touches.
///
/// ```
/// #[global_allocator]
/// static ALLOC: bolt::platform::HugePageAlloc = bolt::platform::HugePageAlloc::new();
///
/// fn main() {
///     let mut table: Vec<u32> = (0..1 << 20).collect(); // 4 MiB, on huge pages
///     table.push(1 << 20);
///     assert!(table.iter().enumerate().all(|(i, &x)| x as usize == i));
///     let grid = vec![0u32; 1 << 20]; // zeroed by the kernel, paged in as it is touched
///     assert!(grid.iter().all(|&c| c == 0));
/// }
/// ```
pub struct HugePageAlloc {
    /// Whether large blocks are mappings of their own: [`UNDECIDED`], [`MAPS`] or [`SYSTEM`].
    mode: std::sync::atomic::AtomicU8,
}

const UNDECIDED: u8 = 0;
const MAPS: u8 = 1;
const SYSTEM: u8 = 2;

impl HugePageAlloc {
    /// The allocator, to be installed with `#[global_allocator]`.
    pub const fn new() -> HugePageAlloc {
        HugePageAlloc {
            mode: std::sync::atomic::AtomicU8::new(UNDECIDED),
        }
    }

    /// Whether a block of this size and alignment is a mapping of its own. Mappings are aligned
    /// to 4 KiB at least; a stricter alignment goes to the system allocator.
    fn maps(&self, size: usize, align: usize) -> bool {
        use std::sync::atomic::Ordering::Relaxed;
        if size < HUGE_PAGE || align > 4096 {
            return false;
        }
        match self.mode.load(Relaxed) {
            MAPS => true,
            SYSTEM => false,
            _ => {
                let mode = if huge_map::available() { MAPS } else { SYSTEM };
                // The first decision stands, so every block is freed the way it was allocated.
                match self
                    .mode
                    .compare_exchange(UNDECIDED, mode, Relaxed, Relaxed)
                {
                    Ok(_) => mode == MAPS,
                    Err(decided) => decided == MAPS,
                }
            }
        }
    }
}

impl Default for HugePageAlloc {
    fn default() -> HugePageAlloc {
        HugePageAlloc::new()
    }
}

#[cfg(target_os = "linux")]
mod huge_map {
    use super::HUGE_PAGE;
    use std::ptr;

    /// Whether this process can be given transparent huge pages: the kernel has them, its
    /// setting is not `never`, and the process has not turned them off. Reads the setting
    /// with system calls into a buffer on the stack, as an allocator must not allocate.
    pub(super) fn available() -> bool {
        if super::huge_pages_disabled() {
            return false;
        }
        let path = c"/sys/kernel/mm/transparent_hugepage/enabled";
        // SAFETY: a NUL-terminated path; the descriptor is read into a local buffer and closed.
        let setting = unsafe {
            let fd = libc::open(path.as_ptr(), libc::O_RDONLY | libc::O_CLOEXEC);
            if fd < 0 {
                return false;
            }
            let mut buf = [0u8; 128];
            let n = libc::read(fd, buf.as_mut_ptr().cast(), buf.len());
            libc::close(fd);
            if n <= 0 {
                return false;
            }
            buf
        };
        !setting.windows(7).any(|w| w == b"[never]")
    }

    /// The mapping's length for `size` bytes: whole huge pages, so that the kernel aligns it
    /// to one and every page of it can be huge.
    fn length(size: usize) -> Option<usize> {
        size.checked_next_multiple_of(HUGE_PAGE)
    }

    /// A fresh zeroed mapping of `size` bytes, advised huge if `huge`, or null.
    pub(super) fn map(size: usize, huge: bool) -> *mut u8 {
        let Some(len) = length(size) else {
            return ptr::null_mut();
        };
        // SAFETY: an anonymous private mapping at an address of the kernel's choice touches
        // nothing of ours.
        let p = unsafe {
            libc::mmap(
                ptr::null_mut(),
                len,
                libc::PROT_READ | libc::PROT_WRITE,
                libc::MAP_PRIVATE | libc::MAP_ANONYMOUS,
                -1,
                0,
            )
        };
        if p == libc::MAP_FAILED {
            return ptr::null_mut();
        }
        if huge {
            // SAFETY: the range is the mapping just made; MADV_HUGEPAGE changes no contents,
            // and a refusal changes nothing else.
            unsafe { libc::madvise(p, len, libc::MADV_HUGEPAGE) };
        }
        p.cast()
    }

    /// Return the mapping of a block of `size` bytes at `p`.
    ///
    /// # Safety
    /// `p` is a block that [`map`] or [`remap`] returned for `size` bytes.
    pub(super) unsafe fn unmap(p: *mut u8, size: usize) {
        if let Some(len) = length(size) {
            // SAFETY: by the caller, `[p, p + len)` is a mapping of ours.
            unsafe { libc::munmap(p.cast(), len) };
        }
    }

    /// Resize the mapping of a block of `old` bytes at `p` to `new` bytes, keeping its
    /// contents and its advice (new pages read as zero); null, and the block unchanged, on
    /// failure.
    ///
    /// # Safety
    /// As [`unmap`].
    pub(super) unsafe fn remap(p: *mut u8, old: usize, new: usize) -> *mut u8 {
        let (Some(old_len), Some(new_len)) = (length(old), length(new)) else {
            return ptr::null_mut();
        };
        if old_len == new_len {
            return p;
        }
        // SAFETY: by the caller, `p` is a mapping of `old_len` bytes; the kernel moves its
        // pages (not their contents) when it cannot resize it in place.
        let q = unsafe { libc::mremap(p.cast(), old_len, new_len, libc::MREMAP_MAYMOVE) };
        if q == libc::MAP_FAILED {
            return ptr::null_mut();
        }
        q.cast()
    }
}

#[cfg(not(target_os = "linux"))]
mod huge_map {
    //! No mappings of its own: [`available`] is false, so the others are never called.
    pub(super) fn available() -> bool {
        false
    }
    pub(super) fn map(_size: usize, _huge: bool) -> *mut u8 {
        std::ptr::null_mut()
    }
    pub(super) unsafe fn unmap(_p: *mut u8, _size: usize) {}
    pub(super) unsafe fn remap(_p: *mut u8, _old: usize, _new: usize) -> *mut u8 {
        std::ptr::null_mut()
    }
}

// SAFETY: every block is either the system allocator's or a mapping of its own, chosen by its
// size and alignment and by a mode that never changes once a large block exists; `dealloc` and
// `realloc` receive the same size and alignment again, so they free a block the way it was
// allocated. Mappings are page aligned (so aligned as any layout they accept) and zeroed by the
// kernel.
unsafe impl std::alloc::GlobalAlloc for HugePageAlloc {
    unsafe fn alloc(&self, layout: std::alloc::Layout) -> *mut u8 {
        if self.maps(layout.size(), layout.align()) {
            huge_map::map(layout.size(), true)
        } else {
            // SAFETY: forwarded with the caller's layout.
            unsafe { std::alloc::System.alloc(layout) }
        }
    }

    unsafe fn alloc_zeroed(&self, layout: std::alloc::Layout) -> *mut u8 {
        if self.maps(layout.size(), layout.align()) {
            huge_map::map(layout.size(), false)
        } else {
            // SAFETY: forwarded with the caller's layout.
            unsafe { std::alloc::System.alloc_zeroed(layout) }
        }
    }

    unsafe fn dealloc(&self, p: *mut u8, layout: std::alloc::Layout) {
        if self.maps(layout.size(), layout.align()) {
            // SAFETY: a block of this layout is a mapping that `alloc` or `realloc` made.
            unsafe { huge_map::unmap(p, layout.size()) }
        } else {
            // SAFETY: forwarded with the caller's layout.
            unsafe { std::alloc::System.dealloc(p, layout) }
        }
    }

    unsafe fn realloc(&self, p: *mut u8, layout: std::alloc::Layout, new: usize) -> *mut u8 {
        use std::alloc::{Layout, System};
        let (old, align) = (layout.size(), layout.align());
        match (self.maps(old, align), self.maps(new, align)) {
            // SAFETY: the caller's block is the system allocator's, with this layout.
            (false, false) => unsafe { System.realloc(p, layout, new) },
            // SAFETY: the caller's block is a mapping for `old` bytes.
            (true, true) => unsafe { huge_map::remap(p, old, new) },
            _ => {
                // Across the threshold: a new block, the common prefix copied, the old freed.
                // SAFETY: `new` is non-zero and, with `align`, a valid layout (the caller's
                // contract), so these are an allocation and a release of matching layouts.
                unsafe {
                    let new_layout = Layout::from_size_align_unchecked(new, align);
                    let q = self.alloc(new_layout);
                    if !q.is_null() {
                        std::ptr::copy_nonoverlapping(p, q, old.min(new));
                        self.dealloc(p, layout);
                    }
                    q
                }
            }
        }
    }
}
