//! The API of `aerostat serve`: a request's path and parameters as the command line they stand
//! for, parsed by the CLI's own parser and run in-process; the answers' HTTP statuses; the page's
//! helpers (`/api/flags`, `/api/map`).

use anyhow::{anyhow, bail, Context, Result};
use clap::{CommandFactory, FromArgMatches};
use std::path::{Path, PathBuf};

use super::endpoints::{self, Answer, Takes, ENDPOINTS};
use super::scratch::{
    Scratch, BODY_FILE, PROFILES_FILE, PROFILES_PARQUET, STATIONS_FILE, TARGETS_FILE, WIND_FILE,
};
use super::{Reply, Server};
use crate::cli::args::{Cli, Command};
use crate::cli::plot::PlotCommand;

/// Flags a request may not give: they name files of the server's machine (the database is the
/// server's own), or choose the output format, which the API fixes.
const REFUSED_FLAGS: [&str; 9] = [
    "out",
    "o",
    "json",
    "config",
    "wind_profile",
    "db",
    "rebuild",
    "resume",
    "help",
];

/// Diameters at most in a `/api/map` grid (the page draws one quad per cell).
const MAP_COLUMNS: usize = 120;

/// What a request answers with.
enum Output {
    /// The command's `--json` document.
    Json,
    /// The figure `aerostat plot KIND` writes to this file, in this format.
    Figure(PathBuf, &'static str),
    /// `/api/map`: the data of `aerostat plot map`, with the targets' isolines if given.
    Map(Option<(f64, f64)>),
}

/// The work of one request, run by a worker.
pub(super) type Job = Box<dyn FnOnce() -> Reply + Send>;

/// The files a request uploads.
pub(super) enum Body<'a> {
    /// None (a GET, or an empty POST).
    None,
    /// The body itself: the one file the endpoint takes (a batch's targets, a climate's
    /// profiles, else a wind profile).
    Raw(&'a [u8]),
    /// The parts of a `multipart/form-data` body, by name ([`super::form::PARTS`]).
    Parts(Vec<(String, &'a [u8])>),
}

/// Whether `/api/NAME` is an endpoint that runs a command.
pub(super) fn is_endpoint(name: &str) -> bool {
    endpoints::find(name).is_some()
}

/// The 404 message for `/api/NAME`: the endpoints, and why a command that is not one is not.
pub(super) fn no_endpoint(name: &str) -> String {
    let names: Vec<&str> = ENDPOINTS.iter().map(|e| e.name).collect();
    let why = endpoints::REFUSED
        .iter()
        .find(|(c, _)| *c == name)
        .map_or(String::new(), |(c, why)| {
            format!("; `aerostat {c}` is not served: {why}")
        });
    format!(
        "no endpoint /api/{name} (endpoints: {}, flags){why}",
        names.join(", ")
    )
}

/// Whether `arg` names a file (its value is a path).
fn names_a_file(arg: &clap::Arg) -> bool {
    arg.get_value_parser().type_id() == clap::value_parser!(PathBuf).type_id()
}

/// The CLI's definition, built once (a few hundred microseconds each time).
fn cli() -> &'static clap::Command {
    static CLI: std::sync::OnceLock<clap::Command> = std::sync::OnceLock::new();
    CLI.get_or_init(Cli::command)
}

impl Server {
    /// The work of `/api/NAME`: the command line it stands for, parsed now (a bad flag is an
    /// error before any work) and checked to name no file but the server's, run by the
    /// returned closure.
    pub(super) fn job(
        &self,
        name: &str,
        pairs: &[(String, String)],
        body: Body<'_>,
    ) -> Result<Job> {
        let endpoint = endpoints::find(name).ok_or_else(|| anyhow!("{}", no_endpoint(name)))?;
        let scratch = Scratch::new();
        let value = |key: &str| {
            pairs
                .iter()
                .find(|(k, _)| k == key)
                .map(|(_, v)| v.as_str())
        };
        // what it answers with, and the parameters the endpoint consumes itself
        let (output, own) = output_of(endpoint, pairs, &scratch)?;
        let words = endpoint.words;
        let root = cli();
        let mut leaf = root;
        for w in words {
            leaf = leaf
                .find_subcommand(w)
                .ok_or_else(|| anyhow!("{}", no_endpoint(name)))?;
        }
        let mut argv: Vec<String> = std::iter::once("aerostat")
            .chain(words.iter().copied())
            .map(String::from)
            .collect();
        // every parameter one argument, `--name=value`, or a bare `--name` for a switch: a
        // value can never become a flag of its own
        for (key, value) in pairs
            .iter()
            .filter(|(k, _)| !own.contains(&k.as_str()) && k != "body_table")
        {
            let long = key.replace('_', "-");
            let Some(arg) = leaf.get_arguments().find(|a| a.get_long() == Some(&long)) else {
                bail!(
                    "{key} is not a parameter of /api/{name} (parameters are the flags of \
                     `aerostat {}` with _ for -)",
                    words.join(" ")
                );
            };
            anyhow::ensure!(
                !REFUSED_FLAGS.contains(&key.as_str()) && !names_a_file(arg),
                "{key} cannot be given to the server (it reads or writes files of the server's machine, or is fixed by the API)"
            );
            if arg.get_action().takes_values() {
                argv.push(format!("--{long}={value}"));
            } else {
                match value.as_str() {
                    "" | "true" => argv.push(format!("--{long}")),
                    "false" => {}
                    v => bail!("{key} = {v:?} is invalid: a switch is true, false or empty"),
                }
            }
        }
        // the files the server gives the command itself
        let mut given: Vec<String> = Vec::new();
        let give = |argv: &mut Vec<String>, given: &mut Vec<String>, flag: &str, path: &Path| {
            let p = path.display().to_string();
            argv.push(format!("{flag}={p}"));
            given.push(p);
        };
        if let Output::Figure(out, _) = &output {
            give(&mut argv, &mut given, "--out", out);
        }
        // a site's set of profiles is the body of a climate, an availability design and their
        // figures; a batch's body its target list; any other's a measured wind profile
        let takes_profiles = endpoint.takes_profiles(|p| value(p).is_some());
        let takes_targets = endpoint.takes == Takes::Targets;
        let mut parts: Vec<(String, &[u8])> = match body {
            Body::None => Vec::new(),
            Body::Raw([]) => Vec::new(),
            Body::Raw(b) => {
                let part = if takes_targets {
                    "targets"
                } else if takes_profiles {
                    "profiles"
                } else {
                    "wind_profile"
                };
                vec![(part.to_owned(), b)]
            }
            Body::Parts(p) => p,
        };
        // a lifting body's coefficient table as the text of `body_table` (short tables) or
        // as a part of that name (any length)
        if let Some(table) = value("body_table").filter(|t| !t.is_empty()) {
            anyhow::ensure!(
                !parts.iter().any(|(n, _)| n == "body_table"),
                "body_table is given both as a parameter and as a part of the body: give one"
            );
            parts.push(("body_table".into(), table.as_bytes()));
        }
        let takes = |flag: &str| leaf.get_arguments().any(|a| a.get_long() == Some(flag));
        let mut trailing = None;
        for (part, bytes) in parts {
            match part.as_str() {
                "targets" if takes_targets => {
                    let targets = scratch.write(TARGETS_FILE, bytes)?;
                    given.push(targets.display().to_string());
                    trailing = Some(targets.display().to_string());
                }
                "profiles" if takes_profiles => {
                    let file = if bytes.starts_with(b"PAR1") {
                        PROFILES_PARQUET
                    } else {
                        PROFILES_FILE
                    };
                    let set = scratch.write(file, bytes)?;
                    give(&mut argv, &mut given, "--profiles", &set);
                }
                "wind_profile" if takes("wind-profile") && !takes_profiles => {
                    let profile = scratch.write(WIND_FILE, bytes)?;
                    give(&mut argv, &mut given, "--wind-profile", &profile);
                }
                "stations" if takes_profiles && takes("stations") => {
                    let file = scratch.write(STATIONS_FILE, bytes)?;
                    give(&mut argv, &mut given, "--stations", &file);
                }
                "body_table" if takes("body") => {
                    let file = scratch.write(BODY_FILE, bytes)?;
                    give(&mut argv, &mut given, "--body", &file);
                }
                other => {
                    bail!("/api/{name} takes no {other} (as a parameter or a part of the body)")
                }
            }
        }
        if takes_targets && trailing.is_none() {
            let targets = scratch.write(TARGETS_FILE, b"")?;
            given.push(targets.display().to_string());
            trailing = Some(targets.display().to_string());
        }
        if takes_profiles
            && !given
                .iter()
                .any(|g| g.ends_with(PROFILES_FILE) || g.ends_with(PROFILES_PARQUET))
        {
            bail!(
                "/api/{name} needs the profiles as the request's body (POST): a long table \
                 (CSV or Parquet: profile_id, height_m, speed_m_per_s[, direction_deg]) or \
                 an IGRA 2 station file"
            );
        }
        if endpoint.database {
            give(&mut argv, &mut given, "--db", &self.db);
        }
        if matches!(output, Output::Json) {
            argv.push("--json".into());
        }
        // the positional target list last, after `--` (a path starting with - stays a path)
        if let Some(t) = trailing {
            argv.extend(["--".into(), t]);
        }
        let matches = root.clone().try_get_matches_from(&argv).map_err(|e| {
            // clap's message without its usage and help lines
            let text = e.render().to_string();
            let first = text
                .lines()
                .filter(|l| !l.trim().is_empty())
                .take_while(|l| !l.starts_with("Usage:"))
                .collect::<Vec<_>>()
                .join(" ");
            anyhow!("{}", scratch.hide(first.trim_start_matches("error: ")))
        })?;
        check_files(&matches, words, &given)?;
        let cli = Cli::from_arg_matches(&matches).map_err(|e| anyhow!("{e}"))?;
        let seeds = match &self.seed_cache {
            Some((dir, entries)) => Seeds::Bounded(dir.clone(), *entries),
            None => Seeds::Refused,
        };
        Ok(Box::new(move || {
            let reply = match run_parsed(cli.command, output, &seeds) {
                // a document that names the request's files (a climate's record of its set)
                // names them as the body instead
                Ok(r) if r.content_type == "application/json" => Reply {
                    body: scratch.hide(&String::from_utf8_lossy(&r.body)).into_bytes(),
                    ..r
                },
                Ok(r) => r,
                Err(e) => Reply::error(status_of(&e), &scratch.hide(&crate::cli::message(&e))),
            };
            drop(scratch); // the request's files, with their folder
            reply
        }))
    }
}

/// What `endpoint` answers with, and the parameters it consumes itself (`format`; the map's
/// targets `x_m`, `h_m`) among the request's `pairs`.
fn output_of(
    endpoint: &endpoints::Endpoint,
    pairs: &[(String, String)],
    scratch: &Scratch,
) -> Result<(Output, &'static [&'static str])> {
    let value = |key: &str| {
        pairs
            .iter()
            .find(|(k, _)| k == key)
            .map(|(_, v)| v.as_str())
    };
    Ok(match endpoint.answer {
        Answer::Figure => {
            let format: &'static str = match value("format").unwrap_or("svg") {
                "svg" => "svg",
                "png" => "png",
                other => bail!("format = {other:?} is invalid: must be svg or png"),
            };
            let out = scratch.path(&format!("figure.{format}"))?;
            (Output::Figure(out, format), &["format"])
        }
        Answer::MapData => {
            let number = |key: &str| -> Result<Option<f64>> {
                value(key)
                    .map(|v| {
                        v.parse::<f64>()
                            .ok()
                            .filter(|x| x.is_finite() && *x > 0.0)
                            .ok_or_else(|| {
                                anyhow!("{key} = {v:?} is invalid: must be a number > 0 [m]")
                            })
                    })
                    .transpose()
            };
            let targets = match (number("x_m")?, number("h_m")?) {
                (Some(x), Some(h)) => Some((x, h)),
                (None, None) => None,
                _ => bail!(
                    "give both x_m and h_m (the targets whose isolines are drawn), or neither"
                ),
            };
            (Output::Map(targets), &["x_m", "h_m"])
        }
        Answer::Json => (Output::Json, &[]),
    })
}

