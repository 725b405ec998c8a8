//! Scene errors that say where: file, line, key and what was expected.

use std::error::Error;
use std::fmt;
use std::ops::Range;
use std::sync::Arc;
use toml::de::{DeTable, DeValue};
use underarm_control::{arai, hong, lqr};

/// A problem with a scene file.
#[derive(Clone, Debug)]
pub struct SceneError {
    /// The scene file's name, as given to the loader.
    pub file: String,
    /// The 1-based line the problem is on, where known.
    pub line: Option<usize>,
    /// Dotted key path, e.g. `arm.link1.mass`.
    pub key: Option<String>,
    /// What is wrong, in words.
    pub message: String,
    /// A refused plan's typed reason (the error's `source()`); None for other problems.
    pub reason: Option<Arc<dyn Reason>>,
}

impl SceneError {
    /// The refused plan's reason code (e.g. `torque_limit`); None for other problems.
    pub fn code(&self) -> Option<&str> {
        self.reason.as_deref().map(Reason::code)
    }
}

/// Equal where file, line, key, message and the reason's code are.
impl PartialEq for SceneError {
    fn eq(&self, other: &Self) -> bool {
        (&self.file, self.line, &self.key, &self.message, self.code())
            == (
                &other.file,
                other.line,
                &other.key,
                &other.message,
                other.code(),
            )
    }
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

impl Error for SceneError {
    fn source(&self) -> Option<&(dyn Error + 'static)> {
        self.reason.as_deref().map(|r| r as &(dyn Error + 'static))
    }
}

pub use crate::limits::FieldError;

/// Why a plan is refused, typed: an error with a stable, machine-readable code. The built-in
/// kinds refuse with the control crate's errors ([`arai::PlanError`], [`hong::PlanError`]) or a
/// [`Refused`]; a kind of one's own may refuse with an error type of its own (its `source()`
/// chain kept) by implementing this.
pub trait Reason: Error + Send + Sync + 'static {
    /// A stable snake_case name of the reason, e.g. `torque_limit`, for programs to match on.
    fn code(&self) -> &str;
}

impl Reason for arai::PlanError {
    fn code(&self) -> &str {
        arai::PlanError::code(self)
    }
}

impl Reason for hong::PlanError {
    fn code(&self) -> &str {
        hong::PlanError::code(self)
    }
}

impl Reason for lqr::LqrError {
    fn code(&self) -> &str {
        lqr::LqrError::code(self)
    }
}

/// A reason given in words, with its code: a refusal that has no error type of its own.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{message}")]
pub struct Refused {
    /// The refusal's code, a short machine-readable name.
    pub code: &'static str,
    /// The refusal's message.
    pub message: String,
}

impl Reason for Refused {
    fn code(&self) -> &str {
        self.code
    }
}

/// Why a controller refuses its plan for a scene: the scene key the plan founders on (dotted
/// from the scene's root, for example `controller.target.psi` or `initial.psi`) and the typed
/// reason, whose text is the refusal's message.
#[derive(Clone, Debug)]
pub struct Refusal {
    /// The scene key the plan founders on, dotted from the root (None: the scene as a whole).
    pub key: Option<String>,
    reason: Arc<dyn Reason>,
}

impl Refusal {
    /// A refusal for `reason`, about one key of the scene or (None) the scene as a whole.
    pub fn new(key: Option<String>, reason: impl Reason) -> Self {
        Refusal {
            key,
            reason: Arc::new(reason),
        }
    }

    /// A refusal about one key of the scene, in words, with its code.
    pub fn at(key: impl Into<String>, code: &'static str, message: impl Into<String>) -> Self {
        let message = message.into();
        Refusal::new(Some(key.into()), Refused { code, message })
    }

    /// The typed reason (downcast it to the kind's error type: `reason().downcast_ref()` on
    /// `dyn Error`).
    pub(crate) fn reason(&self) -> &dyn Reason {
        &*self.reason
    }

