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
    text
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
