//! The docs are checked against the code: every `runner …` command line in README.md,
//! docs/*.md and templates/README.md (shell code blocks and inline code) names a real
//! subcommand and real flags (from the binary's own `--help`), every profile it selects exists
//! in its manifest, every repository path the docs name exists, every relative link (and its
//! `#anchor`) resolves, every manifest shown is valid and every test cited by name exists.
//! The checker itself is tested on bad lines, so that it cannot pass by finding nothing.

use runner::manifest::{load, parse, LoadOptions};
use std::collections::{BTreeSet, HashMap};
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::Mutex;

const BIN: &str = env!("CARGO_BIN_EXE_runner");

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("the runner crate sits in the workspace")
        .to_path_buf()
}

/// The flags (long and short) listed by `runner [SUB] --help`, and the subcommands listed by
/// `runner --help`; each help text is asked for once.
struct Help {
    cache: Mutex<HashMap<String, String>>,
}

impl Help {
    fn new() -> Self {
        Self {
            cache: Mutex::new(HashMap::new()),
        }
    }

    fn text(&self, sub: Option<&str>) -> String {
        let key = sub.unwrap_or("").to_string();
        let mut cache = self.cache.lock().unwrap();
        cache
            .entry(key)
            .or_insert_with(|| {
                let mut cmd = Command::new(BIN);
                if let Some(s) = sub {
                    cmd.arg(s);
                }
                let out = cmd.arg("--help").output().expect("the runner binary runs");
                assert!(out.status.success(), "runner {sub:?} --help failed");
                String::from_utf8_lossy(&out.stdout).into_owned()
            })
            .clone()
    }

    fn subcommands(&self) -> BTreeSet<String> {
        let text = self.text(None);
        let mut in_commands = false;
        let mut subs = BTreeSet::new();
        for line in text.lines() {
            if line.starts_with("Commands:") {
                in_commands = true;
            } else if in_commands {
                match line.strip_prefix("  ") {
                    Some(rest) if !rest.starts_with(' ') => {
                        if let Some(name) = rest.split_whitespace().next() {
                            subs.insert(name.to_string());
                        }
                    }
                    _ => in_commands = !line.trim().is_empty(),
                }
            }
        }
        subs
    }

    fn flags(&self, sub: Option<&str>) -> BTreeSet<String> {
        let mut flags = BTreeSet::new();
        for line in self.text(sub).lines() {
            let line = line.trim_start();
            if !line.starts_with('-') {
                continue;
            }
            // `-j, --jobs <JOBS>  Realizations …` or `--no-wait  Do not wait …`
            let head = line.split("  ").next().unwrap_or(line);
            for part in head.split(", ") {
                if let Some(flag) = part.split_whitespace().next() {
                    flags.insert(flag.to_string());
                }
            }
        }
        flags
    }
}

/// A token that stands for something the reader fills in: `MANIFEST.yaml`, `NAME`, `<key>`,
/// `…`, `figN.yaml`.
fn is_placeholder(token: &str) -> bool {
    token
        .chars()
        .any(|c| c.is_ascii_uppercase() || "<>*…{}|".contains(c))
}

/// Strips what surrounds a token in prose or a usage line: `[--vtk]`, `(--json)`, `FILE,`.
fn bare(token: &str) -> &str {
    token
        .trim_start_matches(['[', '('])
        .trim_end_matches([']', ')', ',', ';', ':', '.'])
}

/// Repository paths the docs may name although a fresh clone does not hold them: what a run
/// writes.
const GENERATED: [&str; 2] = ["results/cache", "results/slurm"];

fn check_path(token: &str, problems: &mut Vec<String>, at: &str) {
    let path = bare(token).trim_end_matches('/');
    let checked = ["experiments/", "results/", "templates/", "docs/"]
        .iter()
        .any(|p| path.starts_with(p) || path == p.trim_end_matches('/'));
    if !checked || is_placeholder(path) || GENERATED.iter().any(|g| path.starts_with(g)) {
        return;
    }
    if !repo().join(path).exists() {
        problems.push(format!("{at}: `{path}` does not exist"));
    }
}

