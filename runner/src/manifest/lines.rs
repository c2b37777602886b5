//! Dotted key path → line number, from the block structure of the YAML text (serde_yaml keeps
//! no positions for values), so that every error can name its line.

use std::collections::HashMap;

/// Dotted key path → line (1-based), from the block structure of the text.
#[derive(Debug, Default)]
pub struct LineIndex {
    lines: HashMap<String, usize>,
    /// (line, path) in file order, for errors located by line.
    by_line: Vec<(usize, String)>,
}

impl LineIndex {
    pub fn new(text: &str) -> Self {
        let mut idx = LineIndex::default();
        let mut stack: Vec<(usize, String)> = Vec::new();
        for (no, raw) in text.lines().enumerate() {
            let content = raw.split(" #").next().unwrap_or("");
            let trimmed = content.trim_start();
            if trimmed.is_empty() || trimmed.starts_with('#') || trimmed.starts_with('-') {
                continue;
            }
            let indent = content.len() - trimmed.len();
            let Some(colon) = trimmed.find(':') else {
                continue;
            };
            let key = trimmed[..colon]
                .trim()
                .trim_matches(|c| c == '"' || c == '\'');
            if key.is_empty() || key.contains(|c: char| c.is_whitespace() || c == '{' || c == '[') {
                continue;
            }
            while stack.last().is_some_and(|(i, _)| *i >= indent) {
                stack.pop();
            }
            let path = match stack.last() {
                Some((_, p)) => format!("{p}.{key}"),
                None => key.to_string(),
            };
            idx.lines.entry(path.clone()).or_insert(no + 1);
            idx.by_line.push((no + 1, path.clone()));
            stack.push((indent, path));
        }
        idx
    }

    /// Line of `path`, or of its nearest listed parent.
    pub fn line_of(&self, path: &str) -> Option<usize> {
        let mut p = path;
        loop {
            if let Some(l) = self.lines.get(p) {
                return Some(*l);
            }
            p = &p[..p.rfind('.')?];
        }
    }

    /// The key whose line is `line` or the nearest before it.
    pub fn key_at(&self, line: usize) -> Option<&str> {
        self.by_line
            .iter()
            .rev()
            .find(|(l, _)| *l <= line)
            .map(|(_, p)| p.as_str())
    }
}
