//! The documents that list the numeric design parameters say what the table says
//! (`src/config/parameters.rs`): README's table, Python's docstring and its `Design` type. Each
//! lists them in a generated block, between `<generated: NAME` and `</generated>` lines, that this
//! test compares with the table; `make docs` (`AEROSTAT_BLESS=1`) writes the blocks anew, so a
//! new parameter is documented by the table's row alone.

use std::path::{Path, PathBuf};

use aerostat::config::{Overrides, WindFormat, PARAMETERS};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// README's rows: flag, TOML field, unit, default, valid range.
fn readme_table() -> String {
    let mut out = String::from(
        "| flag | TOML field | unit | default | valid range |\n|---|---|---|---|---|\n",
    );
    for p in PARAMETERS {
        out += &format!(
            "| `{}` | `{}` | {} | {} | {} |\n",
            p.flag(),
            p.field,
            p.unit,
            p.default_text(),
            p.range_text()
        );
    }
    out
}

/// Break `text` into lines of at most `width` columns, the first after `first`, the rest after
/// `rest`.
fn wrap(text: &str, first: &str, rest: &str, width: usize) -> String {
    let mut out = String::new();
    let mut line = first.to_owned();
    let mut empty = true;
    for word in text.split(' ') {
        if !empty && line.chars().count() + 1 + word.chars().count() > width {
            out += &line;
            out.push('\n');
            line = rest.to_owned();
            empty = true;
        }
        if !empty {
            line.push(' ');
        }
        line += word;
        empty = false;
    }
    out + &line + "\n"
}

/// Python's docstring lines, one entry a parameter.
fn python_doc() -> String {
    let mut out = String::from("_PARAMETERS_DOC = \"\"\"\n");
    for p in PARAMETERS {
        out += &wrap(
            &format!("{}: {}.", p.keyword, p.help()),
            "        ",
            "            ",
            100,
        );
    }
    out + "\"\"\"\n"
}

/// Python's `Design` keywords, one a parameter.
fn python_types() -> String {
    PARAMETERS
        .iter()
        .map(|p| format!("        {}: float\n", p.keyword))
        .collect()
}

/// The block `name` of `text`: what lies between its opening and closing lines, and where.
fn block(text: &str, name: &str) -> Option<(usize, usize)> {
    let open = text.find(&format!("<generated: {name}"))?;
    let start = open + text[open..].find('\n')? + 1;
    let end_line = start + text[start..].find("</generated>")?;
    let end = text[..end_line]
        .rfind('\n')
        .map_or(start, |i| i + 1)
        .max(start);
    Some((start, end))
}

/// Compare the block `name` of `path` with `want`; with `AEROSTAT_BLESS` set, write it.
fn check(path: &Path, name: &str, want: &str, failures: &mut Vec<String>) {
    let text = std::fs::read_to_string(path).unwrap();
    let Some((start, end)) = block(&text, name) else {
        failures.push(format!("{}: no block <generated: {name}", path.display()));
        return;
    };
    if &text[start..end] == want {
        return;
    }
    if std::env::var_os("AEROSTAT_BLESS").is_some() {
        let written = format!("{}{want}{}", &text[..start], &text[end..]);
        std::fs::write(path, written).unwrap();
    } else {
        failures.push(format!(
            "{}: the block {name} is not the table's (make docs writes it):\n{want}",
            path.display()
        ));
    }
}

#[test]
fn the_documents_list_the_table() {
    let mut failures = Vec::new();
    check(
        &root().join("README.md"),
        "design parameters table",
        &readme_table(),
        &mut failures,
    );
    let python = root().join("python/aerostat/__init__.py");
    check(
        &python,
        "design parameters doc",
        &python_doc(),
        &mut failures,
    );
    check(
        &python,
        "design parameters types",
        &python_types(),
        &mut failures,
    );
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
}

/// The design keywords that are files or choices are documented by hand: each is in Python's
/// docstring and type and in README's table, and the wind formats are named in full wherever
/// they are listed.
#[test]
fn the_files_and_choices_are_documented() {
    let readme = std::fs::read_to_string(root().join("README.md")).unwrap();
    let python = std::fs::read_to_string(root().join("python/aerostat/__init__.py")).unwrap();
    for k in Overrides::FILES_AND_CHOICES {
        assert!(
            python.contains(&format!("        {k}: ")),
            "python docstring or type lacks {k}"
        );
        let flag = format!("`--{}", k.replace('_', "-"));
        assert!(readme.contains(&flag), "README lacks {flag}");
    }
    let formats: Vec<String> = WindFormat::NAMES.iter().map(|n| format!("`{n}`")).collect();
    let row = readme
        .lines()
        .find(|l| l.starts_with("| `--wind-format"))
        .expect("README's --wind-format row");
    for f in &formats {
        assert!(
            row.contains(f.as_str()),
            "README's --wind-format row lacks {f}: {row}"
        );
    }
    let quoted: Vec<String> = WindFormat::NAMES
        .iter()
        .map(|n| format!("\"{n}\""))
        .collect();
    let doc = python
        .split("_FILES_DOC = ")
        .nth(1)
        .and_then(|s| s.split("wind_format: ").nth(1))
        .and_then(|s| s.split("body: ").next())
        .expect("python's wind_format entry");
    for q in &quoted {
        assert!(doc.contains(q.as_str()), "python's wind_format lacks {q}");
    }
}

/// The comparison can fail: a block that is not the table's is found out.
#[test]
fn a_block_that_differs_is_found_out() {
    let text = "a\n<!-- <generated: x> -->\nold\n<!-- </generated> -->\nb\n";
    let (start, end) = block(text, "x").unwrap();
    assert_eq!(&text[start..end], "old\n");
    assert_ne!(&text[start..end], readme_table());
    assert!(block(text, "y").is_none());
    assert_eq!(
        wrap("aa bb cc", "  ", "    ", 7),
        "  aa bb\n    cc\n",
        "wrapping at the width"
    );
}
