//! Scene errors that say where: file, line, key and what was expected.

use std::fmt;
use std::ops::Range;
use toml::de::{DeTable, DeValue};

/// A problem with a scene file.
#[derive(Clone, Debug, PartialEq)]
pub struct SceneError {
    pub file: String,
    pub line: Option<usize>,
    /// Dotted key path, e.g. `arm.link1.mass`.
    pub key: Option<String>,
    pub message: String,
}

impl fmt::Display for SceneError {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        write!(f, "{}", self.file)?;
        if let Some(line) = self.line {
            write!(f, ":{line}")?;
        }
        if let Some(key) = &self.key {
            write!(f, ": `{key}`")?;
        }
        write!(f, ": {}", self.message)
    }
}

impl std::error::Error for SceneError {}

pub use crate::limits::FieldError;

/// Why a controller refuses its plan for a scene: the scene key the plan founders on (dotted
/// from the scene's root, for example `controller.target.psi` or `initial.psi`) and why.
#[derive(Clone, Debug, PartialEq)]
pub struct Refusal {
    pub key: Option<String>,
    pub message: String,
}

impl Refusal {
    /// A refusal about one key of the scene.
    pub fn at(key: impl Into<String>, message: impl Into<String>) -> Self {
        Refusal {
            key: Some(key.into()),
            message: message.into(),
        }
    }
}

impl From<String> for Refusal {
    fn from(message: String) -> Self {
        Refusal { key: None, message }
    }
}

impl From<&str> for Refusal {
    fn from(message: &str) -> Self {
        message.to_string().into()
    }
}

/// The scene's text, for turning byte offsets and key paths into line numbers.
pub struct Source<'a> {
    pub file: &'a str,
    pub text: &'a str,
}

impl Source<'_> {
    pub fn line_of(&self, offset: usize) -> usize {
        self.text[..offset.min(self.text.len())]
            .matches('\n')
            .count()
            + 1
    }

    /// The span of a dotted key (the deepest part of it that exists in the file).
    pub fn span_of(&self, key: &str) -> Option<Range<usize>> {
        let root = DeTable::parse(self.text).ok()?;
        let mut table = root.get_ref();
        let mut span = None;
        for part in key.split('.') {
            let (k, v) = table.get_key_value(part)?;
            span = Some(k.span());
            match v.get_ref() {
                DeValue::Table(t) => table = t,
                _ => break,
            }
        }
        span
    }

    pub fn error(&self, e: FieldError) -> SceneError {
        let line = self.span_of(&e.key).map(|s| self.line_of(s.start));
        SceneError {
            file: self.file.to_string(),
            line,
            key: Some(e.key),
            message: e.message,
        }
    }

    /// A deserialization error, with the key path serde tracked.
    pub fn serde_error(
        &self,
        prefix: &str,
        e: serde_path_to_error::Error<toml::de::Error>,
    ) -> SceneError {
        let path = e.path().to_string();
        let key = match (prefix, path.as_str()) {
            (p, ".") => p.to_string(),
            ("", k) => k.to_string(),
            (p, k) => format!("{p}.{k}"),
        };
        let inner = e.into_inner();
        let line = inner
            .span()
            .map(|s| self.line_of(s.start))
            .or_else(|| self.span_of(&key).map(|s| self.line_of(s.start)));
        SceneError {
            file: self.file.to_string(),
            line,
            key: (!key.is_empty()).then_some(key),
            message: inner.message().to_string(),
        }
    }
}
