//! `aerostat climate`: one design (D, L) in every profile of a set — rows to a file as they
//! are computed, the summary printed; `--shard I/N` for one part of the set, `--merge` to
//! combine the parts.

use anyhow::{bail, Context, Result};
use clap::Args;
use std::io::Write;
use std::path::{Path, PathBuf};

use aerostat::climate::{self, ClimateRow, Summary};
use aerostat::request::{self, ClimateDesign, Names};
use aerostat::robust::Objective;
use aerostat::sweep::Shard;

use super::flags::{DesignArgs, DesignConstraintArgs, ProfileSetArgs};
use super::report;

pub mod parquet;

/// `aerostat climate`.
#[derive(Debug, Args)]
pub struct ClimateArgs {
    /// Balloon diameter D [m].
    #[arg(
        long = "d-m",
        value_name = "M",
        allow_hyphen_values = true,
        required_unless_present = "merge"
    )]
    pub d_m: Option<f64>,
    /// Released tether length L [m].
    #[arg(
        long = "l-m",
        value_name = "M",
        allow_hyphen_values = true,
        required_unless_present = "merge"
    )]
    pub l_m: Option<f64>,
    /// The profiles.
    #[command(flatten)]
    pub profiles: ProfileSetArgs,
    /// The requirements each profile is checked against.
    #[command(flatten)]
    pub requirements: DesignConstraintArgs,
    /// Print {"design", "summary", "rows"} as JSON (rows left out when -o writes them).
    #[arg(long)]
    pub json: bool,
    /// Write the rows (.csv, .parquet or .json by extension), one per profile.
    #[arg(long, short = 'o', value_name = "FILE")]
    pub out: Option<PathBuf>,
    /// Evaluate one part of the set: I/N (blocks of profiles, round robin); needs
    /// -o PART.parquet, combined by --merge.
    #[arg(long, value_name = "I/N", allow_hyphen_values = true)]
    pub shard: Option<String>,
    /// Combine Parquet parts (files, or folders of them) written with --shard: their rows in
    /// the source's order and the summary of them all.
    #[arg(long, value_name = "PART", num_args = 1.., conflicts_with_all = ["d_m", "l_m", "profiles", "shard"])]
    pub merge: Vec<PathBuf>,
    /// The design parameters (all but the diameter, which is --d-m).
    #[command(flatten)]
    pub design: DesignArgs,
}

/// What the JSON prints.
#[derive(serde::Serialize)]
struct Doc<'a> {
    design: &'a ClimateDesign,
    summary: &'a Summary,
    #[serde(skip_serializing_if = "Option::is_none")]
    rows: Option<&'a [ClimateRow]>,
    #[serde(skip_serializing_if = "Option::is_none")]
    rows_file: Option<String>,
}

impl TryFrom<&ClimateArgs> for request::Climate {
    type Error = anyhow::Error;

    fn try_from(a: &ClimateArgs) -> Result<Self> {
        let Some(set) = a.profiles.set()? else {
            bail!("aerostat climate needs --profiles SOURCE (or --merge PARTS)");
        };
        let shard = a.shard.as_deref().map(Shard::parse).transpose()?;
        let requirements = a.requirements.resolve(0.0, 0.0, Objective::Diameter);
        Ok(Self::new(
            &a.design.overrides(),
            a.d_m.unwrap_or(f64::NAN),
            a.l_m.unwrap_or(f64::NAN),
            set,
            requirements,
            shard,
            Names::Flags,
        )?)
    }
}

/// The kinds of rows file.
enum RowsFile {
    Csv,
    Parquet,
    Json,
}

fn rows_file(path: &Path) -> Result<RowsFile> {
    Ok(match path.extension().and_then(|e| e.to_str()) {
        Some("csv") => RowsFile::Csv,
        Some("parquet") => RowsFile::Parquet,
        Some("json") => RowsFile::Json,
        _ => bail!(
            "-o {}: the extension must be .csv, .parquet or .json",
            path.display()
        ),
    })
}

/// Where a climate's rows go, a chunk at a time.
type Sink<'a> = dyn FnMut(&[ClimateRow]) -> aerostat::Result<()> + 'a;