/// The parsed command names no file but `given` (the server's own) and sets no switch that
/// writes one, whatever spelling reached the parser.
fn check_files(matches: &clap::ArgMatches, words: &[&str], given: &[String]) -> Result<()> {
    let (mut m, mut cmd) = (matches, cli());
    for w in words {
        m = m
            .subcommand_matches(w)
            .ok_or_else(|| anyhow!("not the command asked for"))?;
        cmd = cmd
            .find_subcommand(w)
            .ok_or_else(|| anyhow!("not the command asked for"))?;
    }
    for arg in cmd.get_arguments() {
        let id = arg.get_id().as_str();
        if m.value_source(id) != Some(clap::parser::ValueSource::CommandLine) {
            continue;
        }
        let raw: Vec<String> = m
            .get_raw(id)
            .into_iter()
            .flatten()
            .map(|v| v.to_string_lossy().into_owned())
            .collect();
        let file = names_a_file(arg) && raw.iter().any(|v| !given.contains(v));
        if file || WRITING_SWITCHES.contains(&id) {
            bail!(
                "{} cannot be given to the server (it reads or writes files of the server's machine)",
                id
            );
        }
    }
    Ok(())
}

/// Switches that make a command write files (refused by name too, in [`REFUSED`]; checked again
/// here on what was parsed).
const WRITING_SWITCHES: [&str; 2] = ["rebuild", "resume"];

