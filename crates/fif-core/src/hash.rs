//! The one content hash of the workspace: FNV-1a 64, for the field file's checksum and for cache
//! keys (resume markers, field and mapping caches). Not cryptographic: it detects corruption and
//! changed inputs, not tampering.

const OFFSET: u64 = 0xcbf2_9ce4_8422_2325;
const PRIME: u64 = 0x0100_0000_01b3;

/// FNV-1a 64 of `bytes`.
pub fn fnv1a(bytes: &[u8]) -> u64 {
    fnv1a_from(OFFSET, bytes)
}

/// Continues an FNV-1a 64 hash `h` over more `bytes` (`fnv1a_from(fnv1a(a), b) == fnv1a(a ++ b)`),
/// for hashing a stream.
pub fn fnv1a_from(mut h: u64, bytes: &[u8]) -> u64 {
    for &b in bytes {
        h ^= b as u64;
        h = h.wrapping_mul(PRIME);
    }
    h
}

/// A cache key over several parts, as 16 hex digits. Each part is followed by a separator byte
/// mixed into the state, so `["ab", "c"]` and `["a", "bc"]` give different keys.
pub fn content_key(parts: &[&[u8]]) -> String {
    let mut h = OFFSET;
    for p in parts {
        h = fnv1a_from(h, p);
        h ^= 0xff;
        h = h.wrapping_mul(PRIME);
    }
    format!("{h:016x}")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fnv1a_matches_the_published_test_vectors() {
        // FNV-1a 64 reference values for "" and "a" and "foobar".
        assert_eq!(fnv1a(b""), 0xcbf2_9ce4_8422_2325);
        assert_eq!(fnv1a(b"a"), 0xaf63_dc4c_8601_ec8c);
        assert_eq!(fnv1a(b"foobar"), 0x8594_4171_f739_67e8);
    }

    #[test]
    fn content_key_separates_parts() {
        assert_ne!(content_key(&[b"ab", b"c"]), content_key(&[b"a", b"bc"]));
        assert_eq!(content_key(&[b"x"]).len(), 16);
    }
}