/// Stream the rows of `produce` to `path` (atomically) as they come.
fn write_rows(
    path: &Path,
    meta: &ClimateDesign,
    produce: &mut dyn FnMut(&mut Sink<'_>) -> aerostat::Result<Summary>,
) -> Result<Summary> {
    let kind = rows_file(path)?;
    let mut summary = None;
    aerostat::output::write_atomically(path, |file| {
        let fail = |e: aerostat::Error| e.to_string();
        match kind {
            RowsFile::Csv => {
                let mut w = csv::Writer::from_writer(file);
                summary = Some(
                    produce(&mut |rows| {
                        for r in rows {
                            w.serialize(r)
                                .map_err(|e| aerostat::Error::io_from(e.to_string(), e))?;
                        }
                        Ok(())
                    })
                    .map_err(fail)?,
                );
                w.flush().map_err(|e| e.to_string())
            }
            RowsFile::Parquet => {
                let json = serde_json::to_string(meta).map_err(|e| e.to_string())?;
                let mut w = parquet::ClimateParquet::new(file, &json).map_err(fail)?;
                summary = Some(produce(&mut |rows| w.write(rows)).map_err(fail)?);
                w.finish().map_err(fail)
            }
            RowsFile::Json => {
                let mut all = Vec::new();
                summary = Some(
                    produce(&mut |rows| {
                        all.extend_from_slice(rows);
                        Ok(())
                    })
                    .map_err(fail)?,
                );
                serde_json::to_writer(file, &all).map_err(|e| e.to_string())
            }
        }
    })?;
    summary.context("no summary")
}

/// The `--json` document of a climate (rows included) and the exit code: what `/api/climate`
/// answers.
pub fn json(a: &ClimateArgs) -> Result<(Vec<u8>, u8)> {
    if !a.merge.is_empty() || a.out.is_some() || a.shard.is_some() {
        bail!("--merge, -o and --shard write or read files: not for a JSON answer");
    }
    let request = request::Climate::try_from(a)?;
    let doc = request.document()?;
    let design = request.design();
    let body = Doc {
        design: &design,
        summary: &doc.summary,
        rows: Some(&doc.rows),
        rows_file: None,
    };
    Ok((serde_json::to_vec(&body)?, 0))
}

pub fn run(a: ClimateArgs) -> Result<u8> {
    if !a.merge.is_empty() {
        return merge(&a);
    }
    let request = request::Climate::try_from(&a)?;
    if request.shard.is_some()
        && !matches!(a.out.as_deref().map(rows_file), Some(Ok(RowsFile::Parquet)))
    {
        bail!("--shard writes a part: give -o PART.parquet (combined by aerostat climate --merge)");
    }
    let design = request.design();
    let (summary, rows) = match &a.out {
        Some(path) => {
            let s = write_rows(path, &design, &mut |sink| request.answer(sink))?;
            (s, None)
        }
        None => {
            let doc = request.document()?;
            (doc.summary, Some(doc.rows))
        }
    };
    print(&a, &design, &summary, rows.as_deref())
}

fn print(
    a: &ClimateArgs,
    design: &ClimateDesign,
    summary: &Summary,
    rows: Option<&[ClimateRow]>,
) -> Result<u8> {
    let mut out = std::io::stdout().lock();
    if a.json {
        let doc = Doc {
            design,
            summary,
            rows,
            rows_file: a.out.as_ref().map(|p| p.display().to_string()),
        };
        serde_json::to_writer(&mut out, &doc)?;
        writeln!(out)?;
    } else {
        write!(out, "{}", report::ClimateReport { design, summary })?;
        if let Some(p) = &a.out {
            writeln!(out, "rows → {}", p.display())?;
        }
    }
    Ok(0)
}

/// The part files of `paths` (files as given, folders' `.parquet` files by name).
fn parts(paths: &[PathBuf]) -> Result<Vec<PathBuf>> {
    let mut out = Vec::new();
    for p in paths {
        if p.is_dir() {
            let mut files: Vec<PathBuf> = std::fs::read_dir(p)
                .with_context(|| format!("--merge {}: cannot list", p.display()))?
                .flatten()
                .map(|e| e.path())
                // a temporary sibling of a part being written starts with a dot
                .filter(|f| {
                    f.extension().is_some_and(|e| e == "parquet")
                        && !f
                            .file_name()
                            .and_then(|n| n.to_str())
                            .is_some_and(|n| n.starts_with('.'))
                })
                .collect();
            files.sort();
            out.extend(files);
        } else {
            out.push(p.clone());
        }
    }
    if out.is_empty() {
        bail!("--merge: no .parquet parts in {:?}", paths);
    }
    Ok(out)
}

fn merge(a: &ClimateArgs) -> Result<u8> {
    let mut rows = Vec::new();
    let mut design: Option<ClimateDesign> = None;
    let mut shards: Vec<Shard> = Vec::new();
    for part in parts(&a.merge)? {
        let (meta, mut r) = parquet::read(&part)?;
        let d: ClimateDesign = serde_json::from_str(&meta)
            .with_context(|| format!("{}: the climate metadata cannot be read", part.display()))?;
        let shard = Shard::parse(&d.shard).with_context(|| {
            format!("{}: not a shard (written without --shard)", part.display())
        })?;
        let same = ClimateDesign {
            shard: String::new(),
            ..d.clone()
        };
        match &design {
            None => design = Some(same),
            Some(first) if *first != same => bail!(
                "{}: a part of another climate (design, requirements or profiles differ from \
                 the first part's)",
                part.display()
            ),
            Some(_) => {}
        }
        if shards.contains(&shard) {
            bail!("{}: shard {} given twice", part.display(), d.shard);
        }
        shards.push(shard);
        rows.append(&mut r);
    }
    let design = design.context("no parts")?;
    let n = shards[0].count;
    let mut have: Vec<usize> = shards.iter().map(|s| s.index).collect();
    have.sort_unstable();
    if shards.iter().any(|s| s.count != n) || have != (1..=n).collect::<Vec<_>>() {
        bail!(
            "--merge: the parts are shards {:?} of {n}; every shard 1..={n} is needed once",
            have
        );
    }
    let (rows, summary) = climate::merge(rows)?;
    if let Some(path) = &a.out {
        let mut once = Some(rows.clone());
        let s = summary.clone();
        write_rows(path, &design, &mut |sink| {
            if let Some(r) = once.take() {
                sink(&r)?;
            }
            Ok(s.clone())
        })?;
    }
    print(
        a,
        &design,
        &summary,
        (a.out.is_none()).then_some(rows.as_slice()),
    )
}