/// Where `/api/design` keeps seed databases.
enum Seeds {
    Bounded(PathBuf, usize),
    Refused,
}

/// The answer of a parsed command: its `--json` document, the figure drawn, or the map's data.
fn run_parsed(command: Command, output: Output, seeds: &Seeds) -> Result<Reply> {
    let (body, code) = match command {
        Command::Ascent(a) => crate::cli::ascent::json(&a)?,
        Command::Profile(p) => crate::cli::profile::json(&p)?,
        Command::Verify(v) => crate::cli::verify::json(&v)?,
        Command::Envelope(e) => crate::cli::envelope::json(&e)?,
        Command::Query(q) => crate::cli::query::json(&q)?,
        Command::Climate(c) => crate::cli::climate::json(&c)?,
        Command::Design(d) => {
            use crate::cli::design::SeedStore;
            let store = match seeds {
                Seeds::Bounded(dir, entries) => SeedStore::Bounded {
                    dir,
                    entries: *entries,
                },
                Seeds::Refused => SeedStore::Refused,
            };
            crate::cli::design::json(&d, store)?
        }
        Command::Batch(b) => {
            let mut out = Vec::new();
            let code = crate::cli::batch::run_into(b, &mut out)?;
            (out, code)
        }
        Command::Plot(PlotCommand::Map(m)) if matches!(output, Output::Map(_)) => {
            let Output::Map(targets) = output else {
                unreachable!()
            };
            let doc = crate::cli::plot::map_doc(&m, targets, MAP_COLUMNS)?;
            (serde_json::to_vec(&doc)?, 0)
        }
        Command::Plot(p) => {
            let Output::Figure(path, format) = output else {
                bail!("a figure without a file");
            };
            crate::cli::plot::draw(p)?;
            let body =
                std::fs::read(&path).with_context(|| format!("cannot read {}", path.display()))?;
            return Ok(Reply {
                status: 200,
                content_type: if format == "png" {
                    "image/png"
                } else {
                    "image/svg+xml"
                },
                body,
            });
        }
        _ => bail!("not served"),
    };
    // the exit code is not the HTTP status: 1 (nearest only, some rows not exact) and 2 with a
    // document (an envelope no speed of which was solved) are answers all the same
    let _ = code;
    Ok(Reply::json(200, body))
}

