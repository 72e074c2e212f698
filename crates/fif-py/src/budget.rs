//! The default memory budget of an allocation an argument sizes (the threshold's landmark sets):
//! half of physical memory (`MemTotal` in `/proc/meminfo`; 4 GiB where that cannot be read), the
//! `fif` CLI's default (`fif-cli/src/memory.rs`), so that a call the CLI refuses is refused here
//! too, as a `ValueError` naming the sizes, before anything is allocated.

/// Used when physical memory cannot be read.
const FALLBACK_BUDGET: usize = 4 << 30;

/// Half of the machine's physical memory, in bytes.
pub fn default_budget() -> usize {
    physical_memory().map_or(FALLBACK_BUDGET, |m| m / 2)
}

fn physical_memory() -> Option<usize> {
    let text = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = text.lines().find(|l| l.starts_with("MemTotal:"))?;
    let kib: usize = line.split_whitespace().nth(1)?.parse().ok()?;
    kib.checked_mul(1024)
}
