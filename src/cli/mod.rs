//! The command-line edge: turns arguments into library calls and prints the results. The only
//! module that prints. One file per subcommand; the text reports are `Display` impls in
//! [`report`].

mod args;
mod ascent;
mod batch;
mod build;
mod climate;
mod database;
mod design;
mod envelope;
mod flags;
mod lock;
mod output;
mod plot;
mod profile;
mod query;
mod report;
mod serve;
mod sql;
mod verify;

use anyhow::Result;
use clap::Parser;
use std::io::Write;

use args::{Cli, Command};

/// `e` and its causes as one line, `: ` between them (anyhow's `{:#}`), leaving out a cause
/// whose text is already there: the library's messages quote the error they keep as their
/// source ([`aerostat::error::Cause`]).
pub fn message(e: &anyhow::Error) -> String {
    let mut text = String::new();
    for cause in e.chain() {
        let part = cause.to_string();
        if text.is_empty() {
            text = part;
        } else if !text.contains(&part) {
            text.push_str(": ");
            text.push_str(&part);
        }
    }
    as_flags(&text)
}

/// The library's readers name the inputs that are neither a TOML field nor a design keyword by
/// their keyword in backticks (`` `profiles` ``, `` `stations` ``: Python's keywords); the
/// command line spells them as its flags (`--profiles`). Only these: a TOML or CSV parser's
/// message lists fields in backticks too (`` `diameter_m` ``), and those stay as written.
fn as_flags(text: &str) -> String {
    const INPUTS: [&str; 2] = ["profiles", "stations"];
    use clap::CommandFactory;
    fn longs(cmd: &clap::Command, into: &mut std::collections::BTreeSet<String>) {
        into.extend(
            cmd.get_arguments()
                .filter_map(|a| a.get_long().map(str::to_owned)),
        );
        for sub in cmd.get_subcommands() {
            longs(sub, into);
        }
    }
    if !text.contains('`') {
        return text.to_owned();
    }
    let mut flags = std::collections::BTreeSet::new();
    longs(&Cli::command(), &mut flags);
    // a closing backtick is missing: the text is not the library's convention
    if text.matches('`').count() % 2 == 1 {
        return text.to_owned();
    }
    let parts: Vec<&str> = text.split('`').collect();
    let mut out = String::new();
    for (k, part) in parts.iter().enumerate() {
        let flag = part.replace('_', "-");
        if k % 2 == 0 {
            out += part;
        } else if INPUTS.contains(part) && flags.contains(&flag) {
            out += &format!("--{flag}");
        } else {
            out += &format!("`{part}`");
        }
    }
    out
}

/// Parse the command line and run it; the exit code on success.
pub fn run() -> Result<u8> {
    let cli = Cli::parse();
    match cli.command {
        Command::Ascent(a) => ascent::run(a),
        Command::Profile(p) => profile::run(p),
        Command::Verify(v) => verify::run(v),
        Command::Build(b) => build::run(b),
        Command::Query(q) => query::run(q),
        Command::Batch(b) => batch::run(b),
        Command::Envelope(e) => envelope::run(e),
        Command::Design(d) => design::run(d),
        Command::DesignBatch(d) => design::batch(d),
        Command::Climate(c) => climate::run(c),
        Command::Sql(s) => sql::run(s),
        Command::Serve(s) => serve::run(s),
        Command::Plot(p) => {
            let (kind, out, code) = plot::draw(p)?;
            println!("aerostat plot {kind} → {}", out.display());
            Ok(code)
        }
        Command::Config(d) => {
            let c = d.config()?;
            let text = toml::to_string(&c)?;
            std::io::stdout().write_all(text.as_bytes())?;
            Ok(0)
        }
    }
}

#[cfg(test)]
mod tests {
    /// A keyword in backticks that is a flag becomes the flag; other code stays as it is.
    #[test]
    fn keywords_become_flags_on_the_command_line() {
        assert_eq!(
            super::as_flags("give `ground_altitude_m` or `stations`; see `aerostat build`"),
            "give `ground_altitude_m` or --stations; see `aerostat build`"
        );
        assert_eq!(super::as_flags("`profiles` x: no"), "--profiles x: no");
        assert_eq!(super::as_flags("an odd ` quote"), "an odd ` quote");
        assert_eq!(super::as_flags("`no_such_flag`"), "`no_such_flag`");
    }

    use super::*;

    #[test]
    fn a_cause_the_message_already_quotes_is_printed_once() {
        let io = std::io::Error::other("disk full");
        let e = anyhow::Error::new(aerostat::Error::io_from(format!("out.csv: {io}"), io))
            .context("cannot write the batch");
        assert_eq!(message(&e), "cannot write the batch: out.csv: disk full");
        let plain = anyhow::Error::new(std::io::Error::other("disk full")).context("out.csv");
        assert_eq!(message(&plain), "out.csv: disk full");
    }
}
