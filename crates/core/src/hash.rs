//! The run-file hash: 64-bit FNV-1a (Fowler, Noll, Vo), used wherever rlpath fingerprints
//! what it writes: the configuration hash of a run, a map's fingerprint in planner records,
//! the checksums of `checkpoint.safetensors` and `state.bin`. Not cryptographic: it detects
//! accidental change (a flipped bit, a truncated file, an edited configuration), not
//! tampering.

use std::io::{self, Write};

const OFFSET_BASIS: u64 = 0xcbf2_9ce4_8422_2325;
const PRIME: u64 = 0x0100_0000_01b3;

/// A 64-bit FNV-1a hasher, fed as bytes go by.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Fnv1a(u64);

impl Default for Fnv1a {
    fn default() -> Self {
        Self::new()
    }
}

impl Fnv1a {
    /// A hasher that has seen nothing.
    pub fn new() -> Self {
        Fnv1a(OFFSET_BASIS)
    }

    /// Feeds `bytes`.
    pub fn write(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.0 ^= u64::from(b);
            self.0 = self.0.wrapping_mul(PRIME);
        }
    }

    /// The hash of everything fed so far.
    pub fn finish(&self) -> u64 {
        self.0
    }
}

/// The FNV-1a hash of `bytes`.
pub fn fnv1a64(bytes: &[u8]) -> u64 {
    let mut h = Fnv1a::new();
    h.write(bytes);
    h.finish()
}

/// The FNV-1a hash of `bytes` as 16 lower-case hex digits (how run files print it).
pub fn fnv1a64_hex(bytes: &[u8]) -> String {
    format!("{:016x}", fnv1a64(bytes))
}

/// A writer that passes bytes on to `inner` while counting and hashing them.
pub struct HashingWriter<'w> {
    inner: &'w mut dyn Write,
    hash: Fnv1a,
    len: u64,
}

impl<'w> HashingWriter<'w> {
    pub fn new(inner: &'w mut dyn Write) -> Self {
        Self {
            inner,
            hash: Fnv1a::new(),
            len: 0,
        }
    }

    /// Bytes written so far.
    pub fn len(&self) -> u64 {
        self.len
    }

    /// Nothing written yet.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// The hash of the bytes written so far.
    pub fn hash(&self) -> u64 {
        self.hash.finish()
    }

    /// The writer underneath, to write what must not be hashed (the hash itself).
    pub fn inner(&mut self) -> &mut dyn Write {
        self.inner
    }
}

impl Write for HashingWriter<'_> {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        let n = self.inner.write(buf)?;
        self.hash.write(&buf[..n]);
        self.len += n as u64;
        Ok(n)
    }

    fn flush(&mut self) -> io::Result<()> {
        self.inner.flush()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn known_values() {
        // Test vectors of the FNV reference (draft-eastlake-fnv).
        assert_eq!(fnv1a64(b""), 0xcbf2_9ce4_8422_2325);
        assert_eq!(fnv1a64(b"a"), 0xaf63_dc4c_8601_ec8c);
        assert_eq!(fnv1a64(b"foobar"), 0x8594_4171_f739_67e8);
        assert_eq!(fnv1a64_hex(b"a"), "af63dc4c8601ec8c");
    }

    #[test]
    fn fed_in_pieces_or_through_a_writer_the_hash_is_the_same() {
        let mut h = Fnv1a::new();
        h.write(b"foo");
        h.write(b"bar");
        assert_eq!(h.finish(), fnv1a64(b"foobar"));
        let mut sink = Vec::new();
        let mut w = HashingWriter::new(&mut sink);
        w.write_all(b"foo").unwrap();
        w.write_all(b"bar").unwrap();
        assert_eq!((w.hash(), w.len()), (fnv1a64(b"foobar"), 6));
        w.inner().write_all(b"!").unwrap();
        assert_eq!(w.len(), 6);
        assert_eq!(sink, b"foobar!");
    }
}
