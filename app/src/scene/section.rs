//! Top-level tables of a scene file that a module above the scene loader owns (`[robustness]`,
//! read by `underarm robustness`). The loader knows such a table only by its [`Section`] type,
//! registered in the [`Registry`](super::Registry) it reads with: it sets the table aside, has
//! the type check it (alone, then against the checked scene), and keeps it as the scene's text
//! gives it. Its owner reads it again from that text ([`Scene::section`]): the same parse, so
//! every error is placed at the file's line. The scene module imports none of its owners.

use super::Scene;
use super::error::{FieldError, SceneError, Source};
use serde::de::DeserializeOwned;
use toml::Spanned;
use toml::de::{DeTable, DeValue};

/// The settings of one top-level scene table that another module owns, read by serde (with
/// `#[serde(deny_unknown_fields)]`, an unknown key is a located error too).
pub trait Section: DeserializeOwned + 'static {
    /// The table's name in the scene file (`robustness`).
    const NAME: &'static str;
    /// What the table holds, for the error where `NAME` is not a table ("expected a table:
    /// ..."), e.g. "`[robustness]` with `runs`, `families` or `levels`".
    const EXPECTED: &'static str;

    /// Checks values; keys are relative to the table. Default: nothing beyond the types.
    fn check(&self) -> Result<(), FieldError> {
        Ok(())
    }

    /// Checks the table against the rest of the scene, itself checked; keys are from the
    /// scene's root. Default: nothing.
    fn applies_to(&self, _scene: &Scene) -> Result<(), FieldError> {
        Ok(())
    }
}

/// A section read and checked by itself, waiting for the scene it is checked against.
pub(crate) trait Checked {
    fn applies_to(&self, scene: &Scene) -> Result<(), FieldError>;
}

impl<S: Section> Checked for S {
    fn applies_to(&self, scene: &Scene) -> Result<(), FieldError> {
        Section::applies_to(self, scene)
    }
}

/// How the loader reads a registered section.
pub(crate) type Read = fn(Spanned<DeValue<'_>>, &Source) -> Result<Box<dyn Checked>, SceneError>;

/// [`Read`] for `S`.
pub(crate) fn read_checked<S: Section>(
    value: Spanned<DeValue<'_>>,
    src: &Source,
) -> Result<Box<dyn Checked>, SceneError> {
    Ok(Box::new(read::<S>(value, src)?))
}

/// Reads and checks `S`'s table (not yet against the scene).
fn read<S: Section>(value: Spanned<DeValue<'_>>, src: &Source) -> Result<S, SceneError> {
    let span = value.span();
    let DeValue::Table(table) = value.into_inner() else {
        return Err(src.error(FieldError::new(
            S::NAME,
            format!("expected a table: {}", S::EXPECTED),
        )));
    };
    let s: S =
        serde_path_to_error::deserialize(toml::Deserializer::from(Spanned::new(span, table)))
            .map_err(|e| src.serde_error(S::NAME, e))?;
    s.check().map_err(|e| {
        src.error(FieldError {
            key: format!("{}.{}", S::NAME, e.key),
            message: e.message,
        })
    })?;
    Ok(s)
}

impl Scene {
    /// The scene's `[S::NAME]` table, read and checked by itself as the loader did (None where
    /// the file has none); an error is placed at the file's line.
    pub fn section<S: Section>(&self) -> Result<Option<S>, SceneError> {
        let src = Source {
            file: &self.file,
            text: &self.source,
        };
        let mut root = DeTable::parse(src.text).expect("a scene's text was read as TOML before");
        match root.get_mut().remove(S::NAME) {
            Some(value) => read::<S>(value, &src).map(Some),
            None => Ok(None),
        }
    }
}
