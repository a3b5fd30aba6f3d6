//! The memory budget of a construction: how many bytes the tables that grow with an automaton
//! may take, and the typed error of a growth step that would pass it.
//!
//! The tables that grow with the automaton being built — the BDD node table of the direct
//! translation and the memos indexed by its nodes, the states found, the transition diagram,
//! the pair tables of a product — check the budget when they grow: before a node table is made
//! larger, and after each state is expanded (never per node), the bytes the construction holds
//! or is about to reserve are compared with the budget, and a construction that would pass it
//! stops with [`OutOfMemory`] instead of asking the allocator (whose refusal aborts the process).
//! Tables are counted at their reserved size, which is an upper bound of what they touch.
//!
//! The default is half of the machine's memory: the smaller of `MemTotal` in `/proc/meminfo`
//! and the memory limit of the process's cgroup (`memory.max`, or `memory.limit_in_bytes` with
//! cgroup v1, as seen from the process's cgroup namespace), since a container's limit is what
//! the kernel enforces with its OOM killer. Half, because the counted tables are not all a run
//! holds (the formula's arena, minimization, the output) and other processes need room. These
//! are two files of Linux's proc and cgroup file systems, read once per default; elsewhere, or
//! when they cannot be read, the default is [`MemoryBudget::FALLBACK`].
//!
//! No global state: the budget is a value carried by each configuration
//! ([`crate::translate::TranslateConfig::max_memory`], [`crate::product::ProductConfig`]).

use std::fmt;
use std::str::FromStr;

/// A number of bytes that a construction's growing tables may take.
///
/// Written with an optional binary unit: `1024` bytes, `64K`, `512M`, `2G`, `1T` (powers of
/// 1024; `KiB`, `MB`, `g`… are read alike).
///
/// ```
/// use bolt::budget::MemoryBudget;
/// let b: MemoryBudget = "512M".parse().unwrap();
/// assert_eq!(b.bytes(), 512 << 20);
/// assert_eq!(b.to_string(), "512 MiB");
/// assert!(b.admit("the node table", 1 << 30).is_err());
/// assert!("12 parsecs".parse::<MemoryBudget>().is_err());
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
pub struct MemoryBudget(u64);

/// A growth step that would pass the memory budget.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error(
    "{what} needs {}, more than the memory budget of {budget}: raise --max-memory or simplify \
     the formula",
    Human(*needed)
)]
pub struct OutOfMemory {
    /// What was growing.
    pub what: &'static str,
    /// The bytes it would hold.
    pub needed: u64,
    /// The budget it would pass.
    pub budget: MemoryBudget,
}

impl MemoryBudget {
    /// The default where the machine's memory cannot be read: 4 GiB.
    pub const FALLBACK: MemoryBudget = MemoryBudget(4 << 30);

    /// No budget: every growth is admitted (the allocator's refusal, where it is asked
    /// fallibly, is still the typed error).
    pub const UNLIMITED: MemoryBudget = MemoryBudget(u64::MAX);

    /// A budget of `bytes` bytes.
    pub const fn of_bytes(bytes: u64) -> MemoryBudget {
        MemoryBudget(bytes)
    }

    /// Half of the machine's memory, or of the cgroup's limit when that is lower (see the
    /// module documentation); [`MemoryBudget::FALLBACK`] where neither can be read.
    pub fn of_machine() -> MemoryBudget {
        let total = mem_total();
        let limit = cgroup_limit();
        match (total, limit) {
            (Some(t), Some(l)) => MemoryBudget(t.min(l) / 2),
            (Some(m), None) | (None, Some(m)) => MemoryBudget(m / 2),
            (None, None) => MemoryBudget::FALLBACK,
        }
    }

    /// The budget in bytes.
    pub fn bytes(self) -> u64 {
        self.0
    }

    /// `Ok` when `needed` bytes (what `what` would hold after growing) fit the budget.
    pub fn admit(self, what: &'static str, needed: u64) -> Result<(), OutOfMemory> {
        if needed <= self.0 {
            Ok(())
        } else {
            Err(OutOfMemory {
                what,
                needed,
                budget: self,
            })
        }
    }

    /// Reserve room for `additional` more elements in `v` when that fits the budget together
    /// with `others` bytes held elsewhere; an allocator's refusal is the same error.
    pub fn reserve<T>(
        self,
        v: &mut Vec<T>,
        additional: usize,
        others: u64,
        what: &'static str,
    ) -> Result<(), OutOfMemory> {
        let len = v.len().saturating_add(additional) as u64;
        let needed = len
            .saturating_mul(std::mem::size_of::<T>() as u64)
            .saturating_add(others);
        self.admit(what, needed)?;
        v.try_reserve(additional).map_err(|_| OutOfMemory {
            what,
            needed,
            budget: self,
        })
    }
}

impl Default for MemoryBudget {
    /// [`MemoryBudget::of_machine`].
    fn default() -> Self {
        MemoryBudget::of_machine()
    }
}

impl FromStr for MemoryBudget {
    type Err = String;