/// Checks one `runner` command line (`args` are the words after `runner`).
fn check_command(args: &[&str], help: &Help, at: &str, problems: &mut Vec<String>) {
    let Some(&first) = args.first() else {
        return;
    };

    let first = bare(first);
    let subs = help.subcommands();
    let (sub, rest): (Option<&str>, &[&str]) = if first.starts_with('-') {
        (None, args)
    } else if subs.contains(first) {
        (Some(first), &args[1..])
    } else if first.ends_with(".yaml") {
        (Some("run"), args) // `runner MANIFEST.yaml` is `runner run MANIFEST.yaml`
    } else if is_placeholder(first) {
        return; // `runner SUB --help`, `runner …`
    } else {
        problems.push(format!(
            "{at}: `runner {first}` is not a subcommand (runner --help lists {subs:?})"
        ));
        return;
    };
    let flags = help.flags(sub);
    let mut manifest: Option<PathBuf> = None;
    let mut profiles: Vec<String> = Vec::new();
    let mut i = 0;
    while i < rest.len() {
        let token = bare(rest[i]);
        if token.starts_with('-')
            && token.len() > 1
            && !token[1..].starts_with(|c: char| c.is_ascii_digit())
        {
            let (name, inline_value) = match token.split_once('=') {
                Some((n, v)) => (n, Some(v)),
                None => (token, None),
            };
            if !flags.contains(name) {
                problems.push(format!(
                    "{at}: `runner {}` has no flag `{name}` (its --help lists {flags:?})",
                    sub.unwrap_or("")
                ));
            }
            if name == "--profile" || name == "--profiles" {
                let value = inline_value.or_else(|| rest.get(i + 1).map(|v| bare(v)));
                if let Some(v) = value.filter(|v| !is_placeholder(v)) {
                    profiles.extend(v.split(',').map(String::from));
                }
            }
        } else {
            check_path(token, problems, at);
            if token.ends_with(".yaml") && !is_placeholder(token) {
                manifest = Some(repo().join(token));
            }
        }
        i += 1;
    }
    // A manifest (not a study file) that the command selects profiles of: they must exist.
    let reads_manifest = matches!(
        sub,
        Some("run" | "plan" | "status" | "report" | "export-results" | "compare" | "slurm")
    );
    if let (true, Some(path)) = (reads_manifest, manifest.filter(|p| p.is_file())) {
        let selected: Vec<Option<String>> = if profiles.is_empty() {
            vec![None]
        } else {
            profiles.into_iter().map(Some).collect()
        };
        for profile in selected {
            if let Err(e) = load(&path, &LoadOptions { profile }) {
                problems.push(format!("{at}: {e}"));
            }
        }
    }
}

/// The words of a shell line that runs the runner, after `runner`; `None` for other lines.
fn runner_args(line: &str) -> Option<Vec<&str>> {
    let line = line.trim().trim_start_matches("$ ");
    // A comment starts at ` #`.
    let line = line.split(" #").next().unwrap_or(line).trim();
    let rest = line
        .strip_prefix("runner ")
        .or_else(|| line.strip_prefix("cargo run --release --bin runner -- "))
        .or_else(|| line.strip_prefix("target/release/runner "))?;
    Some(rest.split_whitespace().collect())
}

/// GitHub's anchor of a heading: lower case, punctuation dropped, spaces as hyphens.
fn anchor(heading: &str) -> String {
    heading
        .trim()
        .chars()
        .filter_map(|c| match c {
            ' ' => Some('-'),
            c if c.is_alphanumeric() || c == '-' || c == '_' => Some(c.to_lowercase().next()?),
            _ => None,
        })
        .collect()
}

fn anchors(text: &str) -> BTreeSet<String> {
    let mut in_code = false;
    let mut out = BTreeSet::new();
    for line in text.lines() {
        if line.trim_start().starts_with("```") {
            in_code = !in_code;
        } else if !in_code && line.starts_with('#') {
            out.insert(anchor(line.trim_start_matches('#')));
        }
    }
    out
}

/// Relative Markdown links `[text](target#anchor)` of `prose` in `file` (a repository path).
fn check_links(file: &str, prose: &str, problems: &mut Vec<String>) {
    let dir = Path::new(file).parent().unwrap_or(Path::new(""));
    let mut rest = prose;
    while let Some(open) = rest.find("](") {
        rest = &rest[open + 2..];
        let Some(close) = rest.find(')') else { break };
        let target = &rest[..close];
        rest = &rest[close..];
        if target.contains("://") || target.starts_with("mailto:") || target.contains(' ') {
            continue;
        }
        let (path, frag) = match target.split_once('#') {
            Some((p, f)) => (p, Some(f)),
            None => (target, None),
        };
        let resolved = if path.is_empty() {
            PathBuf::from(file)
        } else {
            normalise(&dir.join(path))
        };
        let full = repo().join(&resolved);
        if !full.exists() {
            problems.push(format!(
                "{file}: link `{target}` points to {} which does not exist",
                resolved.display()
            ));
            continue;
        }
        if let Some(frag) = frag {
            let text = std::fs::read_to_string(&full).unwrap_or_default();
            if !anchors(&text).contains(frag) {
                problems.push(format!(
                    "{file}: link `{target}`: {} has no heading with anchor `#{frag}`",
                    resolved.display()
                ));
            }
        }
    }
}

