//! What the server serves, one descriptor a command: the endpoint `/api/NAME` and the command
//! it runs, whether it answers from the server's database, what the request's body is, and the
//! line of the index (`GET /api/`). Every other command of the CLI is refused by name, with why
//! (`tests` below hold the two lists to the CLI's own). A new command is served by one
//! descriptor here and one arm of `run_parsed`.

/// What a request's body (a raw POST, or the part named so of a multipart one) is for an
/// endpoint.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Takes {
    /// A measured wind profile (`--wind-profile`).
    WindProfile,
    /// The target list, the command's positional argument.
    Targets,
    /// A site's set of profiles (`--profiles`, and its station list as the part `stations`).
    Profiles,
    /// A set of profiles when the parameter named is given (`design?availability=0.95`),
    /// else a wind profile.
    ProfilesWhen(&'static str),
}

/// What an endpoint answers with.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Answer {
    /// The command's `--json` document.
    Json,
    /// The figure the command draws (`?format=svg|png`).
    Figure,
    /// The data of `aerostat plot map` as JSON (`?x_m=…&h_m=…` adds the targets' isolines).
    MapData,
}

/// One endpoint.
#[derive(Debug, Clone, Copy)]
pub(super) struct Endpoint {
    /// `NAME` of `/api/NAME`.
    pub name: &'static str,
    /// The command line's words (`["plot", "ascent"]`).
    pub words: &'static [&'static str],
    /// It answers from the server's database (`--db` is the server's).
    pub database: bool,
    /// What its body is.
    pub takes: Takes,
    /// What it answers with.
    pub answer: Answer,
    /// An example of its parameters, for the index.
    pub example: &'static str,
}

const fn json(
    name: &'static str,
    words: &'static [&'static str],
    database: bool,
    takes: Takes,
    example: &'static str,
) -> Endpoint {
    Endpoint {
        name,
        words,
        database,
        takes,
        answer: Answer::Json,
        example,
    }
}

const fn figure(
    name: &'static str,
    words: &'static [&'static str],
    database: bool,
    takes: Takes,
) -> Endpoint {
    Endpoint {
        name,
        words,
        database,
        takes,
        answer: Answer::Figure,
        example: "?format=svg|png",
    }
}

use Takes::{Profiles, ProfilesWhen, Targets, WindProfile};

/// Every endpoint that runs a command.
pub(super) const ENDPOINTS: [Endpoint; 18] = [
    json(
        "ascent",
        &["ascent"],
        false,
        WindProfile,
        "?diameter_m=6&wind_speed_m_per_s=4",
    ),
    json(
        "profile",
        &["profile"],
        false,
        WindProfile,
        "?length_m=1000",
    ),
    json(
        "verify",
        &["verify"],
        false,
        WindProfile,
        "?length_m=1000&elements=40",
    ),
    json(
        "envelope",
        &["envelope"],
        false,
        WindProfile,
        "?d_m=8.4164&l_m=6027.86&wind_m_per_s=1:8",
    ),
    json("query", &["query"], true, WindProfile, "?x_m=4000&h_m=4000"),
    json(
        "design",
        &["design"],
        false,
        ProfilesWhen("availability"),
        "?wind_m_per_s=2:4&min_altitude_m=3000 (with availability=0.95, the body is the profiles)",
    ),
    json(
        "climate",
        &["climate"],
        false,
        Profiles,
        "?d_m=6&l_m=1500, the body the profiles",
    ),
    json(
        "batch",
        &["batch"],
        true,
        Targets,
        "the body the target list (CSV)",
    ),
    Endpoint {
        name: "map",
        words: &["plot", "map"],
        database: true,
        takes: WindProfile,
        answer: Answer::MapData,
        example: "?x_m=4000&h_m=4000 adds the targets' isolines",
    },
    figure("plot/ascent", &["plot", "ascent"], false, WindProfile),
    figure("plot/map", &["plot", "map"], true, WindProfile),
    figure("plot/query", &["plot", "query"], true, WindProfile),
    figure("plot/verify", &["plot", "verify"], false, WindProfile),
    figure("plot/envelope", &["plot", "envelope"], false, WindProfile),
    figure("plot/design", &["plot", "design"], false, WindProfile),
    figure("plot/climate", &["plot", "climate"], false, Profiles),
    figure("plot/windrose", &["plot", "windrose"], false, Profiles),
    figure("plot/trim", &["plot", "trim"], false, WindProfile),
];