/// The HTTP status of a failed command: 422 for a valid question no design answers, 500 for
/// the server's own trouble (its database, a solver), 400 for bad input.
pub(super) fn status_of(e: &anyhow::Error) -> u16 {
    match e.downcast_ref::<aerostat::Error>() {
        Some(aerostat::Error::NoFeasibleDesign { .. }) => 422,
        Some(aerostat::Error::NoConvergence { .. } | aerostat::Error::Database(..)) => 500,
        _ => 400,
    }
}

/// `a=1&b=x%20y` into pairs (`+` is a space), names checked to be flag-like.
pub fn parse_query(query: &str) -> std::result::Result<Vec<(String, String)>, String> {
    let mut pairs = Vec::new();
    for part in query.split('&').filter(|p| !p.is_empty()) {
        let (k, v) = part.split_once('=').unwrap_or((part, ""));
        let (k, v) = (percent_decode(k)?, percent_decode(v)?);
        if k.is_empty()
            || !k
                .bytes()
                .all(|b| b.is_ascii_lowercase() || b.is_ascii_digit() || b == b'_')
        {
            return Err(format!(
                "query parameter {k:?} is invalid: names are a flag's name with _ for - (diameter_m for --diameter-m)"
            ));
        }
        pairs.push((k, v));
    }
    Ok(pairs)
}

