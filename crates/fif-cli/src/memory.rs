//! The memory budget: the most bytes one allocation that an argument controls may take (field
//! factors, simulated landmark or pose sets, threshold sets). Default: half of the machine's
//! physical memory (`MemTotal` in `/proc/meminfo`; 4 GiB where that cannot be read), overridable
//! with `--memory-budget SIZE` (`SIZE` in bytes, or with a `K`, `M`, `G` or `T` suffix, powers
//! of 1024).

/// Used when physical memory cannot be read.
pub const FALLBACK_BUDGET: usize = 4 << 30;

/// The physical memory in bytes, when the OS says.
pub fn physical_memory() -> Option<usize> {
    let text = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = text.lines().find(|l| l.starts_with("MemTotal:"))?;
    let kib: usize = line.split_whitespace().nth(1)?.parse().ok()?;
    kib.checked_mul(1024)
}

/// The default budget: half of physical memory.
pub fn default_budget() -> usize {
    physical_memory().map_or(FALLBACK_BUDGET, |m| m / 2)
}

/// Parses `SIZE`: a whole number of bytes, optionally with a `K`/`M`/`G`/`T` suffix (x 1024^k).
pub fn parse_size(s: &str) -> Result<usize, String> {
    let t = s.trim();
    let (digits, shift) = match t.chars().last().map(|c| c.to_ascii_uppercase()) {
        Some('K') => (&t[..t.len() - 1], 10),
        Some('M') => (&t[..t.len() - 1], 20),
        Some('G') => (&t[..t.len() - 1], 30),
        Some('T') => (&t[..t.len() - 1], 40),
        _ => (t, 0),
    };
    let n: usize = digits
        .parse()
        .map_err(|_| format!("'{s}' is not a size (bytes, or a number with K, M, G or T)"))?;
    let bytes = n
        .checked_mul(1usize << shift)
        .ok_or_else(|| format!("'{s}' overflows"))?;
    if bytes == 0 {
        return Err("the memory budget must be > 0".into());
    }
    Ok(bytes)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_parse_with_suffixes() {
        assert_eq!(parse_size("512").unwrap(), 512);
        assert_eq!(parse_size("2K").unwrap(), 2048);
        assert_eq!(parse_size("3g").unwrap(), 3 << 30);
        assert!(parse_size("0").is_err() && parse_size("1.5G").is_err());
        assert!(parse_size("99999999999T").is_err());
        assert!(default_budget() > 0);
    }
}
