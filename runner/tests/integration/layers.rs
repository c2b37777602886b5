//! The runner's layers, and a check that imports only run down them (issue 20).
//!
//! Each top-level module of `runner/src` has a rank; a module may use `crate::` paths of its
//! own rank or lower, never higher. Test code (`#[cfg(test)] mod tests` at the end of a file)
//! and comments are not imports and are left out. A new module must be given a rank here.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// Lowest first. Within a rank modules may use each other.
const LAYERS: &[(&str, &[&str])] = &[
    // Neutral: formatting, identity, the typed settings, provenance.
    ("base", &["format", "key", "settings", "provenance"]),
    // What a realization's record holds (its transition frames included), and its exports.
    ("record", &["record", "export"]),
    // The plan: tasks, keys, estimates; the scene a manifest resolves to.
    ("plan", &["plan", "scene"]),
    // Manifests (YAML → plan) and the shards of a plan.
    ("manifest", &["manifest", "shard"]),
    // The cache and its leases.
    ("cache", &["cache", "lease"]),
    // Computing: realizations, their progress line, the FTLE of flows.
    ("execute", &["execute", "progress", "ftle"]),
    // Results read back: cache scans, compact results, what a report shows and its input;
    // statistics held per configuration, across manifests; where precision targets stand.
    (
        "results",
        &[
            "results",
            "scan",
            "selection",
            "gather",
            "holdings",
            "target",
        ],
    ),
    // Charts (generic: axes, legends, series; no report types).
    ("plots", &["plots"]),
    // Reports: statistics, data, figures, text, the paper's statements.
    ("report", &["report"]),
    // Commands: each subcommand's policy over the layers below; the command-line arguments.
    (
        "commands",
        &[
            "bench_cmd",
            "compare_cmd",
            "converge_cmd",
            "ftle_cmd",
            "knots_cmd",
            "simulate_cmd",
            "slurm",
            "status",
            "report_cmd",
            "run_cmd",
            "slurm_cmd",
            "cli",
        ],
    ),
];

fn rank(module: &str) -> Option<usize> {
    LAYERS.iter().position(|(_, ms)| ms.contains(&module))
}

/// The top-level module a source file belongs to (`report/figures/knots.rs` → `report`);
/// `None` for the crate roots (`lib.rs` re-exports, `main.rs` uses the library by name).
fn module_of(relative: &Path) -> Option<String> {
    let first = relative.components().next()?.as_os_str().to_string_lossy();
    let name = first.strip_suffix(".rs").unwrap_or(&first).to_string();
    (name != "lib" && name != "main").then_some(name)
}

/// The code of a file without its comments and its trailing test module, line numbers kept.
fn code_lines(source: &str) -> Vec<String> {
    let body = source
        .find("#[cfg(test)]\nmod tests")
        .map_or(source, |i| &source[..i]);
    body.lines()
        .map(|line| {
            // A `//` outside a string literal starts a comment (an even count of quotes before).
            let mut quotes = 0;
            let bytes = line.as_bytes();
            for i in 0..bytes.len() {
                match bytes[i] {
                    b'"' if i == 0 || bytes[i - 1] != b'\\' => quotes += 1,
                    b'/' if quotes % 2 == 0 && bytes.get(i + 1) == Some(&b'/') => {
                        return line[..i].to_string();
                    }
                    _ => {}
                }
            }
            line.to_string()
        })
        .collect()
}

fn ident_at(text: &str) -> &str {
    let end = text
        .find(|c: char| !(c.is_alphanumeric() || c == '_'))
        .unwrap_or(text.len());
    &text[..end]
}

