//! The `[controller]` table and the [`Registry`] of controller kinds. A kind is registered
//! once, with its name and its settings type ([`ControllerSettings`]: serde, checks, the builder
//! of its [`Controller`]); the scene loader, `check`, `sweep`, the viewer and the error messages
//! all read the registry. The project's own kinds, each in its own file, go through it too.

mod arai_common;
pub mod arai_ptp;
mod arai_step;
mod arai_track;
mod arm_needs;
mod hong_averaging;
pub mod hong_model;
pub mod hong_vibration;
pub mod lqr;
pub mod open_loop;
mod pd;
mod slider;
pub mod trajectory;
mod trajectory_file;

use super::Scene;
use super::error::{FieldError, Refusal, SceneError, Source};
use super::section::{self, Section};
use serde::de::DeserializeOwned;
use std::any::Any;
use std::collections::BTreeMap;
use std::fmt;
use std::path::Path;
use std::sync::Arc;
use toml::Spanned;
use toml::de::DeTable;
use underarm_control::{ArmState, Controller, Report};

pub use arai_common::{GainsSpec, LawSpec, ModelSpec};
pub use arai_ptp::AraiPtpSpec;
pub use arai_step::AraiStepSpec;
pub(crate) use arai_track::AraiTrackSpec;
pub(crate) use hong_averaging::HongAveragingSpec;
pub use hong_vibration::{CompensationSpec, FeedbackSpec, HongVibrationSpec};
pub use lqr::LqrSpec;
pub use open_loop::{OpenLoopSpec, SignalSpec};
pub use pd::PdSpec;
pub use slider::{Quantity, Slider};
pub use trajectory::TrajectorySpec;

/// What a controller's settings may need while they are checked.
pub struct Context<'a> {
    /// The scene file's folder (for tables a setting names).
    pub dir: &'a Path,
    /// The scene's control period, s (checked), for the size of precomputed plans.
    pub control_period: f64,
}

/// How `underarm robustness` scores a kind's runs: one of the project's criteria, or the kind's
/// own ([`Scoring::Custom`]).
#[derive(Clone, Debug, Default)]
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
    /// The final state within dfki's tolerance of a goal state (the vertical arm's balance and
    /// swing-up).
    Goal(ArmState),
    /// The final angles within a band of the unperturbed run with the same seed.
    #[default]
    Reference,
    /// The kind's own criterion.
    Custom(Arc<dyn Score>),
}

/// A kind's own robustness criterion ([`Scoring::Custom`]), judged on what a finished run
/// leaves (a run that diverged, or whose plan was refused, has failed already).
pub trait Score: fmt::Debug + Send + Sync {
    /// What counts as a success: a sentence for `robustness.md` and `robustness.json`.
    fn description(&self) -> String;

    /// None for a success, else the failure's kind (a snake_case word, the CSV's `failure`)
    /// and a sentence.
    fn judge(&self, run: &Finished) -> Option<(&'static str, String)>;
}

/// What a finished run leaves for a [`Score`] to judge.
#[derive(Clone, Copy, Debug)]
pub struct Finished<'a> {
    /// The arm's true state at the end.
    pub end: &'a ArmState,
    /// The controller's report.
    pub report: &'a Report,
    /// When the brake first slipped, s (None: it never did).
    pub first_slip: Option<f64>,
    /// When the arm arrived at the controller's aim for good, s (None: it did not).
    pub arrival: Option<f64>,
}

/// The `[controller]` keys the viewer's drag sets to the joint angles under the pointer
/// (relative to `[controller]`, for example `target.phi`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Targets {
    /// The key for joint 1's angle `phi` (None: the drag does not set it).
    pub phi: Option<&'static str>,
    /// The key for joint 2's angle `psi` (None: the drag does not set it).
    pub psi: Option<&'static str>,
}

/// What the plots mark for a kind: the joint targets `[phi, psi]` it aims at, and a phase-plane
/// target `(psi, psi')` where it has a non-zero rate there.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Goal {
    /// The joint targets `[phi, psi]`, rad (None: no target on that joint).
    pub joints: [Option<f64>; 2],
    /// The phase-plane target `(psi, psi')`, rad and rad/s (None: none).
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

    /// How the window offers the number at `key` (relative to `[controller]`, for example
    /// `target.psi`). Default: the quantity its last part names ([`Quantity::of`]).
    fn slider(&self, key: &str) -> Slider {
        Slider::new(Quantity::of(key))
    }

    /// The words the setting at `key` (relative to `[controller]`) takes, offered as a combo
    /// box. Default: none (a word setting is not offered).
    fn choices(&self, _key: &str) -> Option<&'static [&'static str]> {
        None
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
    fn slider(&self, key: &str) -> Slider;
    fn choices(&self, key: &str) -> Option<&'static [&'static str]>;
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
    fn slider(&self, key: &str) -> Slider {
        ControllerSettings::slider(self, key)
    }
    fn choices(&self, key: &str) -> Option<&'static [&'static str]> {
        ControllerSettings::choices(self, key)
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

/// The controller kinds a scene may name, by name, and the tables other modules own
/// ([`Section`]s), by name (cheap to clone).
#[derive(Clone)]
pub struct Registry {
    kinds: Arc<BTreeMap<&'static str, Parse>>,
    sections: Arc<BTreeMap<&'static str, section::Read>>,
}

impl fmt::Debug for Registry {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.debug_list().entries(self.names()).finish()
    }
}

impl Registry {
    /// No kinds and no sections at all.
    pub fn empty() -> Self {
        Registry {
            kinds: Arc::new(BTreeMap::new()),
            sections: Arc::new(BTreeMap::new()),
        }
    }

    /// Adds the kind `name` with settings `S`: a scene names it with `kind = "name"`. A kind of
    /// the same name is replaced.
    pub fn register<S: ControllerSettings>(&mut self, name: &'static str) -> &mut Self {
        Arc::make_mut(&mut self.kinds).insert(name, parse::<S>);
        self
    }

    /// Adds the table `[S::NAME]`, read and checked by `S`. A section of the same name is
    /// replaced.
    pub fn section<S: Section>(&mut self) -> &mut Self {
        Arc::make_mut(&mut self.sections).insert(S::NAME, section::read_checked::<S>);
        self
    }

    /// The sections' names with their readers, sorted.
    pub(crate) fn sections(&self) -> impl Iterator<Item = (&'static str, section::Read)> + '_ {
        self.sections.iter().map(|(&n, &r)| (n, r))
    }

    /// The kinds' names, sorted.
    pub(crate) fn names(&self) -> impl Iterator<Item = &'static str> + '_ {
        self.kinds.keys().copied()
    }

    /// Whether a kind named `name` is registered.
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
                    "unknown controller `{}`: expected one of {}",
                    crate::limits::shown(kind),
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

    /// See [`ControllerSettings::slider`].
    pub fn slider(&self, key: &str) -> Slider {
        self.settings.slider(key)
    }

    /// See [`ControllerSettings::choices`].
    pub fn choices(&self, key: &str) -> Option<&'static [&'static str]> {
        self.settings.choices(key)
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