fn percent_decode(s: &str) -> std::result::Result<String, String> {
    let bytes = s.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        match bytes[i] {
            b'+' => out.push(b' '),
            b'%' => {
                let hex = bytes
                    .get(i + 1..i + 3)
                    .and_then(|h| std::str::from_utf8(h).ok())
                    .and_then(|h| u8::from_str_radix(h, 16).ok())
                    .ok_or_else(|| format!("bad percent escape in {s:?}"))?;
                out.push(hex);
                i += 2;
            }
            b => out.push(b),
        }
        i += 1;
    }
    String::from_utf8(out).map_err(|_| format!("{s:?} is not UTF-8"))
}

/// `GET /api/`: the endpoints, from their descriptors.
pub(super) fn api_index() -> Vec<u8> {
    let mut endpoints = serde_json::Map::new();
    for e in &ENDPOINTS {
        endpoints.insert(e.key(), e.describe().into());
    }
    endpoints.insert(
        "GET /api/flags".into(),
        "the design flags of aerostat ascent: name, help with unit and Table 1 default, value \
         name, choices, the configuration field and table each sets"
            .into(),
    );
    endpoints.insert(
        "POST (any endpoint that takes a wind profile)".into(),
        "the body is a measured wind profile (CSV height_m,speed_m_per_s, or a sounding)".into(),
    );
    let refused: serde_json::Map<String, serde_json::Value> = endpoints::REFUSED
        .iter()
        .map(|(c, why)| (format!("aerostat {c}"), (*why).into()))
        .collect();
    let doc = serde_json::json!({
        "endpoints": endpoints,
        "not_served": refused,
        "errors": "400 bad input, 404 no such endpoint, 413 body too large, 422 no feasible design, 500 server trouble, 503 over the time limit; the body is {\"error\": message} with the CLI's message",
    });
    serde_json::to_vec_pretty(&doc).unwrap_or_default()
}