    fn from_str(text: &str) -> Result<Self, String> {
        let t = text.trim();
        let digits = t.find(|c: char| !c.is_ascii_digit()).unwrap_or(t.len());
        let (number, unit) = t.split_at(digits);
        let bad = || {
            format!(
                "`{text}`: expected a number of bytes with an optional unit K, M, G or T \
                 (powers of 1024), e.g. 512M or 2G"
            )
        };
        let n: u64 = number.parse().map_err(|_| bad())?;
        let unit = unit.trim().to_ascii_lowercase();
        let unit = unit
            .strip_suffix("ib")
            .or_else(|| unit.strip_suffix('b'))
            .unwrap_or(&unit);
        let shift = match unit {
            "" => 0,
            "k" => 10,
            "m" => 20,
            "g" => 30,
            "t" => 40,
            _ => return Err(bad()),
        };
        let bytes = n
            .checked_mul(1 << shift)
            .ok_or_else(|| format!("`{text}` is more bytes than a 64-bit count holds"))?;
        if bytes == 0 {
            return Err(format!(
                "`{text}`: a memory budget must be more than 0 bytes"
            ));
        }
        Ok(MemoryBudget(bytes))
    }
}

/// Bytes shown with the largest binary unit that keeps a whole part.
struct Human(u64);

impl fmt::Display for Human {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let units = [(40, "TiB"), (30, "GiB"), (20, "MiB"), (10, "KiB")];
        for (shift, unit) in units {
            let whole = self.0 >> shift;
            if whole > 0 {
                let value = self.0 as f64 / (1u64 << shift) as f64;
                return if self.0.is_multiple_of(1 << shift) {
                    write!(f, "{whole} {unit}")
                } else {
                    write!(f, "{value:.1} {unit}")
                };
            }
        }
        write!(f, "{} bytes", self.0)
    }
}

impl fmt::Display for MemoryBudget {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        Human(self.0).fmt(f)
    }
}

/// `MemTotal` of `/proc/meminfo`, in bytes.
fn mem_total() -> Option<u64> {
    let text = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = text.lines().find(|l| l.starts_with("MemTotal:"))?;
    let kib: u64 = line
        .trim_start_matches("MemTotal:")
        .trim()
        .trim_end_matches("kB")
        .trim()
        .parse()
        .ok()?;
    kib.checked_mul(1024)
}

/// The memory limit of the process's cgroup (v2 `memory.max`, else v1
/// `memory.limit_in_bytes`), when it sets one.
fn cgroup_limit() -> Option<u64> {
    [
        "/sys/fs/cgroup/memory.max",
        "/sys/fs/cgroup/memory/memory.limit_in_bytes",
    ]
    .iter()
    .find_map(|path| std::fs::read_to_string(path).ok())
    // "max" (v2) or a page-rounded 2^63 (v1) means no limit.
    .and_then(|text| text.trim().parse::<u64>().ok())
    .filter(|&bytes| bytes < 1 << 62)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn budgets_are_bytes_with_binary_units() {
        let parse = |t: &str| t.parse::<MemoryBudget>().map(MemoryBudget::bytes);
        assert_eq!(parse("1024"), Ok(1024));
        assert_eq!(parse("64K"), Ok(64 << 10));
        assert_eq!(parse("512M"), Ok(512 << 20));
        assert_eq!(parse("512MiB"), Ok(512 << 20));
        assert_eq!(parse("512 mb"), Ok(512 << 20));
        assert_eq!(parse("2G"), Ok(2 << 30));
        assert_eq!(parse("1T"), Ok(1 << 40));
        for bad in [
            "",
            "M",
            "0",
            "0G",
            "-1G",
            "1.5G",
            "2X",
            "2 GG",
            "99999999999T",
        ] {
            assert!(parse(bad).is_err(), "{bad:?} was accepted");
        }
    }

    #[test]
    fn budgets_print_in_binary_units() {
        let show = |b: u64| MemoryBudget::of_bytes(b).to_string();
        assert_eq!(show(200 << 20), "200 MiB");
        assert_eq!(show(3 << 29), "1.5 GiB");
        assert_eq!(show(1000), "1000 bytes");
    }

    #[test]
    fn growth_past_the_budget_is_a_typed_error() {
        let b = MemoryBudget::of_bytes(1 << 20);
        assert!(b.admit("x", 1 << 20).is_ok());
        let e = b.admit("the node table", (1 << 20) + 1).unwrap_err();
        let text = e.to_string();
        assert!(
            text.contains("1 MiB") && text.contains("--max-memory"),
            "{text}"
        );
        let mut v: Vec<u64> = Vec::new();
        assert!(b.reserve(&mut v, 1 << 10, 0, "v").is_ok());
        assert!(v.capacity() >= 1 << 10);
        assert!(b.reserve(&mut v, (1 << 17) + 1, 0, "v").is_err());
        assert!(b.reserve(&mut v, 1 << 10, 1 << 20, "v").is_err());
    }

    #[test]
    fn the_machine_budget_is_positive() {
        assert!(MemoryBudget::of_machine().bytes() > 0);
    }
}
