//! The layers of ARCHITECTURE.md are the ones the code has: no module of `src/` names a module
//! of a later layer (`crate::…` outside comments and test modules), and every module is in the
//! table, so a new one has to be placed.

use std::collections::BTreeMap;
use std::path::Path;

/// ARCHITECTURE.md's layers, inside out; a module may use its own layer's and earlier ones.
const LAYERS: [(&str, &[&str]); 12] = [
    (
        "foundation",
        &["error", "units", "cancel", "numerics", "input"],
    ),
    ("physics", &["atmosphere", "drag", "balloon", "body"]),
    ("measured inputs", &["measured"]),
    ("parameters", &["config", "limits"]),
    ("model", &["model"]),
    ("tether", &["tether", "fem"]),
    ("one design", &["design", "ascent", "verify"]),
    ("many designs", &["sweep", "envelope"]),
    ("files", &["store", "output", "explore"]),
    ("inverse design", &["query", "robust", "climate"]),
    ("requests", &["request"]),
    ("front ends", &["cli", "main", "lib"]),
];

/// `text` without its `#[cfg(test)]` items (a test module, a test-only function or import),
/// each skipped to its end — the code after one is read like the code before it.
fn code_of(text: &str) -> String {
    let mut out = String::new();
    let mut lines = text.lines();
    while let Some(line) = lines.next() {
        if line.trim_start() != "#[cfg(test)]" {
            out.push_str(line);
            out.push('\n');
            continue;
        }
        // the item: to the end of its first line when that ends it, else to its closing brace
        let mut depth = 0i64;
        for item in lines.by_ref() {
            let code = item.split("//").next().unwrap_or("");
            depth += code.matches('{').count() as i64 - code.matches('}').count() as i64;
            let attribute = item.trim_start().starts_with("#[");
            if !attribute && depth <= 0 && (code.contains('}') || code.trim_end().ends_with(';')) {
                break;
            }
        }
    }
    out
}

fn layer_of(module: &str) -> Option<usize> {
    LAYERS.iter().position(|(_, ms)| ms.contains(&module))
}

/// The `crate::NAME` paths the code of `text` names (not its comments or its test module).
fn used(text: &str) -> Vec<String> {
    let code = code_of(text);
    let mut out = Vec::new();
    for line in code.lines().filter(|l| !l.trim_start().starts_with("//")) {
        let mut rest = line;
        while let Some(i) = rest.find("crate::") {
            rest = &rest[i + "crate::".len()..];
            let name: String = rest
                .chars()
                .take_while(|c| c.is_ascii_lowercase() || *c == '_')
                .collect();
            if !name.is_empty() {
                out.push(name);
            }
        }
    }
    out
}

fn files(dir: &Path, out: &mut Vec<std::path::PathBuf>) {
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() {
            files(&p, out);
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p);
        }
    }
}

#[test]
fn no_module_uses_a_later_layer() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut all = Vec::new();
    files(&src, &mut all);
    let mut upward: BTreeMap<String, Vec<String>> = BTreeMap::new();
    for path in &all {
        let rel = path.strip_prefix(&src).unwrap();
        let top = rel
            .components()
            .next()
            .unwrap()
            .as_os_str()
            .to_string_lossy();
        let top = top.trim_end_matches(".rs").to_owned();
        let own = layer_of(&top).unwrap_or_else(|| panic!("src/{top} is in no layer of LAYERS"));
        for name in used(&std::fs::read_to_string(path).unwrap()) {
            if let Some(theirs) = layer_of(&name) {
                if theirs > own {
                    upward
                        .entry(format!(
                            "{} ({}) uses crate::{name} ({})",
                            rel.display(),
                            LAYERS[own].0,
                            LAYERS[theirs].0
                        ))
                        .or_default();
                }
            }
        }
    }
    assert!(
        upward.is_empty(),
        "uses of later layers:\n{}",
        upward.into_keys().collect::<Vec<_>>().join("\n")
    );
    assert!(all.len() > 50, "found {} files", all.len());
}

#[test]
fn the_architecture_document_lists_the_same_layers() {
    let doc =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("ARCHITECTURE.md"))
            .unwrap();
    for (layer, modules) in LAYERS {
        let row = doc
            .lines()
            .find(|l| l.starts_with(&format!("| {layer} |")))
            .unwrap_or_else(|| panic!("ARCHITECTURE.md has no row for the layer {layer}"));
        for m in modules.iter().filter(|m| !["main", "lib"].contains(m)) {
            assert!(
                row.contains(&format!("`{m}")),
                "ARCHITECTURE.md's {layer} row lacks `{m}`: {row}"
            );
        }
    }
}