/// `docs/../results/x` → `results/x`.
fn normalise(p: &Path) -> PathBuf {
    let mut out = PathBuf::new();
    for c in p.components() {
        match c {
            std::path::Component::ParentDir => {
                out.pop();
            }
            std::path::Component::CurDir => {}
            other => out.push(other),
        }
    }
    out
}

/// A YAML code block that starts with `name:` is a manifest: it must be a valid one (its
/// profiles too). Initial-curve paths would be resolved against the repository root.
fn check_manifest_block(text: &str, at: &str, problems: &mut Vec<String>) -> usize {
    if !text.trim_start().starts_with("name:") {
        return 0;
    }

    let mut profiles: Vec<Option<String>> = vec![None];
    if let Ok(serde_yaml::Value::Mapping(top)) = serde_yaml::from_str::<serde_yaml::Value>(text) {
        if let Some(serde_yaml::Value::Mapping(ps)) = top.get("profiles") {
            profiles.extend(
                ps.keys()
                    .filter_map(|k| k.as_str().map(|k| Some(k.to_string()))),
            );
        }
    }
    for profile in profiles {
        if let Err(e) = parse(
            text,
            "(the docs' manifest)",
            &repo(),
            &LoadOptions { profile },
        ) {
            problems.push(format!(
                "{at}: the manifest in this code block is invalid: {e}"
            ));
        }
    }
    1
}

/// What [`check_markdown`] found in one file.
#[derive(Default)]
struct Checked {
    problems: Vec<String>,
    /// `runner` command lines checked.
    commands: usize,
    /// Manifest code blocks checked.
    manifests: usize,
}

/// Every problem in one Markdown file's text; `file` is its repository path.
fn check_markdown(file: &str, text: &str, help: &Help) -> Checked {
    let mut problems = Vec::new();
    let (mut commands, mut manifests) = (0, 0);
    let mut prose = String::new();
    let mut fence: Option<String> = None; // the language of the open code block
    let mut pending = String::new(); // a shell line continued with `\`
    let mut manifest_text = String::new(); // the YAML code block being read
    for (no, line) in text.lines().enumerate() {
        let at = format!("{file}:{}", no + 1);
        let trimmed = line.trim_start();
        if let Some(lang) = trimmed.strip_prefix("```") {
            fence = match fence {
                Some(_) => {
                    manifests += check_manifest_block(
                        &std::mem::take(&mut manifest_text),
                        &at,
                        &mut problems,
                    );
                    None
                }
                None => Some(lang.trim().to_string()),
            };
            prose.push('\n');
            continue;
        }
        match fence.as_deref() {
            None => {
                prose.push_str(line);
                prose.push('\n');
            }
            Some("sh" | "bash" | "shell" | "console" | "") => {
                pending.push_str(line.trim_end());
                if let Some(joined) = pending.strip_suffix('\\') {
                    pending = format!("{joined} ");
                    continue;
                }
                let whole = std::mem::take(&mut pending);
                if let Some(args) = runner_args(&whole) {
                    commands += 1;
                    check_command(&args, help, &at, &mut problems);
                }
            }
            Some("yaml") => {
                manifest_text.push_str(line);
                manifest_text.push('\n');
            }
            Some(_) => {}
        }
    }
    check_links(file, &prose, &mut problems);
    // Inline code spans, which may run over a line break.
    let mut rest = prose.as_str();
    while let Some(start) = rest.find('`') {
        let ticks = rest[start..].chars().take_while(|&c| c == '`').count();
        let after = &rest[start + ticks..];
        let delimiter = "`".repeat(ticks);
        let Some(end) = after.find(&delimiter) else {
            break;
        };
        let span = after[..end]
            .split_whitespace()
            .collect::<Vec<_>>()
            .join(" ");
        rest = &after[end + ticks..];
        let at = format!("{file}: `{span}`");
        if let Some(args) = runner_args(&span) {
            commands += 1;
            check_command(&args, help, &at, &mut problems);
        } else if looks_like_a_test_name(&span) {
            if !rust_functions().contains(&span) {
                problems.push(format!("{at}: no function `{span}` in the sources"));
            }
        } else if !span.contains(' ') {
            check_path(&span, &mut problems, &at);
        }
    }
    Checked {
        problems,
        commands,
        manifests,
    }
}

/// `a_tight_trefoil_needs_the_fine_grid_and_then_stays_tied`: snake case with at least four
/// words, the way the docs cite a test.
fn looks_like_a_test_name(span: &str) -> bool {
    span.matches('_').count() >= 3
        && span
            .chars()
            .all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '_')
}

