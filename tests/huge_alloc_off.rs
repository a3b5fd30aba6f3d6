//! `HugePageAlloc` in a process that turned huge pages off before its first large block: every
//! block is the system allocator's (none is a page-aligned mapping of its own, none carries the
//! huge-page advice in `/proc/self/smaps`), and contents survive growth as before. A process of
//! its own, since the switch and the allocator's decision are the whole process's.
#![cfg(target_os = "linux")]

use bolt::platform::{HUGE_PAGE, HugePageAlloc};

#[global_allocator]
static ALLOC: HugePageAlloc = HugePageAlloc::new();

#[test]
fn large_blocks_are_the_systems_when_huge_pages_are_off() {
    assert!(bolt::platform::disable_huge_pages().unwrap());
    let mut v: Vec<u64> = Vec::with_capacity(HUGE_PAGE);
    // The system allocator's large blocks follow a header inside their mapping.
    assert_ne!(v.as_ptr() as usize % 4096, 0);
    let smaps = std::fs::read_to_string("/proc/self/smaps").unwrap_or_default();
    let advised = smaps
        .lines()
        .filter_map(|l| l.strip_prefix("VmFlags:"))
        .any(|flags| flags.split_whitespace().any(|f| f == "hg"));
    assert!(!advised, "a mapping carries the huge-page advice");
    v.extend((0..4 * HUGE_PAGE as u64).map(|i| i ^ 0x5555));
    v.truncate(1000);
    v.shrink_to_fit();
    assert!(v.iter().enumerate().all(|(i, &x)| x == i as u64 ^ 0x5555));
}
