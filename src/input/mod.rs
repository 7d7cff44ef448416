//! Files aerostat did not write, read within stated bounds: what a user, a reanalysis script or
//! an upload to `aerostat serve` hands over is read so that no file can exhaust the stack, the
//! memory or the time of the process (README, "Security").
//!
//! - [`text`]: a text source must be a regular file of a bounded size (never `/dev/zero` or a
//!   FIFO), read a line at a time with every line bounded ([`text::MAX_LINE_BYTES`]);
//! - [`columnar`]: a Parquet file's footer is walked here before the parquet crate builds
//!   anything from it — its schema's nesting, its offsets and sizes against the file, its rows
//!   against its bytes, every page's decoded size — and only then read, projected onto the
//!   columns asked for.
//!
//! The bounds are constants of these modules, each documented with why it is what it is. Inputs
//! are recorded by their checksum, [`fnv1a64`].

pub mod columnar;
pub mod text;

/// FNV-1a, 64 bits, over `bytes`: the checksum outputs record of the files read (a sounding, a
/// body table), and of the inputs a resumed batch must share. Stable across builds and
/// platforms, unlike the standard library's hasher.
pub fn fnv1a64(bytes: impl IntoIterator<Item = u8>) -> u64 {
    let mut hash: u64 = 0xcbf2_9ce4_8422_2325;
    for b in bytes {
        hash = (hash ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3);
    }
    hash
}

#[cfg(test)]
mod tests {
    /// The published FNV-1a 64 test vectors.
    #[test]
    fn fnv1a64_is_the_published_hash() {
        assert_eq!(super::fnv1a64(*b""), 0xcbf2_9ce4_8422_2325);
        assert_eq!(super::fnv1a64(*b"a"), 0xaf63_dc4c_8601_ec8c);
        assert_eq!(super::fnv1a64(*b"foobar"), 0x8594_4171_f739_67e8);
    }
}