/// lib.rs's map lists the same layers, in the same order, each with its modules.
#[test]
fn the_crate_map_lists_the_same_layers() {
    let lib =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("src/lib.rs")).unwrap();
    let doc: String = lib
        .lines()
        .take_while(|l| l.starts_with("//!") || l.is_empty())
        .map(|l| l.trim_start_matches("//!").trim())
        .collect::<Vec<_>>()
        .join(" ");
    let mut at = 0;
    for (k, (layer, modules)) in LAYERS.iter().enumerate() {
        let start = doc[at..]
            .find(&format!("- {layer}: "))
            .map(|i| at + i)
            .unwrap_or_else(|| panic!("lib.rs's map lacks the layer {layer}, or out of order"));
        let end = LAYERS
            .get(k + 1)
            .and_then(|(next, _)| doc[start..].find(&format!("- {next}: ")))
            .map_or(doc.len(), |i| start + i);
        let row = &doc[start..end];
        for m in *modules {
            assert!(
                row.contains(&format!("`{m}`")),
                "lib.rs's map: the layer {layer} lacks `{m}`: {row}"
            );
        }
        at = start;
    }
}

/// The `crate::a::b::…` paths of `text`'s code, whole (identifiers of any case).
fn paths(text: &str) -> Vec<Vec<String>> {
    prefixed(text, "crate::")
}

/// The paths after each `prefix` in `text`'s code (not its comments or test module), each
/// whole: `super::super::x::Y` after `super::` is `[super, x, Y]`.
fn prefixed(text: &str, prefix: &str) -> Vec<Vec<String>> {
    let code = code_of(text);
    let mut out = Vec::new();
    for line in code.lines().filter(|l| !l.trim_start().starts_with("//")) {
        let mut rest = line;
        while let Some(i) = rest.find(prefix) {
            let word_before = rest[..i].ends_with(|c: char| c.is_alphanumeric() || c == '_');
            let mut r = &rest[i + prefix.len()..];
            let mut path = Vec::new();
            loop {
                let name: String = r
                    .chars()
                    .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
                    .collect();
                if name.is_empty() {
                    break;
                }
                r = &r[name.len()..];
                path.push(name);
                match r.strip_prefix("::") {
                    Some(next) => r = next,
                    None => break,
                }
            }
            if !word_before {
                out.push(path);
            }
            rest = r;
        }
    }
    out
}

/// The module file a path names: the longest prefix of it that is a file of `src/`.
fn module_file(src: &Path, path: &[String]) -> Option<std::path::PathBuf> {
    (1..=path.len()).rev().find_map(|n| {
        let dir = path[..n].iter().fold(src.to_path_buf(), |p, s| p.join(s));
        [dir.with_extension("rs"), dir.join("mod.rs")]
            .into_iter()
            .find(|f| f.is_file())
    })
}

/// Below `lib.rs`, a module names an item by its own module (`crate::tether::Method`), never
/// by the crate root's re-export of it (`crate::Method`): a root re-export is the front door
/// for users, and an import of it from inside runs back up through `lib.rs`.
#[test]
fn no_module_imports_a_root_re_export() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let lib = std::fs::read_to_string(src.join("lib.rs")).unwrap();
    let mut exported = Vec::new();
    for line in lib.lines().filter(|l| l.starts_with("pub use ")) {
        let names = line.rsplit("::").next().unwrap_or("");
        for n in names.trim_matches(|c| "{};".contains(c)).split(',') {
            let n = n.trim();
            let n = n.rsplit(" as ").next().unwrap_or(n).trim();
            if !n.is_empty() {
                exported.push(n.to_owned());
            }
        }
    }
    assert!(exported.iter().any(|n| n == "Method"), "{exported:?}");
    let mut all = Vec::new();
    files(&src, &mut all);
    let mut found = Vec::new();
    for path in all.iter().filter(|p| !p.ends_with("lib.rs")) {
        for p in paths(&std::fs::read_to_string(path).unwrap()) {
            if p.len() != 1 {
                continue;
            }
            // (a name that is also a module's, `crate::ascent`, is the module)
            let module = src.join(format!("{}.rs", p[0]));
            if p.len() == 1
                && exported.contains(&p[0])
                && !module.is_file()
                && !src.join(&p[0]).is_dir()
            {
                found.push(format!("{} names crate::{}", path.display(), p[0]));
            }
        }
    }
    assert!(
        found.is_empty(),
        "root re-exports imported:\n{}",
        found.join("\n")
    );
}

/// No module imports a group from the crate root (`use crate::{a::X, Y}`): a group hides its
/// paths from the checks above (its layers, its root re-exports, its circles), so each path is
/// written whole.
#[test]
fn no_module_imports_a_group_from_the_crate_root() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut all = Vec::new();
    files(&src, &mut all);
    let mut found = Vec::new();
    for path in &all {
        let text = std::fs::read_to_string(path).unwrap();
        if groups(&text) > 0 {
            found.push(path.display().to_string());
        }
    }
    assert!(
        found.is_empty(),
        "crate::{{…}} groups in:\n{}",
        found.join("\n")
    );
}

