//! The `[controller]` table and the [`Registry`] of controller kinds. A kind is registered
//! once, with its name and its settings type ([`ControllerSettings`]: serde, checks, the builder
//! of its [`Controller`]); the scene loader, `check`, `sweep`, the viewer and the error messages
//! all read the registry. The project's own kinds, each in its own file, go through it too.

mod arai_common;
pub mod arai_ptp;
mod arai_step;
mod arai_track;
mod hong_averaging;
pub mod hong_model;
pub mod hong_vibration;
pub mod open_loop;
mod pd;

use super::Scene;
use super::error::{FieldError, Refusal, SceneError, Source};
use serde::de::DeserializeOwned;
use std::any::Any;
use std::collections::BTreeMap;
use std::fmt;
use std::path::Path;
use std::sync::{Arc, OnceLock};
use toml::Spanned;
use toml::de::DeTable;
use underarm_control::Controller;

pub use arai_common::{GainsSpec, LawSpec, ModelSpec};
pub use arai_ptp::AraiPtpSpec;
pub use arai_step::AraiStepSpec;
pub(crate) use arai_track::AraiTrackSpec;
pub(crate) use hong_averaging::HongAveragingSpec;
pub use hong_vibration::{CompensationSpec, FeedbackSpec, HongVibrationSpec};
pub use open_loop::{OpenLoopSpec, SignalSpec};
pub use pd::PdSpec;

/// What a controller's settings may need while they are checked.
pub struct Context<'a> {
    /// The scene file's folder (for tables a setting names).
    pub dir: &'a Path,
    /// The scene's control period, s (checked), for the size of precomputed plans.
    pub control_period: f64,
}

/// How `underarm robustness` scores a kind's runs.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Scoring {
    /// The run's `arrival` at the controller's [`Aim`](underarm_control::Aim), and no brake
    /// slip.
    Arrival,
    /// The final errors of an Arai move within the Fig. 8 bands, and no brake slip.
    AraiFinal,
    /// The controller's `landed` report, and the true final joint-2 error (Hong).
    HongLanded,
    /// The controller's `averaged_model_holds` report.
    AveragedModel,
    /// The final angles within a band of the unperturbed run with the same seed.
    #[default]
    Reference,
}

/// The `[controller]` keys the viewer's drag sets to the joint angles under the pointer
/// (relative to `[controller]`, for example `target.phi`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Targets {
    pub phi: Option<&'static str>,
    pub psi: Option<&'static str>,
}

/// What the plots mark for a kind: the joint targets `[phi, psi]` it aims at, and a phase-plane
/// target `(psi, psi')` where it has a non-zero rate there.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Goal {
    pub joints: [Option<f64>; 2],
    pub phase: Option<(f64, f64)>,
}

/// One kind of controller's settings: the `[controller]` table less its `kind`, read by serde
/// (with `#[serde(deny_unknown_fields)]`, an unknown key is a located error too).
pub trait ControllerSettings:
    DeserializeOwned + Clone + fmt::Debug + Send + Sync + 'static
{
    /// Checks values (and loads any file they name); keys are relative to `[controller]`.
    /// Default: nothing to check beyond the types.
    fn check(&mut self, _ctx: &Context) -> Result<(), FieldError> {
        Ok(())
    }

    /// The controller for a run of `scene`, or why the plan is refused.
    fn build(&self, scene: &Scene) -> Result<Box<dyn Controller>, Refusal>;

    /// How `underarm robustness` scores the runs. Default: [`Scoring::Reference`].
    fn scoring(&self) -> Scoring {
        Scoring::Reference
    }

    /// The keys the viewer's drag sets. Default: none (the drag says there is no target).
    fn targets(&self) -> Targets {
        Targets::default()
    }

    /// What the plots mark. Default: nothing.
    fn goal(&self) -> Goal {
        Goal::default()
    }
}

/// The settings of any registered kind.
trait Settings: fmt::Debug + Send + Sync {
    fn build(&self, scene: &Scene) -> Result<Box<dyn Controller>, Refusal>;
    fn scoring(&self) -> Scoring;
    fn targets(&self) -> Targets;
    fn goal(&self) -> Goal;
    fn clone_box(&self) -> Box<dyn Settings>;
    fn as_any(&self) -> &dyn Any;
    fn as_any_mut(&mut self) -> &mut dyn Any;
}

impl<T: ControllerSettings> Settings for T {
    fn build(&self, scene: &Scene) -> Result<Box<dyn Controller>, Refusal> {
        ControllerSettings::build(self, scene)
    }
    fn scoring(&self) -> Scoring {
        ControllerSettings::scoring(self)
    }
    fn targets(&self) -> Targets {
        ControllerSettings::targets(self)
    }
    fn goal(&self) -> Goal {
        ControllerSettings::goal(self)
    }
    fn clone_box(&self) -> Box<dyn Settings> {
        Box::new(self.clone())
    }
    fn as_any(&self) -> &dyn Any {
        self
    }
    fn as_any_mut(&mut self) -> &mut dyn Any {
        self
    }
}

