//! A content digest for telling whether two inputs are the same bytes (not for security):
//! 64-bit FNV-1a (Fowler, Noll & Vo; IETF draft-eastlake-fnv), written as 16 hex digits.

/// The FNV-1a 64-bit digest of `bytes`.
pub fn fnv1a64(bytes: &[u8]) -> u64 {
    // offset basis and prime of the 64-bit FNV (draft-eastlake-fnv, section 5)
    const OFFSET: u64 = 0xcbf2_9ce4_8422_2325;
    const PRIME: u64 = 0x0000_0100_0000_01b3;
    bytes.iter().fold(OFFSET, |h, &b| (h ^ u64::from(b)).wrapping_mul(PRIME))
}

/// [`fnv1a64`] fed piece by piece (bytes, or text through `std::fmt::Write`: a large value's
/// `Debug` is digested without being held as one string).
#[derive(Debug, Clone, Copy)]
pub struct Fnv1a(u64);

impl Default for Fnv1a {
    fn default() -> Self {
        Fnv1a(0xcbf2_9ce4_8422_2325)
    }
}

impl Fnv1a {
    /// Adds `bytes`.
    pub fn update(&mut self, bytes: &[u8]) {
        const PRIME: u64 = 0x0000_0100_0000_01b3;
        self.0 = bytes.iter().fold(self.0, |h, &b| (h ^ u64::from(b)).wrapping_mul(PRIME));
    }

    /// The digest as 16 lower-case hex digits.
    pub fn hex(&self) -> String {
        format!("{:016x}", self.0)
    }
}

impl std::fmt::Write for Fnv1a {
    fn write_str(&mut self, s: &str) -> std::fmt::Result {
        self.update(s.as_bytes());
        Ok(())
    }
}

/// [`fnv1a64`] as 16 lower-case hex digits.
pub fn hex_digest(bytes: &[u8]) -> String {
    format!("{:016x}", fnv1a64(bytes))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The test vectors of the FNV reference (draft-eastlake-fnv, appendix C).
    #[test]
    fn reference_vectors() {
        assert_eq!(fnv1a64(b""), 0xcbf2_9ce4_8422_2325);
        assert_eq!(fnv1a64(b"a"), 0xaf63_dc4c_8601_ec8c);
        assert_eq!(fnv1a64(b"foobar"), 0x8594_4171_f739_67e8);
        assert_eq!(hex_digest(b"a"), "af63dc4c8601ec8c");
        let mut h = Fnv1a::default();
        h.update(b"foo");
        std::fmt::Write::write_str(&mut h, "bar").unwrap();
        assert_eq!(h.hex(), hex_digest(b"foobar"));
    }
}