/// The `crate::{` groups of `text`'s code (not its comments or test module).
fn groups(text: &str) -> usize {
    let code = code_of(text);
    code.lines()
        .filter(|l| !l.trim_start().starts_with("//"))
        .filter(|l| l.contains("crate::{"))
        .count()
}

/// The probes of the checks: each finds what it is for.
#[test]
fn the_checks_find_what_they_are_for() {
    assert_eq!(groups("use crate::{model::Model, tether::Method};\n"), 1);
    // code after a test item is read; the test item is not
    let after = "#[cfg(test)]\nmod tests {\n    use crate::cli::X;\n}\nuse crate::query::Y;\n";
    assert_eq!(used(after), ["query"]);
    let one = "#[cfg(test)]\nfn parse() -> u8 {\n    crate::cli::run()\n}\nfn f() { crate::model::g() }\n";
    assert_eq!(used(one), ["model"]);
    assert_eq!(
        used("#[cfg(test)]\nuse crate::cli::Z;\nuse crate::units::U;\n"),
        ["units"]
    );
    assert_eq!(
        groups("// use crate::{a, b};\nuse crate::model::Model;\n"),
        0
    );
    assert_eq!(used("use crate::query::Engine;\n"), ["query"]);
    assert_eq!(
        paths("let x = crate::Method::Continuous;\n"),
        [vec!["Method".to_owned(), "Continuous".to_owned()]]
    );
    assert_eq!(
        prefixed("use super::super::x::Y;\n", "super::"),
        [vec!["super".to_owned(), "x".to_owned(), "Y".to_owned()]]
    );
}

/// No two files of `src/` import each other, directly or round a circle (`crate::` paths,
/// each resolved to the file of its longest module prefix).
#[test]
fn no_files_import_each_other_in_a_circle() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut all = Vec::new();
    files(&src, &mut all);
    let mut edges: BTreeMap<std::path::PathBuf, Vec<std::path::PathBuf>> = BTreeMap::new();
    for path in &all {
        let text = std::fs::read_to_string(path).unwrap();
        // the file's module path: src/a/b.rs and src/a/b/mod.rs are a::b
        let rel = path.strip_prefix(&src).unwrap().with_extension("");
        let mut module: Vec<String> = rel
            .components()
            .map(|c| c.as_os_str().to_string_lossy().into_owned())
            .collect();
        if module.last().is_some_and(|m| m == "mod") {
            module.pop();
        }
        // `super::x` from a::b is a::x (`super::super::x` is x)
        let mut named = paths(&text);
        for p in prefixed(&text, "super::") {
            let ups = 1 + p.iter().take_while(|s| *s == "super").count();
            let rest: Vec<String> = p.iter().skip_while(|s| *s == "super").cloned().collect();
            if ups <= module.len() {
                named.push([&module[..module.len() - ups], &rest[..]].concat());
            }
        }
        let mut to: Vec<_> = named
            .iter()
            .filter_map(|p| module_file(&src, p))
            .filter(|f| f != path && !f.ends_with("lib.rs"))
            .collect();
        to.sort();
        to.dedup();
        edges.insert(path.clone(), to);
    }
    // depth-first, colouring: a grey file met again closes a circle
    fn visit(
        f: &std::path::PathBuf,
        edges: &BTreeMap<std::path::PathBuf, Vec<std::path::PathBuf>>,
        state: &mut BTreeMap<std::path::PathBuf, u8>,
        stack: &mut Vec<std::path::PathBuf>,
        circles: &mut Vec<String>,
    ) {
        state.insert(f.clone(), 1);
        stack.push(f.clone());
        for g in edges.get(f).into_iter().flatten() {
            match state.get(g).copied().unwrap_or(0) {
                0 => visit(g, edges, state, stack, circles),
                1 => {
                    let at = stack.iter().position(|x| x == g).unwrap_or(0);
                    let ring: Vec<String> = stack[at..]
                        .iter()
                        .chain([g])
                        .map(|p| p.file_name().unwrap().to_string_lossy().into_owned())
                        .collect();
                    circles.push(ring.join(" → "));
                }
                _ => {}
            }
        }
        stack.pop();
        state.insert(f.clone(), 2);
    }
    let (mut state, mut stack, mut circles) = (BTreeMap::new(), Vec::new(), Vec::new());
    for f in edges.keys() {
        if state.get(f).copied().unwrap_or(0) == 0 {
            visit(f, &edges, &mut state, &mut stack, &mut circles);
        }
    }
    assert!(
        circles.is_empty(),
        "import circles:\n{}",
        circles.join("\n")
    );
}