type Parse = fn(Spanned<DeTable<'_>>, &Context, &Source) -> Result<Box<dyn Settings>, SceneError>;

/// The controller kinds a scene may name, by name (cheap to clone).
#[derive(Clone)]
pub struct Registry {
    kinds: Arc<BTreeMap<&'static str, Parse>>,
}

impl fmt::Debug for Registry {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.debug_list().entries(self.names()).finish()
    }
}

impl Default for Registry {
    fn default() -> Self {
        Registry::builtin()
    }
}

fn builtin() -> Registry {
    let mut r = Registry::empty();
    r.register::<OpenLoopSpec>("open_loop")
        .register::<PdSpec>("pd")
        .register::<AraiPtpSpec>("arai_ptp")
        .register::<AraiTrackSpec>("arai_track")
        .register::<AraiStepSpec>("arai_step")
        .register::<HongVibrationSpec>("hong_vibration")
        .register::<HongAveragingSpec>("hong_averaging");
    r
}

impl Registry {
    /// No kinds at all.
    pub(crate) fn empty() -> Self {
        Registry {
            kinds: Arc::new(BTreeMap::new()),
        }
    }

    /// The project's own kinds: `arai_ptp`, `arai_step`, `arai_track`, `hong_averaging`,
    /// `hong_vibration`, `open_loop` and `pd`.
    pub fn builtin() -> Self {
        static BUILTIN: OnceLock<Registry> = OnceLock::new();
        BUILTIN.get_or_init(builtin).clone()
    }

    /// Adds the kind `name` with settings `S`: a scene names it with `kind = "name"`. A kind of
    /// the same name is replaced.
    pub fn register<S: ControllerSettings>(&mut self, name: &'static str) -> &mut Self {
        Arc::make_mut(&mut self.kinds).insert(name, parse::<S>);
        self
    }

    /// The kinds' names, sorted.
    pub(crate) fn names(&self) -> impl Iterator<Item = &'static str> + '_ {
        self.kinds.keys().copied()
    }

    pub fn contains(&self, name: &str) -> bool {
        self.kinds.contains_key(name)
    }

    /// Reads `[controller]`'s settings for `kind`.
    pub(crate) fn parse(
        &self,
        kind: &str,
        table: Spanned<DeTable<'_>>,
        ctx: &Context,
        src: &Source,
    ) -> Result<ControllerSpec, SceneError> {
        let Some((&name, parse)) = self.kinds.get_key_value(kind) else {
            return Err(src.error(FieldError::new(
                "controller.kind",
                format!(
                    "unknown controller `{kind}`: expected one of {}",
                    self.one_of()
                ),
            )));
        };
        Ok(ControllerSpec {
            kind: name,
            settings: parse(table, ctx, src)?,
        })
    }

    /// The kinds' names, comma-separated.
    pub(crate) fn one_of(&self) -> String {
        self.names().collect::<Vec<_>>().join(", ")
    }
}

/// A scene's `[controller]`: its kind and its checked settings.
pub struct ControllerSpec {
    kind: &'static str,
    settings: Box<dyn Settings>,
}

impl Clone for ControllerSpec {
    fn clone(&self) -> Self {
        ControllerSpec {
            kind: self.kind,
            settings: self.settings.clone_box(),
        }
    }
}

impl fmt::Debug for ControllerSpec {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.debug_struct("ControllerSpec")
            .field("kind", &self.kind)
            .field("settings", &self.settings)
            .finish()
    }
}

impl ControllerSpec {
    /// The name the scene gives its kind.
    pub fn kind(&self) -> &'static str {
        self.kind
    }

    /// The settings, if they are of type `S`.
    pub fn settings<S: ControllerSettings>(&self) -> Option<&S> {
        self.settings.as_any().downcast_ref()
    }

    /// The settings to change in code, if they are of type `S`. A change is not checked, and
    /// an override ([`Scene::set`]) reads the scene's text again: prefer overrides.
    pub fn settings_mut<S: ControllerSettings>(&mut self) -> Option<&mut S> {
        self.settings.as_any_mut().downcast_mut()
    }

    /// The controller for a run of `scene`, or why the plan is refused.
    pub fn build(&self, scene: &Scene) -> Result<Box<dyn Controller>, Refusal> {
        self.settings.build(scene)
    }

    /// See [`ControllerSettings::scoring`].
    pub(crate) fn scoring(&self) -> Scoring {
        self.settings.scoring()
    }

    /// See [`ControllerSettings::targets`].
    pub(crate) fn targets(&self) -> Targets {
        self.settings.targets()
    }

    /// See [`ControllerSettings::goal`].
    pub(crate) fn goal(&self) -> Goal {
        self.settings.goal()
    }
}

/// Reads and checks one kind's settings; every key is placed under `controller`.
fn parse<S: ControllerSettings>(
    table: Spanned<DeTable<'_>>,
    ctx: &Context,
    src: &Source,
) -> Result<Box<dyn Settings>, SceneError> {
    let mut s: S = serde_path_to_error::deserialize(toml::Deserializer::from(table))
        .map_err(|e| src.serde_error("controller", e))?;
    s.check(ctx).map_err(|e| {
        src.error(FieldError {
            key: format!("controller.{}", e.key),
            message: e.message,
        })
    })?;
    Ok(Box::new(s))
}