/// The commands the server does not run, and why.
pub(super) const REFUSED: [(&str, &str); 5] = [
    (
        "build",
        "it writes a database; the server answers from its own",
    ),
    (
        "design-batch",
        "it writes its rows to a file; ask /api/design a row at a time",
    ),
    ("sql", "it reads any file of the server's machine"),
    ("serve", "the server is running"),
    (
        "config",
        "it writes the resolved parameters; /api/flags lists the design flags",
    ),
];

/// The endpoint `/api/NAME`.
pub(super) fn find(name: &str) -> Option<&'static Endpoint> {
    ENDPOINTS.iter().find(|e| e.name == name)
}

impl Endpoint {
    /// Whether this request's body is a set of profiles (`given` tells which parameters it has).
    pub fn takes_profiles(&self, given: impl Fn(&str) -> bool) -> bool {
        match self.takes {
            Takes::Profiles => true,
            Takes::ProfilesWhen(parameter) => given(parameter),
            Takes::WindProfile | Takes::Targets => false,
        }
    }

    /// The method the endpoint is asked with.
    fn method(&self) -> &'static str {
        match self.takes {
            Takes::Targets | Takes::Profiles => "POST",
            Takes::WindProfile | Takes::ProfilesWhen(_) => "GET",
        }
    }

    /// The line of the index.
    pub fn describe(&self) -> String {
        let what = match self.answer {
            Answer::Json => format!("aerostat {} --json", self.words.join(" ")),
            Answer::Figure => format!("aerostat {}", self.words.join(" ")),
            Answer::MapData => {
                "the data of aerostat plot map as JSON: the grid, L_max, isolines".to_owned()
            }
        };
        let db = if self.database {
            " on the server's database"
        } else {
            ""
        };
        format!("{what}{db} ({})", self.example)
    }

    /// `GET /api/ascent` as the index writes it.
    pub fn key(&self) -> String {
        format!("{} /api/{}", self.method(), self.name)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::CommandFactory;

    /// Each command of the CLI (each `plot` kind too) is served by an endpoint or refused by
    /// name, and each endpoint runs a command the CLI has.
    #[test]
    fn every_command_is_served_or_refused_by_name() {
        let cli = crate::cli::args::Cli::command();
        let mut missing = Vec::new();
        for c in cli.get_subcommands().map(clap::Command::get_name) {
            if c == "help" || REFUSED.iter().any(|(r, _)| *r == c) {
                continue;
            }
            if c == "plot" {
                let plot = cli.find_subcommand("plot").unwrap();
                for k in plot.get_subcommands().map(clap::Command::get_name) {
                    if k != "help" && find(&format!("plot/{k}")).is_none() {
                        missing.push(format!("plot {k}"));
                    }
                }
            } else if !ENDPOINTS.iter().any(|e| e.words == [c]) {
                missing.push(c.to_owned());
            }
        }
        assert!(
            missing.is_empty(),
            "commands neither served nor refused: {missing:?}"
        );
        for e in &ENDPOINTS {
            let mut cmd = &cli;
            for w in e.words {
                cmd = cmd
                    .find_subcommand(w)
                    .unwrap_or_else(|| panic!("{}: no command {w}", e.name));
            }
            let has = |flag: &str| cmd.get_arguments().any(|a| a.get_long() == Some(flag));
            // (`design` has a --db of its own, its seed database, which a request cannot name)
            assert!(!e.database || has("db"), "{}: --db", e.name);
            match e.takes {
                Takes::Profiles | Takes::ProfilesWhen(_) => assert!(has("profiles"), "{}", e.name),
                Takes::WindProfile => assert!(has("wind-profile"), "{}", e.name),
                Takes::Targets => {}
            }
        }
        for (r, _) in REFUSED {
            assert!(
                cli.find_subcommand(r).is_some(),
                "refused {r} is no command"
            );
            assert!(find(r).is_none(), "{r} both served and refused");
        }
    }
}