/// `GET /api/flags`: the design flags of `aerostat ascent` (and its `--method`) as the page's
/// parameter panel needs them — the name as a query parameter, the help text (unit and Table 1
/// default), the default pulled out of it, the choices of an enumeration, the configuration field
/// its refusals name (`balloon.diameter_m`) — read from the CLI's
/// own definition, so the page never lists a flag the CLI lacks.
pub(super) fn flags_doc() -> Vec<u8> {
    let Some(ascent) = cli().find_subcommand("ascent") else {
        return b"[]".to_vec();
    };
    let flags: Vec<serde_json::Value> = ascent
        .get_arguments()
        .filter_map(|arg| {
            let long = arg.get_long()?;
            if ["out", "json", "help", "config", "wind-profile", "body"].contains(&long) {
                return None;
            }
            let help = arg.get_help().map(|h| h.to_string()).unwrap_or_default();
            let choices: Vec<String> = arg
                .get_possible_values()
                .iter()
                .map(|v| v.get_name().to_owned())
                .collect();
            let name = long.replace('-', "_");
            let parameter = aerostat::config::parameters::find(&name).map(|(_, p)| p);
            let default = arg
                .get_default_values()
                .first()
                .map(|v| v.to_string_lossy().into_owned())
                .or_else(|| parameter.map(|p| aerostat::error::number(p.default_value())))
                .or_else(|| help_default(&help));
            let config_field = parameter.map(|p| p.field);
            // the configuration table the flag sets (the page's panel groups by it)
            let table = config_field
                .and_then(|f| f.split('.').next())
                .or(match name.as_str() {
                    "model" | "method" => Some("model"),
                    "wind_format" => Some("wind"),
                    _ => None,
                });
            Some(serde_json::json!({
                "config_field": config_field,
                "table": table,
                "name": name,
                "flag": format!("--{long}"),
                "help": help,
                "value_name": arg.get_value_names().and_then(|v| v.first()).map(|v| v.to_string()),
                "default": default,
                "choices": choices,
            }))
        })
        .collect();
    serde_json::to_vec(&flags).unwrap_or_default()
}

/// The default a help text names: "(Table 1: 5)", "(1e-8)" or "[default: hatasim, …]".
fn help_default(help: &str) -> Option<String> {
    if let Some(rest) = help.split("[default: ").nth(1) {
        return rest.split([',', ']']).next().map(|s| s.trim().to_owned());
    }
    let open = help.rfind('(')?;
    let inner = help[open + 1..].split(')').next()?;
    let inner = inner.trim_start_matches("Table 1:").trim();
    inner.parse::<f64>().is_ok().then(|| inner.to_owned())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parsed(argv: &[&str]) -> clap::ArgMatches {
        Cli::command().try_get_matches_from(argv).unwrap()
    }

    #[test]
    fn the_parsed_command_may_name_only_the_server_s_files() {
        let given = vec!["/srv/figure.svg".to_owned()];
        let ok = parsed(&["aerostat", "plot", "ascent", "--out=/srv/figure.svg"]);
        assert!(check_files(&ok, &["plot", "ascent"], &given).is_ok());
        // whatever the spelling, a file the server did not give is refused after parsing
        for argv in [
            ["aerostat", "plot", "ascent", "-o/etc/passwd"],
            ["aerostat", "plot", "ascent", "--out=/etc/passwd"],
            ["aerostat", "plot", "ascent", "--config=/etc/shadow"],
            ["aerostat", "plot", "ascent", "--wind-profile=/x"],
        ] {
            let m = parsed(&argv);
            let e = check_files(&m, &["plot", "ascent"], &given).unwrap_err();
            assert!(e.to_string().contains("cannot be given"), "{argv:?}: {e}");
        }
        // and so is a switch that writes
        let m = parsed(&["aerostat", "query", "--x-m=1", "--h-m=1", "--rebuild"]);
        assert!(check_files(&m, &["query"], &[]).is_err());
    }

    #[test]
    fn every_endpoint_is_known_and_no_other() {
        for e in [
            "ascent",
            "climate",
            "batch",
            "map",
            "plot/map",
            "plot/ascent",
            "plot/trim",
        ] {
            assert!(is_endpoint(e), "{e}");
        }
        assert!(no_endpoint("build").contains("writes a database"));
        for e in ["nope", "plot/nope", "build", "sql", "serve", "plot"] {
            assert!(!is_endpoint(e), "{e}");
        }
    }
}
