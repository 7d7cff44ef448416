//! A set of measured wind profiles (a site's climate), read one profile at a time:
//!
//! - a **folder** of sounding files, one profile per file in any format `--wind-profile`
//!   reads (CSV, Wyoming, SPC), in the order of their names; an IGRA 2 file in it gives all
//!   its soundings;
//! - an **IGRA 2** station file ([`super::igra`]);
//! - a **long table**, CSV or Parquet: `profile_id, height_m, speed_m_per_s[, direction_deg]
//!   [, weight][, time]`, one row per level, the rows of a profile together (heights above
//!   ground, sorted here, a level below the ground or at a height already given skipped; the
//!   first row's weight and time are the profile's).
//!
//! The filters (`--from`, `--to`, `--hours`, `--months`) keep the profiles whose time passes
//! them; a profile that cannot be used (too few levels, no wind near the ground, a bad cell)
//! is an [`Item::Skipped`] with its reason — reported, never silently dropped. Nothing holds
//! more than one profile (plus, for a long table, the ids seen, to tell a profile whose rows
//! are apart).

use std::io::BufRead;
use std::path::{Path, PathBuf};

use serde::Serialize;

use super::igra::{self, IgraReader, Stamp};
use crate::error::{Error, Result};

mod item;
mod table;

use item::{open_text, usable};
pub use item::{
    parse_stamp, Filters, Item, Profile, LOWEST_LEVEL_MAX_M, MAX_LEVELS_PER_PROFILE,
    MAX_TEXT_CELL_BYTES, MAX_WEIGHT,
};
use table::{table_csv, table_parquet};

/// How a set of profiles is stored.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum SetFormat {
    /// A folder of sounding files.
    Folder,
    /// An IGRA 2 station file.
    Igra,
    /// A long table in CSV.
    TableCsv,
    /// A long table in Parquet.
    TableParquet,
}

impl SetFormat {
    /// Its name, as outputs write it (the serde name: `table_csv`).
    pub fn name(self) -> &'static str {
        match self {
            SetFormat::Folder => "folder",
            SetFormat::Igra => "igra",
            SetFormat::TableCsv => "table_csv",
            SetFormat::TableParquet => "table_parquet",
        }
    }
}

/// A set of profiles on disk and the filters that select from it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ProfileSet {
    /// The folder or file.
    pub path: PathBuf,
    /// How it is stored (detected from the path and the content).
    pub format: SetFormat,
    /// The filters.
    pub filters: Filters,
    /// The soundings' ground: the altitude given (a request sets it from its design), and
    /// NOAA's station list ([`igra::Ground`]).
    #[serde(skip)]
    pub ground: igra::Ground,
}

impl ProfileSet {
    /// The set at `path`: a folder, an IGRA 2 file (detected from its first line), a Parquet
    /// file (`.parquet`) or a CSV long table.
    ///
    /// # Errors
    /// [`Error::Config`] naming the path when it cannot be read.
    pub fn open(path: &Path, filters: Filters) -> Result<Self> {
        let meta = std::fs::metadata(path).map_err(|e| {
            Error::config_from(
                format!("`profiles` {}: cannot read ({e})", path.display()),
                e,
            )
        })?;
        let format = if meta.is_dir() {
            SetFormat::Folder
        } else if !meta.is_file() {
            return Err(Error::config(format!(
                "`profiles` {}: not a regular file (a device, FIFO or socket): give a file or \
                 a folder",
                path.display()
            )));
        } else if path.extension().is_some_and(|e| e == "parquet") {
            SetFormat::TableParquet
        } else if igra::looks_like(&head(path)?) {
            SetFormat::Igra
        } else {
            SetFormat::TableCsv
        };
        Ok(Self {
            path: path.to_path_buf(),
            format,
            filters,
            ground: igra::Ground::default(),
        })
    }

    /// The set with NOAA's station list read from `path` (the elevations of IGRA 2
    /// stations, for soundings whose surface has no height).
    ///
    /// # Errors
    /// [`igra::Stations::read`]'s.
    pub fn with_stations(mut self, path: Option<&Path>) -> Result<Self> {
        self.ground.stations = match path {
            Some(p) => Some(std::sync::Arc::new(igra::Stations::read(p)?)),
            None => None,
        };
        Ok(self)
    }