/// The names of every `fn` in the workspace's Rust sources (read once).
fn rust_functions() -> &'static BTreeSet<String> {
    static NAMES: std::sync::OnceLock<BTreeSet<String>> = std::sync::OnceLock::new();
    NAMES.get_or_init(|| {
        let mut names = BTreeSet::new();
        let mut dirs: Vec<PathBuf> = ["engine", "runner", "src", "tests", "python/src"]
            .iter()
            .map(|d| repo().join(d))
            .collect();
        while let Some(dir) = dirs.pop() {
            let Ok(entries) = std::fs::read_dir(&dir) else {
                continue;
            };
            for path in entries.map(|e| e.unwrap().path()) {
                if path.is_dir() {
                    dirs.push(path);
                } else if path.extension().is_some_and(|e| e == "rs") {
                    let text = std::fs::read_to_string(&path).unwrap_or_default();
                    for rest in text.split("fn ").skip(1) {
                        let name: String = rest
                            .chars()
                            .take_while(|c| c.is_alphanumeric() || *c == '_')
                            .collect();
                        names.insert(name);
                    }
                }
            }
        }
        names
    })
}

fn doc_files() -> Vec<String> {
    let mut files = vec!["README.md".to_string(), "templates/README.md".to_string()];
    let mut docs: Vec<String> = std::fs::read_dir(repo().join("docs"))
        .expect("docs/ exists")
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".md"))
        .map(|n| format!("docs/{n}"))
        .collect();
    docs.sort();
    files.extend(docs);
    files
}

#[test]
fn every_runner_command_flag_profile_path_and_link_in_the_docs_exists() {
    let help = Help::new();
    let mut all = Checked::default();
    for file in doc_files() {
        let text = std::fs::read_to_string(repo().join(&file)).unwrap();
        let checked = check_markdown(&file, &text, &help);
        all.problems.extend(checked.problems);
        all.commands += checked.commands;
        all.manifests += checked.manifests;
    }
    eprintln!(
        "checked {} runner command lines and {} manifests",
        all.commands, all.manifests
    );
    // So that the test cannot pass by finding nothing to check.
    assert!(
        all.commands >= 60 && all.manifests >= 2,
        "only {} runner command lines and {} manifests found in the docs",
        all.commands,
        all.manifests
    );
    assert!(all.problems.is_empty(), "{}", all.problems.join("\n"));
}

#[test]
fn the_docs_checker_refuses_bad_commands_paths_profiles_and_links() {
    let help = Help::new();
    let cases = [
        ("```sh\nrunner run experiments/quickstart.yaml --fast\n```\n", "no flag `--fast`"),
        ("Run `runner frobnicate experiments/fig1.yaml`.\n", "not a subcommand"),
        ("```sh\nrunner report experiments/nonexistent.yaml\n```\n", "does not exist"),
        ("See `results/reports/nonexistent.md`.\n", "does not exist"),
        (
            "```sh\nrunner slurm experiments/fig2b.yaml --profile paper \\\n    --shards 4 --cpus 2\n```\n",
            "no flag `--cpus`",
        ),
        ("Use `runner plan experiments/fig2b.yaml --profile nosuch`.\n", "no profile `nosuch`"),
        (
            "`runner compare experiments/fig2a.yaml --profiles local,overdamp`\n",
            "no profile `overdamp`",
        ),
        ("[the model](docs/nonexistent.md)\n", "does not exist"),
        ("[contact](docs/model.md#no-such-heading)\n", "no heading with anchor"),
        (
            "```yaml\nname: t\nscene:\n  rigidty: 1.0e-3\n```\n",
            "the manifest in this code block is invalid",
        ),
        (
            "The test `a_tight_trefoil_stays_tied_at_any_resolution` checks it.\n",
            "no function `a_tight_trefoil_stays_tied_at_any_resolution`",
        ),
    ];
    for (text, expected) in cases {
        let problems = check_markdown("README.md", text, &help).problems;
        assert!(
            problems.iter().any(|p| p.contains(expected)),
            "{text:?}: expected a problem containing {expected:?}, got {problems:?}"
        );
    }
    // And good lines pass, including placeholders and a continued line.
    let good = "```sh\nrunner experiments/fig2b.yaml --profile quick --jobs 2   # a comment\n\
                runner slurm experiments/fig2b.yaml --profile paper --shards 256 \\\n  [--partition P] [--submit]\n```\n\
                `runner SUB --help`, `runner plan --shard I/N`, `results/reports/<name>.md`,\n\
                `runner compare MANIFEST --profiles A,B [--out FILE]`, [model](docs/model.md#flows),\n\
                the test `a_tight_trefoil_needs_the_fine_grid_and_then_stays_tied`.\n";
    let checked = check_markdown("README.md", good, &help);
    assert!(checked.problems.is_empty(), "{:?}", checked.problems);
    assert_eq!(checked.commands, 5, "command lines in the good text");
}
