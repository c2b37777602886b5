//! The manifest error, and the context that builds one from a dotted key.

use super::lines::LineIndex;

/// An invalid manifest: which key, on which line, what is wrong and how to fix it.
#[derive(Debug, Clone, PartialEq)]
pub struct ManifestError {
    pub file: String,
    /// Dotted key path (`scene.rigidity`, `sweep.length`, `profiles.quick.run.duration`).
    pub key: String,
    /// 1-based line, when known.
    pub line: Option<usize>,
    pub message: String,
    pub hint: Option<String>,
}

impl std::fmt::Display for ManifestError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.line {
            Some(l) => write!(f, "{}:{l}: `{}`: {}", self.file, self.key, self.message)?,
            None => write!(f, "{}: `{}`: {}", self.file, self.key, self.message)?,
        }
        if let Some(h) = &self.hint {
            write!(f, "\n  hint: {h}")?;
        }
        Ok(())
    }
}

impl std::error::Error for ManifestError {}

/// The file being read and its line index: turns a dotted key into a located error.
pub(super) struct Ctx<'a> {
    pub file: String,
    pub lines: &'a LineIndex,
}

impl Ctx<'_> {
    pub fn err(&self, key: &str, message: impl Into<String>) -> ManifestError {
        ManifestError {
            file: self.file.clone(),
            key: key.to_string(),
            line: self.lines.line_of(key),
            message: message.into(),
            hint: None,
        }
    }
}

/// `prefix.key`, or `key` at the top level.
pub(super) fn join(prefix: &str, key: &str) -> String {
    if prefix.is_empty() {
        key.to_string()
    } else {
        format!("{prefix}.{key}")
    }
}
