//! The layers of ARCHITECTURE.md are the ones the code has: no module of `src/` names a module
//! of a later layer (`crate::…` outside comments and test modules), and every module is in the
//! table, so a new one has to be placed.

use std::collections::BTreeMap;
use std::path::Path;

/// ARCHITECTURE.md's layers, inside out; a module may use its own layer's and earlier ones.
const LAYERS: [(&str, &[&str]); 11] = [
    (
        "foundation",
        &["error", "units", "cancel", "numerics", "input"],
    ),
    ("physics", &["atmosphere", "drag", "balloon", "body"]),
    ("parameters", &["config", "limits"]),
    ("model", &["model"]),
    ("tether", &["tether", "continuum", "turning", "fem"]),
    ("one design", &["design", "ascent", "verify"]),
    ("many designs", &["sweep", "envelope"]),
    ("files", &["store", "output", "explore"]),
    ("inverse design", &["query", "robust", "climate"]),
    ("requests", &["request"]),
    ("front ends", &["cli", "main", "lib"]),
];

fn layer_of(module: &str) -> Option<usize> {
    LAYERS.iter().position(|(_, ms)| ms.contains(&module))
}

/// The `crate::NAME` paths the code of `text` names (not its comments or its test module).
fn used(text: &str) -> Vec<String> {
    let code = text.split("#[cfg(test)]").next().unwrap_or("");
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