    /// The profiles, one at a time, in the order of the source (filtered).
    ///
    /// # Errors
    /// [`Error::Config`] for a source that cannot be opened; each item an error when the
    /// source cannot be read further (a profile that cannot be used is an
    /// [`Item::Skipped`], not an error).
    pub fn items(&self) -> Result<Box<dyn Iterator<Item = Result<Item>> + Send + '_>> {
        Ok(match self.format {
            SetFormat::Folder => Box::new(folder(&self.path, &self.filters, &self.ground)?),
            SetFormat::Igra => Box::new(igra_items(
                open_text(&self.path)?,
                self.path.display().to_string(),
                &self.filters,
                &self.ground,
            )),
            SetFormat::TableCsv => Box::new(table_csv(&self.path, &self.filters)?),
            SetFormat::TableParquet => Box::new(table_parquet(&self.path, &self.filters)?),
        })
    }
}

fn head(path: &Path) -> Result<String> {
    use std::io::Read;
    let mut buf = Vec::with_capacity(4096);
    crate::input::text::open_regular(path)
        .and_then(|(f, _)| f.take(4096).read_to_end(&mut buf))
        .map_err(|e| {
            Error::config_from(
                format!("`profiles` {}: cannot read ({e})", path.display()),
                e,
            )
        })?;
    Ok(String::from_utf8_lossy(&buf).into_owned())
}

fn igra_items<'a, R: BufRead + Send + 'a>(
    reader: R,
    name: String,
    filters: &'a Filters,
    ground: &igra::Ground,
) -> impl Iterator<Item = Result<Item>> + Send + 'a {
    let mut r = IgraReader::new(reader, &name, ground.clone());
    let mut line = 0usize;
    // a sounding without an hour (99) that the other filters keep is reported under --hours
    let hourless = |h: &igra::Header| {
        h.stamp.hour.is_none()
            && !filters.hours.is_empty()
            && filters.keeps(Some(&Stamp {
                hour: Some(filters.hours[0]),
                ..h.stamp
            }))
    };
    std::iter::from_fn(move || {
        let s = match r.next_kept(&|h| filters.keeps(Some(&h.stamp)) || hourless(h))? {
            Ok(s) => s,
            Err(e) => return Some(Err(e)),
        };
        line += 1;
        let (id, time) = s.header.as_ref().map_or_else(
            || (format!("{name} sounding {line}"), None),
            |h| (h.id(), Some(h.stamp.to_string())),
        );
        if s.header.as_ref().is_some_and(hourless) {
            return Some(Ok(Item::Skipped {
                id,
                time,
                reason: "no hour (HOUR 99, RELTIME 9999), and the hours filter selects by hour"
                    .into(),
            }));
        }
        Some(Ok(match s.profile {
            Ok(p) => usable(p, id, time, 1.0),
            Err(reason) => Item::Skipped { id, time, reason },
        }))
    })
}

fn folder<'a>(
    path: &Path,
    filters: &'a Filters,
    ground: &'a igra::Ground,
) -> Result<impl Iterator<Item = Result<Item>> + Send + 'a> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(path)
        .map_err(|e| {
            Error::config_from(
                format!("`profiles` {}: cannot list ({e})", path.display()),
                e,
            )
        })?
        .flatten()
        .map(|e| e.path())
        .filter(|p| {
            p.is_file()
                && !p
                    .file_name()
                    .and_then(|n| n.to_str())
                    .is_some_and(|n| n.starts_with('.'))
        })
        .collect();
    files.sort();
    let mut files = files.into_iter();
    let mut inner: Option<Box<dyn Iterator<Item = Result<Item>> + Send + 'a>> = None;
    Ok(std::iter::from_fn(move || loop {
        if let Some(it) = inner.as_mut() {
            if let Some(x) = it.next() {
                return Some(x);
            }
            inner = None;
        }
        let file = files.next()?;
        let id = file
            .file_name()
            .map_or(String::new(), |n| n.to_string_lossy().into_owned());
        if let Err(e) = crate::cancel::check() {
            return Some(Err(e));
        }
        let cannot = |reason: String| Item::Skipped {
            id: id.clone(),
            time: None,
            reason,
        };
        // an IGRA 2 station file (often hundreds of MB) is streamed, a sounding read whole
        if head(&file).is_ok_and(|h| igra::looks_like(&h)) {
            match open_text(&file) {
                Ok(lines) => inner = Some(Box::new(igra_items(lines, id, filters, ground))),
                Err(e) => return Some(Ok(cannot(e.reason()))),
            }
            continue;
        }
        let text =
            match crate::input::text::read_whole(&file, crate::input::text::MAX_WHOLE_FILE_BYTES) {
                Ok(b) => String::from_utf8_lossy(&b).into_owned(),
                Err(e) => return Some(Ok(cannot(format!("cannot read ({e})")))),
            };
        match super::wind_file::parse(&text, None, &file.display().to_string(), ground.given_m) {
            Ok(s) => {
                let stamp = s.source.time.as_deref().and_then(parse_stamp);
                let time = stamp
                    .map(|t| t.to_string())
                    .or_else(|| s.source.time.clone());
                if !filters.keeps(stamp.as_ref()) {
                    if stamp.is_none() {
                        return Some(Ok(Item::Skipped {
                            id,
                            time,
                            reason: "no time that the date, hour and month filters can \
                                     read (they select by time)"
                                .into(),
                        }));
                    }
                    continue;
                }
                return Some(Ok(usable(s, id, time, 1.0)));
            }
            Err(e) => {
                return Some(Ok(Item::Skipped {
                    id,
                    time: None,
                    reason: e.reason(),
                }))
            }
        }
    }))
}

