//! `HugePageAlloc` as this test program's global allocator: large blocks keep their contents
//! through every kind of growth and shrinking, zeroed blocks read as zero even where a dirty
//! block of the same size was just released, and (on Linux) the kernel's own list of the
//! process's mappings (`/proc/self/smaps`) shows the huge-page advice on exactly the blocks
//! that should carry it.

use std::alloc::{GlobalAlloc, Layout};

use bolt::platform::{HUGE_PAGE, HugePageAlloc};

#[global_allocator]
static ALLOC: HugePageAlloc = HugePageAlloc::new();

/// A value no allocator could produce by accident at index `i`.
fn pattern(i: usize) -> u64 {
    (i as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15) ^ 0x5555
}

#[test]
fn large_blocks_keep_their_contents_as_they_grow_and_shrink() {
    // Grows by doubling from small blocks, across the threshold, then from mapping to mapping.
    let n = 4 * HUGE_PAGE / 8 + 123;
    let mut v: Vec<u64> = Vec::new();
    for i in 0..n {
        v.push(pattern(i));
    }
    assert!(v.capacity() * 8 >= 4 * HUGE_PAGE);
    assert!(v.iter().enumerate().all(|(i, &x)| x == pattern(i)));
    // Shrinks from mapping to a smaller mapping, then below the threshold.
    v.truncate(HUGE_PAGE / 8 + 7);
    v.shrink_to_fit();
    assert!(v.iter().enumerate().all(|(i, &x)| x == pattern(i)));
    v.truncate(1000);
    v.shrink_to_fit();
    assert!(v.iter().enumerate().all(|(i, &x)| x == pattern(i)));
    // Grows a mapping that came zeroed.
    let mut z = vec![0u64; HUGE_PAGE / 8];
    z.extend((0..HUGE_PAGE / 8).map(pattern));
    assert!(z[..HUGE_PAGE / 8].iter().all(|&x| x == 0));
    assert!(
        z[HUGE_PAGE / 8..]
            .iter()
            .enumerate()
            .all(|(i, &x)| x == pattern(i))
    );
}

#[test]
fn zeroed_blocks_are_zero_after_a_dirty_block_of_their_size_is_released() {
    for size in [HUGE_PAGE - 8, HUGE_PAGE, 3 * HUGE_PAGE + 4096] {
        let layout = Layout::from_size_align(size, 8).unwrap();
        // SAFETY: a non-zero layout; each block is written within its size and freed once.
        unsafe {
            let dirty = ALLOC.alloc(layout);
            assert!(!dirty.is_null());
            dirty.write_bytes(0xAB, size);
            ALLOC.dealloc(dirty, layout);
            let clean = ALLOC.alloc_zeroed(layout);
            assert!(!clean.is_null());
            let bytes = std::slice::from_raw_parts(clean, size);
            assert!(bytes.iter().all(|&b| b == 0), "size {size}");
            ALLOC.dealloc(clean, layout);
        }
    }
}

/// The `VmFlags` of the mapping holding `p`, if the kernel lists them.
#[cfg(target_os = "linux")]
fn vm_flags(p: *const u8) -> Option<Vec<String>> {
    let smaps = std::fs::read_to_string("/proc/self/smaps").ok()?;
    let addr = p as usize;
    let mut inside = false;
    for line in smaps.lines() {
        let first = line.split_whitespace().next().unwrap_or("");
        if let Some((lo, hi)) = first.split_once('-')
            && let (Ok(lo), Ok(hi)) = (usize::from_str_radix(lo, 16), usize::from_str_radix(hi, 16))
        {
            inside = lo <= addr && addr < hi;
        } else if inside && let Some(flags) = line.strip_prefix("VmFlags:") {
            return Some(flags.split_whitespace().map(str::to_owned).collect());
        }
    }
    None
}

/// Whether the kernel offers transparent huge pages to this process.
#[cfg(target_os = "linux")]
fn huge_pages_offered() -> bool {
    let setting = std::fs::read_to_string("/sys/kernel/mm/transparent_hugepage/enabled");
    setting.is_ok_and(|s| !s.contains("[never]")) && !bolt::platform::huge_pages_disabled()
}

#[cfg(target_os = "linux")]
#[test]
fn the_advice_is_on_large_written_blocks_only() {
    if !huge_pages_offered() {
        eprintln!(
            "no transparent huge pages here: large blocks are the system's, nothing to check"
        );
        return;
    }
    let written: Vec<u8> = Vec::with_capacity(HUGE_PAGE);
    let zeroed = vec![0u8; HUGE_PAGE];
    let small: Vec<u8> = Vec::with_capacity(HUGE_PAGE / 4);
    // Mappings of their own start on a page; the system allocator's blocks after a header.
    assert_eq!(written.as_ptr() as usize % 4096, 0);
    assert_eq!(zeroed.as_ptr() as usize % 4096, 0);
    let Some(flags) = vm_flags(written.as_ptr()) else {
        eprintln!("this kernel does not list VmFlags: nothing more to check");
        return;
    };
    // `hg`: the mapping was advised MADV_HUGEPAGE.
    assert!(flags.iter().any(|f| f == "hg"), "{flags:?}");
    let zeroed_flags = vm_flags(zeroed.as_ptr()).unwrap();
    assert!(!zeroed_flags.iter().any(|f| f == "hg"), "{zeroed_flags:?}");
    let small_flags = vm_flags(small.as_ptr()).unwrap();
    assert!(!small_flags.iter().any(|f| f == "hg"), "{small_flags:?}");
}