    /// The reason, shared (a [`SceneError`]'s `reason`).
    pub(crate) fn shared_reason(&self) -> Arc<dyn Reason> {
        Arc::clone(&self.reason)
    }
}

/// A refusal about the scene as a whole (no key), so that `?` refuses with a typed error.
impl<R: Reason> From<R> for Refusal {
    fn from(reason: R) -> Self {
        Refusal::new(None, reason)
    }
}

/// A key's part split from its array index: `t[3]` is `("t", Some(3))`.
fn indexed(part: &str) -> (&str, Option<usize>) {
    part.strip_suffix(']')
        .and_then(|p| p.split_once('['))
        .and_then(|(name, i)| Some((name, Some(i.parse().ok()?))))
        .unwrap_or((part, None))
}

/// The scene's text, for turning byte offsets and key paths into line numbers.
pub struct Source<'a> {
    /// The scene file's name.
    pub file: &'a str,
    /// The scene file's text.
    pub text: &'a str,
}

impl Source<'_> {
    pub(crate) fn line_of(&self, offset: usize) -> usize {
        self.text[..offset.min(self.text.len())]
            .matches('\n')
            .count()
            + 1
    }

    /// The span of a dotted key (the deepest part of it that exists in the file; a quoted key
    /// may hold dots, as a sweep's `"controller.target.phi"`); a part may index an array
    /// (`torque.t[3]`, `brake_schedule[1].t`).
    pub(crate) fn span_of(&self, key: &str) -> Option<Range<usize>> {
        self.span_of_path(key.split('.'))
    }

    /// The span of the key whose parts are `parts`: the deepest of them that exists in the
    /// file, a run of parts joined at dots where one quoted key holds them.
    pub(crate) fn span_of_path<'k>(
        &self,
        parts: impl IntoIterator<Item = &'k str>,
    ) -> Option<Range<usize>> {
        let root = DeTable::parse(self.text).ok()?;
        let parts: Vec<&str> = parts.into_iter().collect();
        let mut table = Some(root.get_ref());
        let mut span = None;
        let mut i = 0;
        while let Some(t) = table.filter(|_| i < parts.len()) {
            // The longest run of the parts that names a key of this table.
            let found = (i + 1..=parts.len()).rev().find_map(|j| {
                let joined = parts[i..j].join(".");
                let (name, index) = indexed(&joined);
                let (k, v) = t.get_key_value(name)?;
                Some((j, index, k, v))
            });
            let Some((next, index, k, mut v)) = found else {
                break;
            };
            span = Some(k.span());
            i = next;
            if let Some(ix) = index {
                match v.get_ref() {
                    DeValue::Array(a) if ix < a.len() => {
                        v = &a[ix];
                        span = Some(v.span());
                    }
                    _ => break,
                }
            }
            table = match v.get_ref() {
                DeValue::Table(t) => Some(t),
                _ => None,
            };
        }
        span
    }

    /// The 1-based line of a sweep's `grid` entry for `key` (a key holding dots, quoted).
    pub(crate) fn grid_line(&self, key: &str) -> Option<usize> {
        let span = self.span_of_path(["sweep", "grid", key])?;
        // Only the entry itself, not the `[sweep]` it would fall back to.
        self.span_of("sweep.grid")
            .is_some_and(|grid| span.start > grid.start)
            .then(|| self.line_of(span.start))
    }

    pub(crate) fn error(&self, e: FieldError) -> SceneError {
        let line = self.span_of(&e.key).map(|s| self.line_of(s.start));
        SceneError {
            file: self.file.to_string(),
            line,
            key: Some(e.key),
            message: e.message,
            reason: None,
        }
    }

    /// A deserialization error, with the key path serde tracked.
    pub(crate) fn serde_error(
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
            message: crate::limits::clipped(inner.message(), crate::limits::MESSAGE_BYTES),
            reason: None,
        }
    }
}