/// The columns of a long table.
#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn times_are_read_in_iso_8601_and_as_soundings_write_them() {
        let s = parse_stamp("2018-12-22T12:00:00").unwrap();
        assert_eq!((s.year, s.month, s.day, s.hour), (2018, 12, 22, Some(12)));
        assert_eq!(parse_stamp("2018-12-22 06:00").unwrap().hour, Some(6));
        assert_eq!(parse_stamp("2018-12-22").unwrap().hour, None);
        let w = parse_stamp("181222/1200").unwrap();
        assert_eq!((w.year, w.month, w.hour), (2018, 12, Some(12)));
        assert_eq!(parse_stamp("990101/0000").unwrap().year, 1999);
        for bad in ["", "2018-13-01", "2018-12-22T25", "yesterday", "18122/1200"] {
            assert!(
                parse_stamp(bad).is_none_or(|s| s.hour.is_none() && bad.len() == 10),
                "{bad}"
            );
        }
        assert!(parse_stamp("2018-13-01").is_none());
    }

    #[test]
    fn filters_keep_dates_hours_and_months_and_wrap_a_range_of_months() {
        let f = Filters::parse(
            Some("2018-06-01"),
            Some("2019-02-28"),
            Some("0,12"),
            Some("11-2"),
            ["from", "to", "hours", "months"],
        )
        .unwrap();
        assert_eq!(f.months, vec![1, 2, 11, 12]);
        let at = |y, m, d, h| Stamp {
            year: y,
            month: m,
            day: d,
            hour: h,
        };
        assert!(f.keeps(Some(&at(2018, 12, 22, Some(12)))));
        assert!(f.keeps(Some(&at(2019, 2, 28, Some(0)))));
        assert!(!f.keeps(Some(&at(2019, 3, 1, Some(0)))), "after --to");
        assert!(!f.keeps(Some(&at(2018, 7, 1, Some(0)))), "July");
        assert!(!f.keeps(Some(&at(2018, 12, 22, Some(6)))), "06Z");
        assert!(!f.keeps(Some(&at(2018, 12, 22, None))), "no hour");
        assert!(!f.keeps(None), "no time with filters set");
        assert!(Filters::default().keeps(None));
        for (args, field) in [
            ((Some("2018-6-1"), None, None, None), "from"),
            ((Some("2019-01-01"), Some("2018-01-01"), None, None), "to"),
            ((None, None, Some("24"), None), "hours"),
            ((None, None, None, Some("0-3")), "months"),
        ] {
            let e = Filters::parse(
                args.0,
                args.1,
                args.2,
                args.3,
                ["from", "to", "hours", "months"],
            )
            .unwrap_err()
            .to_string();
            assert!(e.starts_with(field), "{e}");
        }
    }

    fn dir_with(files: &[(&str, &str)]) -> tempfile::TempDir {
        let d = tempfile::tempdir().unwrap();
        for (n, t) in files {
            std::fs::write(d.path().join(n), t).unwrap();
        }
        d
    }

    fn ids(set: &ProfileSet) -> Vec<(String, bool)> {
        set.items()
            .unwrap()
            .map(|i| match i.unwrap() {
                Item::Profile(p) => (p.id, true),
                Item::Skipped { id, .. } => (id, false),
            })
            .collect()
    }

    #[test]
    fn a_set_format_is_named_as_its_serde_name() {
        for f in [
            SetFormat::Folder,
            SetFormat::Igra,
            SetFormat::TableCsv,
            SetFormat::TableParquet,
        ] {
            assert_eq!(serde_json::to_value(f).unwrap(), f.name());
        }
    }

    #[test]
    fn a_long_table_gives_its_profiles_in_order_and_reports_the_bad_ones() {
        let d = dir_with(&[(
            "t.csv",
            "profile_id,height_m,speed_m_per_s,direction_deg,weight,time\n\
             a,1000,8,280,2,2018-12-22T12:00:00\n\
             a,0,3,270,2,2018-12-22T12:00:00\n\
             a,500,5,275,2,2018-12-22T12:00:00\n\
             b,0,3,270,1,2018-12-23T00:00:00\n\
             b,10,x,270,1,2018-12-23T00:00:00\n\
             c,0,3,270,1,2018-12-23T12:00:00\n\
             d,800,3,270,1,2018-12-24T00:00:00\n\
             d,1500,3,270,1,2018-12-24T00:00:00\n\
             e,-120,3,270,1,2018-12-24T12:00:00\n\
             e,0,3,270,1,2018-12-24T12:00:00\n\
             e,900,5,280,1,2018-12-24T12:00:00\n\
             a,0,3,270,1,2018-12-25T00:00:00\n\
             a,10,3,270,1,2018-12-25T00:00:00\n",
        )]);
        let set = ProfileSet::open(&d.path().join("t.csv"), Filters::default()).unwrap();
        assert_eq!(set.format, SetFormat::TableCsv);
        let items: Vec<Item> = set.items().unwrap().map(|i| i.unwrap()).collect();
        let Item::Profile(a) = &items[0] else {
            panic!("{:?}", items[0])
        };
        // sorted by height; the weight and time of the first row
        assert_eq!(a.sounding.heights_m, vec![0.0, 500.0, 1000.0]);
        assert_eq!(a.sounding.directions_deg, vec![270.0, 275.0, 280.0]);
        assert_eq!(a.weight, 2.0);
        assert_eq!(a.time.as_deref(), Some("2018-12-22T12:00Z"));
        let reason = |k: usize| match &items[k] {
            Item::Skipped { reason, .. } => reason.clone(),
            other => panic!("{other:?}"),
        };
        assert!(
            reason(1).contains("row 5: speed_m_per_s = \"x\""),
            "{}",
            reason(1)
        );
        assert!(reason(2).contains("1 usable levels"), "{}", reason(2));
        assert!(reason(3).contains("no wind below 800 m"), "{}", reason(3));
        // a level below the ground is skipped, not the profile
        let Item::Profile(e) = &items[4] else {
            panic!("{:?}", items[4])
        };
        assert_eq!(e.sounding.heights_m, vec![0.0, 900.0]);
        assert_eq!(e.sounding.source.levels_skipped, 1);
        assert!(reason(5).contains("again at row 12"), "{}", reason(5));
        assert_eq!(items.len(), 6);
        // a month filter
        let dec22 =
            Filters::parse(Some("2018-12-22"), Some("2018-12-22"), None, None, ["a"; 4]).unwrap();
        let set = ProfileSet::open(&d.path().join("t.csv"), dec22).unwrap();
        assert_eq!(ids(&set), vec![("a".to_owned(), true)]);
    }

    #[test]
    fn an_igra_sounding_without_an_hour_is_reported_under_an_hour_filter() {
        use crate::measured::igra::tests::{header, record};
        let mut text = String::new();
        for (day, hour) in [(1, 0), (2, 99), (3, 12)] {
            text.push_str(&header("X", 2000, 1, day, hour, 2));
            text.push('\n');
            text.push_str(&record((2, 1), 97_000, 100, 90, 10));
            text.push('\n');
            text.push_str(&record((1, 0), 85_000, 1500, 90, 20));
            text.push('\n');
        }
        // RELTIME is written as 1115 by the helper: an unknown HOUR takes its hour (11)
        let text = text.replace("02 99 1115", "02 99 9999");
        let d = dir_with(&[("x.txt", &text)]);
        let midnight = Filters::parse(None, None, Some("0"), None, ["a"; 4]).unwrap();
        let set = ProfileSet::open(&d.path().join("x.txt"), midnight).unwrap();
        assert_eq!(set.format, SetFormat::Igra);
        let items: Vec<Item> = set.items().unwrap().map(|i| i.unwrap()).collect();
        assert_eq!(items.len(), 2, "{items:?}");
        assert!(matches!(&items[0], Item::Profile(p) if p.id == "X:2000010100"));
        assert!(
            matches!(&items[1], Item::Skipped { reason, .. } if reason.contains("no hour")),
            "{:?}",
            items[1]
        );
    }

    /// Every reader stops at the cancel token within a few thousand rows, even where the filters
    /// skip every profile (no item to hand a caller that checks between items).
    #[test]
    fn a_cancelled_read_stops_inside_each_reader() {
        use crate::measured::igra::tests::{header, record};
        let mut csv = String::from("profile_id,height_m,speed_m_per_s,time\n");
        let mut igra = String::new();
        for k in 0..20_000 {
            csv.push_str(&format!("p{k},0,3,2000-01-01\np{k},900,6,2000-01-01\n"));
            igra.push_str(&header("X", 2000, 1, 1 + k % 28, 0, 2));
            igra.push('\n');
            igra.push_str(&record((2, 1), 97_000, 100, 90, 10));
            igra.push('\n');
            igra.push_str(&record((1, 0), 85_000, 1500, 90, 20));
            igra.push('\n');
        }
        let parquet = {
            use arrow_array::{ArrayRef, Float64Array, RecordBatch, StringArray};
            let n = 40_000;
            let columns: Vec<(&str, ArrayRef)> = vec![
                (
                    "profile_id",
                    std::sync::Arc::new(StringArray::from(
                        (0..n).map(|k| format!("p{}", k / 2)).collect::<Vec<_>>(),
                    )),
                ),
                (
                    "height_m",
                    std::sync::Arc::new(Float64Array::from(
                        (0..n).map(|k| 900.0 * (k % 2) as f64).collect::<Vec<_>>(),
                    )),
                ),
                (
                    "speed_m_per_s",
                    std::sync::Arc::new(Float64Array::from(vec![3.0; n])),
                ),
                (
                    "time",
                    std::sync::Arc::new(StringArray::from(vec!["2000-01-01"; n])),
                ),
            ];
            let batch = RecordBatch::try_from_iter(columns).unwrap();
            let mut out = Vec::new();
            let mut w =
                parquet::arrow::ArrowWriter::try_new(&mut out, batch.schema(), None).unwrap();
            w.write(&batch).unwrap();
            w.close().unwrap();
            out
        };
        let d = tempfile::tempdir().unwrap();
        std::fs::write(d.path().join("t.csv"), &csv).unwrap();
        std::fs::write(d.path().join("t.parquet"), &parquet).unwrap();
        std::fs::write(d.path().join("x.txt"), &igra).unwrap();
        // no profile passes: June only
        let june = Filters::parse(None, None, None, Some("6"), ["a"; 4]).unwrap();
        for name in ["t.csv", "t.parquet", "x.txt"] {
            let set = ProfileSet::open(&d.path().join(name), june.clone()).unwrap();
            // without a token: read to the end, nothing kept
            assert_eq!(set.items().unwrap().count(), 0, "{name}");
            let token = crate::cancel::Token::new();
            token.cancel();
            let first = crate::cancel::scope(&token, || set.items().unwrap().next());
            assert!(
                matches!(first, Some(Err(Error::Cancelled(_)))),
                "{name}: {first:?}"
            );
        }
    }

    #[test]
    fn a_folder_reads_each_file_as_a_profile_and_reports_the_unreadable() {
        let d = dir_with(&[
            ("b.csv", "height_m,speed_m_per_s\n0,3\n1000,8\n"),
            (
                "a.csv",
                "height_m,speed_m_per_s,direction_deg\n0,3,270\n1000,8,300\n",
            ),
            ("c.txt", "not a profile"),
            (".hidden", "x"),
        ]);
        let set = ProfileSet::open(d.path(), Filters::default()).unwrap();
        assert_eq!(set.format, SetFormat::Folder);
        assert_eq!(
            ids(&set),
            vec![
                ("a.csv".to_owned(), true),
                ("b.csv".to_owned(), true),
                ("c.txt".to_owned(), false)
            ]
        );
        // a filter by time: files without a time are reported
        let june = Filters::parse(None, None, None, Some("6"), ["a"; 4]).unwrap();
        let set = ProfileSet::open(d.path(), june).unwrap();
        assert!(ids(&set).iter().all(|(_, ok)| !ok));
    }
}