/// Every top-level module named by a `crate::` path, with its line: `crate::plan::Plan`,
/// `use crate::{plan::Plan, record}` (a group may span lines).
fn crate_paths(source: &str) -> Vec<(usize, String)> {
    let lines = code_lines(source);
    let text = lines.join("\n");
    let line_of = |at: usize| text[..at].matches('\n').count() + 1;
    let mut found = Vec::new();
    let mut from = 0;
    while let Some(i) = text[from..].find("crate::") {
        let at = from + i;
        from = at + "crate::".len();
        let before = text[..at].chars().next_back();
        if before.is_some_and(|c| c.is_alphanumeric() || c == '_') {
            continue;
        }
        let rest = &text[from..];
        if let Some(group) = rest.strip_prefix('{') {
            // Items of the group at depth 0, each named by its first segment, at its own line.
            let mut item = |start: usize, end: usize| {
                let raw = &group[start..end];
                let name = ident_at(raw.trim_start());
                if !name.is_empty() {
                    let offset = raw.len() - raw.trim_start().len();
                    found.push((line_of(from + 1 + start + offset), name.to_string()));
                }
            };
            let mut depth = 0;
            let mut start = 0;
            for (j, c) in group.char_indices() {
                match c {
                    '{' => depth += 1,
                    '}' if depth == 0 => {
                        item(start, j);
                        break;
                    }
                    '}' => depth -= 1,
                    ',' if depth == 0 => {
                        item(start, j);
                        start = j + 1;
                    }
                    _ => {}
                }
            }
        } else {
            let item = ident_at(rest);
            if !item.is_empty() {
                found.push((line_of(at), item.to_string()));
            }
        }
    }
    found
}

/// What is wrong with `source` as (part of) `module`: each backward import and, for a module
/// without a rank, that it has none.
fn violations(module: &str, file: &str, source: &str) -> Vec<String> {
    let Some(own) = rank(module) else {
        return vec![format!(
            "{file}: module `{module}` has no layer: add it to LAYERS in {}",
            file!()
        )];
    };
    crate_paths(source)
        .into_iter()
        .filter_map(|(line, used)| {
            let theirs = rank(&used)?;
            (theirs > own).then(|| {
                format!(
                    "{file}:{line}: `{module}` ({}) uses `crate::{used}` ({}), a higher layer",
                    LAYERS[own].0, LAYERS[theirs].0
                )
            })
        })
        .collect()
}

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            rust_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

#[test]
fn runner_modules_import_only_down_the_layers() {
    let src = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = Vec::new();
    rust_files(&src, &mut files);
    files.sort();
    let mut modules = BTreeMap::new();
    let mut problems = Vec::new();
    for path in &files {
        let relative = path.strip_prefix(&src).unwrap();
        let Some(module) = module_of(relative) else {
            continue;
        };
        let source = std::fs::read_to_string(path).unwrap();
        let file = format!("runner/src/{}", relative.display());
        problems.extend(violations(&module, &file, &source));
        *modules.entry(module).or_insert(0) += 1;
    }
    // The walk saw the layers it checks (a moved source folder would pass vacuously).
    for module in [
        "key", "plan", "manifest", "cache", "execute", "report", "plots",
    ] {
        assert!(modules.contains_key(module), "no module `{module}` found");
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

#[test]
fn the_layer_check_finds_backward_imports() {
    // A backward import in each form: a path, a group over lines, an item inside a group.
    let source = "use crate::record::RealizationRecord;\nuse crate::{\n    plan::Plan,\n    report::ReportInput,\n};\nfn f() { crate::plots::line_plot(); }\n";
    let found = violations("cache", "cache.rs", source);
    assert_eq!(found.len(), 2, "{found:?}");
    assert!(found[0].starts_with("cache.rs:4: `cache` (cache) uses `crate::report`"));
    assert!(found[1].starts_with("cache.rs:6: `cache` (cache) uses `crate::plots`"));
    // Comments, doc links and test modules are not imports; same-layer and lower ones pass.
    let clean = "//! See [`crate::report`].\nuse crate::lease::Lease; // not crate::report\nuse crate::key::sha256_hex;\nconst S: &str = \"a // b\"; use crate::record::X;\n#[cfg(test)]\nmod tests {\n    use crate::report::ReportInput;\n}\n";
    assert_eq!(violations("cache", "cache.rs", clean), Vec::<String>::new());
    assert_eq!(
        crate_paths(clean),
        vec![
            (2, "lease".to_string()),
            (3, "key".to_string()),
            (4, "record".to_string())
        ]
    );
    // A module without a layer is refused rather than passed.
    assert_eq!(violations("newthing", "newthing.rs", "").len(), 1);
    assert_eq!(
        module_of(Path::new("report/figures/knots.rs")).as_deref(),
        Some("report")
    );
    assert_eq!(module_of(Path::new("lib.rs")), None);
}
