//! Text files read within bounds: a regular file (a device such as `/dev/zero`, a FIFO or a
//! socket has no size to check and may never end), of a bounded size where the whole file is
//! read, and lines of a bounded length where it is streamed.

use std::fs::File;
use std::io::{Error, ErrorKind, Read};
use std::path::Path;

/// The longest line of a streamed text file [bytes]: a CSV row, an IGRA 2 record (71
/// characters), a long table's row. A file without line ends (a binary, `/dev/zero` copied to
/// disk) is refused at the first 1 MiB instead of being collected into one line.
pub const MAX_LINE_BYTES: usize = 1 << 20;

/// The largest sounding or coefficient file read whole [bytes]: a Wyoming page is ~30 kB, an
/// SPC file ~10 kB, a body's coefficient table a few kB; 64 MiB is a thousand times the
/// largest real one.
pub const MAX_WHOLE_FILE_BYTES: u64 = 64 << 20;

/// Open `path` for reading if it is a regular file (after links), else an error of kind
/// `InvalidInput` that says what it is; its size with it.
///
/// # Errors
/// The open's own error, or `InvalidInput` for a device, FIFO, socket or folder.
pub fn open_regular(path: &Path) -> std::io::Result<(File, u64)> {
    let meta = std::fs::metadata(path)?;
    if !meta.is_file() {
        let kind = if meta.is_dir() {
            "a folder"
        } else {
            "not a regular file (a device, FIFO or socket)"
        };
        return Err(Error::new(
            ErrorKind::InvalidInput,
            format!("it is {kind}: give a file"),
        ));
    }
    let file = File::open(path)?;
    // the file opened is the one measured (a rename in between is caught here)
    let size = file.metadata()?.len();
    Ok((file, size))
}

/// The whole of the regular file `path`, at most `max_bytes` long.
///
/// # Errors
/// As [`open_regular`], and `InvalidData` for a file over `max_bytes`.
pub fn read_whole(path: &Path, max_bytes: u64) -> std::io::Result<Vec<u8>> {
    let (file, size) = open_regular(path)?;
    let too_large = |n: u64| {
        Error::new(
            ErrorKind::InvalidData,
            format!("it is {n} bytes, over the {max_bytes} bytes such a file may have"),
        )
    };
    if size > max_bytes {
        return Err(too_large(size));
    }
    let mut bytes = Vec::with_capacity(usize::try_from(size).unwrap_or(0));
    // the size read may differ from the size measured (a file still being written)
    file.take(max_bytes + 1).read_to_end(&mut bytes)?;
    if bytes.len() as u64 > max_bytes {
        return Err(too_large(bytes.len() as u64));
    }
    Ok(bytes)
}

/// A reader that fails (kind `InvalidData`) once a line grows past `max` bytes without its
/// line end, so that a line-oriented reader above it (csv, `BufRead::read_line`) never
/// collects more than that. Each byte is looked at once.
#[derive(Debug)]
pub struct BoundedLines<R> {
    inner: R,
    /// Bytes read since the last `\n`.
    open: usize,
    max: usize,
}

impl<R: Read> BoundedLines<R> {
    /// `inner` with lines of at most `max` bytes.
    pub fn new(inner: R, max: usize) -> Self {
        Self {
            inner,
            open: 0,
            max,
        }
    }
}

impl<R: Read> Read for BoundedLines<R> {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        // never hand out more than the line may still take: the line's end is then seen
        // before a reader above could hold more than `max` bytes of it
        let room = (self.max - self.open.min(self.max)).max(1);
        let n = buf.len().min(room);
        let got = self.inner.read(&mut buf[..n])?;
        let read = &buf[..got];
        self.open = match read.iter().rposition(|&b| b == b'\n') {
            Some(last) => got - last - 1,
            None => self.open + got,
        };
        if self.open > self.max {
            return Err(Error::new(
                ErrorKind::InvalidData,
                format!(
                    "a line is longer than {} bytes (no line end): not a text table",
                    self.max
                ),
            ));
        }
        Ok(got)
    }
}

/// A CSV table's column names, from its header row, found by name: what every reader of a CSV
/// table aerostat reads does first.
#[derive(Debug, Clone)]
pub struct Columns(csv::StringRecord);

impl Columns {
    /// The header row of `reader`, or why it has none (`no header (…)`).
    ///
    /// # Errors
    /// The reader's error, as text: the caller names the file.
    pub fn of<R: Read>(reader: &mut csv::Reader<R>) -> std::result::Result<Self, String> {
        reader
            .headers()
            .map(|h| Self(h.clone()))
            .map_err(|e| format!("no header ({e})"))
    }

    /// Where column `name` is, if the table has it.
    pub fn find(&self, name: &str) -> Option<usize> {
        self.0.iter().position(|h| h == name)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::io::BufRead;

    #[test]
    fn lines_within_the_bound_pass_and_a_longer_one_fails_at_the_bound() {
        let text = b"a,b\n1,2\n".repeat(1000);
        let mut out = Vec::new();
        BoundedLines::new(&text[..], 4)
            .read_to_end(&mut out)
            .unwrap();
        assert_eq!(out, text);
        // a line of 5 bytes where 4 are allowed
        let mut r = std::io::BufReader::new(BoundedLines::new(&b"ok\nlonger\n"[..], 4));
        let mut line = String::new();
        r.read_line(&mut line).unwrap();
        assert_eq!(line, "ok\n");
        line.clear();
        let e = r.read_line(&mut line).unwrap_err();
        assert_eq!(e.kind(), ErrorKind::InvalidData);
        assert!(e.to_string().contains("longer than 4 bytes"), "{e}");
        // an endless source without line ends stops after the bound, not at the end
        let mut endless = std::io::BufReader::new(BoundedLines::new(std::io::repeat(b'0'), 1024));
        let mut held = Vec::new();
        let e = endless.read_until(b'\n', &mut held).unwrap_err();
        assert_eq!(e.kind(), ErrorKind::InvalidData);
        assert!(held.len() <= 1024, "{} bytes held", held.len());
    }

    #[test]
    fn only_regular_files_of_a_bounded_size_are_read_whole() {
        let dir = tempfile::tempdir().unwrap();
        let f = dir.path().join("a.txt");
        std::fs::write(&f, "hello").unwrap();
        assert_eq!(read_whole(&f, 5).unwrap(), b"hello");
        let e = read_whole(&f, 4).unwrap_err();
        assert!(e.to_string().contains("5 bytes, over the 4"), "{e}");
        let e = read_whole(dir.path(), 100).unwrap_err();
        assert!(e.to_string().contains("a folder"), "{e}");
        if Path::new("/dev/zero").exists() {
            let e = open_regular(Path::new("/dev/zero")).unwrap_err();
            assert_eq!(e.kind(), ErrorKind::InvalidInput);
            assert!(e.to_string().contains("not a regular file"), "{e}");
        }
    }
}
