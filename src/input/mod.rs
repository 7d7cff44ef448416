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
//! The bounds are constants of these modules, each documented with why it is what it is.

pub mod columnar;
pub mod text;
