//! Measured inputs: the winds a site measures, read from the files they come in — a wind
//! profile's CSV, a University of Wyoming or SPC sounding, an IGRA 2 station file and NOAA's
//! station list, a set of profiles (a folder, an IGRA 2 file, a long table) — each level's
//! height above the ground, the ground itself, and the record of where the levels came from.
//! Below the parameters (`config` holds what a reader gives, never the other way round), above
//! the bounded readers of foreign files ([`crate::input`]).
//!
//! - [`sounding`]: the profile readers (CSV, Wyoming TEXT:LIST and TEXT:CSV, SPC), the
//!   ground rule, the record of a profile's source;
//! - [`igra`]: IGRA 2 station files, one sounding at a time, and NOAA's station list;
//! - [`hypsometry`]: heights of levels given by pressure alone (the hypsometric equation);
//! - [`wind_file`]: a wind file's format detected and the file read by its format's reader
//!   (above `sounding` and `igra`, so neither imports the other);
//! - [`profiles`]: a set of profiles, streamed with its date, hour and month filters.

pub mod hypsometry;
pub mod igra;
pub mod profiles;
pub mod sounding;
pub mod wind_file;
