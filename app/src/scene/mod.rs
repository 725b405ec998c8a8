//! Scene files: one experiment per TOML file. Each table is read by the settings type of the
//! component it configures (the arm's chain in [`crate::plant::arm`], [`crate::brake::Settings`],
//! [`crate::sensors::Settings`], ...: their defaults are the Arai Table I arm), checked by that
//! type, and a problem is reported with file, line and key.
//!
//! The loader imports no module above it (no runner, plot or robustness code). What it reads
//! for them comes through the [`Registry`] it is given: the controller kinds, and the top-level
//! tables other modules own ([`Section`]: `[robustness]`), which it checks at load through the
//! owner's type and keeps in the scene's text for the owner to read ([`Scene::section`]). The
//! built-in registry, and the readers that use it ([`Scene::load`], [`Scene::parse`]), are
//! assembled above both. `[output] figure` names a [`PaperFigure`]: a list of names, data of
//! the scene file, that `plot` draws.

pub use crate::angle;
pub mod controller;
mod error;
mod figure;
mod file;
pub mod output;
mod overrides;
mod section;
pub mod sweep;
pub mod timing;

pub(crate) use crate::limits;
pub use crate::limits::{at_most, finite, non_negative, positive};
pub use crate::plant::Engine;
pub(crate) use crate::plant::arm::JointMode;
pub use controller::{ControllerSettings, ControllerSpec, Registry};
pub use error::{FieldError, Reason, Refusal, Refused, SceneError, Source};
pub use figure::PaperFigure;
pub use overrides::Override;
pub use section::Section;

use crate::plant::RUNAWAY_SPEED;
use file::SceneFile;
use limits::within;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use toml::Spanned;
use toml::de::{DeTable, DeValue};
use underarm_control::{ArmParams, ArmState};

/// The embedded default experiment (`underarm run` with no scene).
pub const DEFAULT_SCENE: &str = include_str!("../../../scenes/default.toml");

/// A checked experiment: the components' settings, every default filled.
#[derive(Clone, Debug)]
pub struct Scene {
    /// `name`: the scene's name, which names its output folder `out/<name>`.
    pub name: String,
    /// Where it came from (for messages and relative paths).
    pub file: String,
    /// The folder the scene file is in; the scene's relative paths start here.
    pub dir: PathBuf,
    /// `duration`, `control_period` and `seed`.
    pub timing: timing::Settings,
    /// `[arm]`: the arm the plant and the controller's model are built from, with `[plant]`'s
    /// gravity.
    pub arm: ArmParams,
    /// `[arm.gear]`: the rotor (inertia `arm.rotor_inertia`) joined to link 1 by a spring.
    pub gear: Option<crate::plant::Gear>,
    /// Each joint's mode, from the base out (`[arm.joint1]`, `[arm.joint2]`).
    pub joints: [JointMode; 2],
    /// `[arm.joint2] rotor_inertia`: a joint-2 motor's rotor, kg m^2 (0 without one; the
    /// controller's model, [`ArmParams`], has joint 1's only).
    pub joint2_rotor_inertia: f64,
    /// `[plant]`: engine, substeps, solver iterations.
    pub plant: crate::plant::Settings,
    /// `[brake]`: the holding brake on an undriven joint, joint 2 by default (None: the scene has
    /// no `[brake]`).
    pub brake: Option<crate::brake::Settings>,
    /// `[actuator]`: the torque limit, delay, torque lag and torque noise.
    pub actuator: crate::actuator::Settings,
    /// `[sensors]`: the encoders, their noise and the readings' low-pass.
    pub sensors: crate::sensors::Settings,
    /// `[initial]`: the arm's state at `t = 0` (default: at rest at zero).
    pub initial: ArmState,
    /// `[output]`: what a run writes besides `trace.csv` and `summary.json`.
    pub output: output::Settings,
    /// `[controller]`: the controller's kind and its checked settings.
    pub controller: ControllerSpec,
    /// The `[sweep]` table, read by `underarm sweep`.
    pub sweep: Option<sweep::SweepSpec>,
    /// The TOML text the scene was read from (overrides edit it and read it again).
    pub(crate) source: Arc<str>,
    /// The controller kinds it was read with (and is read again with after an override).
    pub(crate) registry: Registry,
}

impl Scene {
    /// Loads a scene file, its controller one of `registry`'s kinds.
    pub fn load_with(path: &Path, registry: &Registry) -> Result<Scene, SceneError> {
        let file = path.display().to_string();
        let text = limits::read_text(path, limits::MAX_SCENE_BYTES).map_err(|e| SceneError {
            file: file.clone(),
            line: None,
            key: None,
            message: format!("cannot read the scene: {e}"),
            reason: None,
        })?;
        let dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
        Scene::parse_with(&file, &text, &dir, registry)
    }

    /// The embedded default scene, read with `registry`'s kinds (which its edits may name).
    pub fn default_scene_with(registry: &Registry) -> Scene {
        Scene::parse_with("<default scene>", DEFAULT_SCENE, Path::new("."), registry)
            .expect("the embedded default scene is valid")
    }

    /// As [`Scene::parse`], the controller one of `registry`'s kinds.
    pub fn parse_with(
        file: &str,
        text: &str,
        dir: &Path,
        registry: &Registry,
    ) -> Result<Scene, SceneError> {
        let src = Source { file, text };
        let mut root = DeTable::parse(text).map_err(|e| SceneError {
            file: file.to_string(),
            line: e.span().map(|s| src.line_of(s.start)),
            key: None,
            message: e.message().to_string(),
            reason: None,
        })?;
        let root_span = root.span();
        let controller = root.get_mut().remove("controller");
        let sweep = root.get_mut().remove("sweep");
        let sections: Vec<_> = registry
            .sections()
            .filter_map(|(name, read)| Some((read, root.get_mut().remove(name)?)))
            .collect();
        let raw: SceneFile = serde_path_to_error::deserialize(toml::Deserializer::from(root))
            .map_err(|e| every_table(src.serde_error("", e), registry))?;
        let controller = match controller {
            Some(c) => controller_table(c, &src, registry)?,
            None => {
                return Err(SceneError {
                    file: file.to_string(),
                    line: Some(src.line_of(root_span.end)),
                    key: Some("controller".into()),
                    message: "missing the [controller] table (with a `kind`)".into(),
                    reason: None,
                });
            }
        };
        let (kind, table) = controller;
        let defaults = timing::Settings::new(raw.duration);
        let timing = timing::Settings {
            control_period: raw.control_period.unwrap_or(defaults.control_period),
            seed: raw.seed,
            ..defaults
        };
        timing.check().map_err(|e| src.error(e))?;
        let ctx = controller::Context {
            dir,
            control_period: timing.control_period,
        };
        let controller = registry.parse(&kind, table, &ctx, &src)?;
        let sweep = sweep.map(|t| sweep_table(t, &src)).transpose()?;
        let sections = sections
            .into_iter()
            .map(|(read, table)| read(table, &src))
            .collect::<Result<Vec<_>, _>>()?;
        let mut scene =
            compose(raw, timing, controller, &src, dir, registry).map_err(|e| src.error(e))?;
        scene.sweep = sweep;
        for s in &sections {
            s.applies_to(&scene).map_err(|e| src.error(e))?;
        }
        Ok(scene)
    }

    /// The arm the controller's model is built from (the plant's own, unless a scene says
    /// otherwise).
    pub fn plant_config(&self) -> crate::plant::PlantConfig {
        crate::plant::PlantConfig {
            arm: self.arm,
            holding_torque: self.brake.map_or(0.0, |b| b.params.holding_torque),
            brake_joint: self.brake.map_or(1, |b| b.joint - 1),
            initial: self.initial,
            control_period: self.timing.control_period,
            substeps: self.plant.substeps,
            solver_iterations: self.plant.solver_iterations,
            gear: self.gear,
            joint2_rotor_inertia: self.joint2_rotor_inertia,
        }
    }

    /// Control periods in the run: `duration / control_period`.
    pub fn steps(&self) -> usize {
        self.timing.steps()
    }

    /// The controller kinds the scene was read with (and is read again with after an override).
    pub(crate) fn registry(&self) -> &Registry {
        &self.registry
    }

    /// The scene's TOML text, with the overrides set so far.
    pub fn to_toml(&self) -> String {
        self.source.to_string()
    }

    /// The value the scene's text gives a dotted key (`None` where it leaves the key to its
    /// default).
    pub fn get(&self, key: &str) -> Option<toml::Value> {
        overrides::get(&self.document(), key)
    }

    /// The value `o` gives its key in this scene's text: its own, typed as the value it
    /// replaces (see [`Override::new`]).
    pub(crate) fn written(&self, o: &Override) -> toml::Value {
        overrides::written(&self.document(), o)
    }

    /// Sets one dotted key (see [`Override::new`]) and reads the scene again, through every
    /// check of the loader; on an error the scene is left as it was.
    pub fn set(&mut self, key: &str, value: impl Into<toml::Value>) -> Result<(), SceneError> {
        self.apply(&[Override::new(key, value)])
    }

    /// Sets the keys together and reads the scene again, through every check of the loader;
    /// on an error the scene is left as it was. Values this scene was given in code since it
    /// was read (fields set directly) are read again from its text.
    pub fn apply(&mut self, overrides: &[Override]) -> Result<(), SceneError> {
        let mut doc = self.document();
        for o in overrides {
            overrides::set(&mut doc, o).map_err(|e| self.error_at(e))?;
        }
        let text = doc.to_string();
        let scene =
            Scene::parse_with(&self.file, &text, &self.dir, &self.registry).map_err(|mut e| {
                // A key the file does not have has no line of its own.
                if let Some(k) = &e.key
                    && overrides.iter().any(|o| &o.key == k)
                    && self.get(k).is_none()
                {
                    e.line = None;
                }
                e
            })?;
        *self = scene;
        Ok(())
    }

    fn document(&self) -> toml_edit::DocumentMut {
        self.source
            .parse()
            .expect("a scene's text was read as TOML before")
    }

    /// A problem with one key of this scene, placed at its line.
    pub(crate) fn error_at(&self, e: FieldError) -> SceneError {
        Source {
            file: &self.file,
            text: &self.source,
        }
        .error(e)
    }

    /// An error of one of this scene's sweep points (`point`: its grid keys and values): about
    /// a grid key, it is placed at that key's `grid` entry, where the value came from, not at
    /// the base scene's line for the key.
    pub fn at_sweep_point(
        &self,
        mut error: SceneError,
        point: &[(String, sweep::GridValue)],
    ) -> SceneError {
        let swept = error
            .key
            .as_deref()
            .and_then(|k| point.iter().find(|(p, _)| p == k));
        if let Some((key, _)) = swept {
            let src = Source {
                file: &self.file,
                text: &self.source,
            };
            error.line = src.grid_line(key).or(error.line);
        }
        error
    }

    /// A controller's refusal of its plan, placed at the key it names.
    pub(crate) fn refusal(&self, r: Refusal) -> SceneError {
        let message = format!("plan refused: {}", r.reason());
        let reason = Some(r.shared_reason());
        match r.key {
            Some(key) => SceneError {
                reason,
                ..self.error_at(FieldError { key, message })
            },
            None => SceneError {
                file: self.file.clone(),
                line: None,
                key: None,
                message,
                reason,
            },
        }
    }
}

/// Reads and checks `[sweep]`.
/// An unknown top-level key's "expected one of" list, completed with the tables read apart
/// from the rest: `controller`, `sweep` and the registry's sections (`robustness`).
fn every_table(mut e: SceneError, registry: &Registry) -> SceneError {
    let top = e.key.as_deref().is_some_and(|k| !k.contains('.'));
    if top && e.message.starts_with("unknown field") && e.message.contains("expected one of") {
        let mut sections: Vec<&str> = registry.sections().map(|(name, _)| name).collect();
        sections.sort_unstable();
        for name in ["controller", "sweep"].into_iter().chain(sections) {
            e.message.push_str(&format!(", `{name}`"));
        }
    }
    e
}

fn sweep_table(value: Spanned<DeValue<'_>>, src: &Source) -> Result<sweep::SweepSpec, SceneError> {
    let span = value.span();
    let DeValue::Table(table) = value.into_inner() else {
        return Err(src.error(FieldError::new(
            "sweep",
            "expected a table: [sweep] with `grid = {...}` or `seeds = N`",
        )));
    };
    let spec: sweep::SweepSpec =
        serde_path_to_error::deserialize(toml::Deserializer::from(Spanned::new(span, table)))
            .map_err(|e| src.serde_error("sweep", e))?;
    spec.check().map_err(|e| {
        src.error(FieldError {
            key: format!("sweep.{}", e.key),
            message: e.message,
        })
    })?;
    Ok(spec)
}

/// Splits `[controller]` into its `kind` and the rest.
fn controller_table<'a>(
    value: Spanned<DeValue<'a>>,
    src: &Source,
    registry: &Registry,
) -> Result<(String, Spanned<DeTable<'a>>), SceneError> {
    let span = value.span();
    let not_table = || {
        src.error(FieldError::new(
            "controller",
            "expected a table: [controller] with a `kind`",
        ))
    };
    let DeValue::Table(mut table) = value.into_inner() else {
        return Err(not_table());
    };
    let kind = match table.remove("kind").map(Spanned::into_inner) {
        Some(DeValue::String(s)) => s.into_owned(),
        Some(_) => {
            return Err(src.error(FieldError::new("controller.kind", "expected a string")));
        }
        None => {
            return Err(src.error(FieldError::new(
                "controller",
                format!("missing `kind`: one of {}", registry.one_of()),
            )));
        }
    };
    Ok((kind, Spanned::new(span, table)))
}

/// The scene the file's settings make, each component's checked in turn.
fn compose(
    raw: SceneFile,
    timing: timing::Settings,
    controller: ControllerSpec,
    src: &Source,
    dir: &Path,
    registry: &Registry,
) -> Result<Scene, FieldError> {
    let arm = raw.arm.check()?;
    if let Some(b) = &raw.brake {
        b.check(timing.duration)?;
        if arm.modes[b.joint - 1].is_driven() {
            return Err(FieldError::new(
                "brake.joint",
                format!(
                    "the brake sits on an undriven joint: joint {} is a motor \
                     (`[arm.joint{}] mode`)",
                    b.joint, b.joint
                ),
            ));
        }
    }
    raw.sensors.check(timing.control_period)?;
    let initial = initial_state(&raw.initial)?;
    let steps = timing.duration / timing.control_period;
    raw.plant.check(steps)?;
    let arm_params = ArmParams {
        gravity: raw.plant.gravity,
        ..arm.params
    };
    let name = folder_name(raw.name)?;
    raw.actuator.check(steps)?;
    Ok(Scene {
        name,
        file: src.file.to_string(),
        dir: dir.to_path_buf(),
        timing,
        arm: arm_params,
        gear: arm.gear,
        joints: arm.modes,
        joint2_rotor_inertia: arm.joint2_rotor_inertia,
        plant: raw.plant,
        brake: raw.brake,
        actuator: raw.actuator,
        sensors: raw.sensors,
        initial,
        output: raw.output.check()?,
        controller,
        sweep: None,
        source: src.text.into(),
        registry: registry.clone(),
    })
}

/// `[initial]`: the arm's state at `t = 0` (at rest at zero unless given).
fn initial_state(i: &file::InitialFile) -> Result<ArmState, FieldError> {
    let angle = [-limits::MAX_ANGLE, limits::MAX_ANGLE];
    let rate = [-RUNAWAY_SPEED, RUNAWAY_SPEED];
    Ok(ArmState {
        phi: within("initial.phi", i.phi.unwrap_or_default().0, angle, " rad")?,
        psi: within("initial.psi", i.psi.unwrap_or_default().0, angle, " rad")?,
        phi_dot: within("initial.phi_dot", i.phi_dot.unwrap_or(0.0), rate, " rad/s")?,
        psi_dot: within("initial.psi_dot", i.psi_dot.unwrap_or(0.0), rate, " rad/s")?,
    })
}

/// A scene name's longest, bytes: a file name's on the common file systems.
const MAX_NAME_BYTES: usize = 255;

/// A scene's `name`, which names its output folder `out/<name>`: one plain folder name, not
/// hidden (a leading `.` could name underarm's own `.underarm` marker, `.NAME.lock` or staging
/// folders), without control characters, at most [`MAX_NAME_BYTES`] (so that no plot or message
/// grows with it).
fn folder_name(name: String) -> Result<String, FieldError> {
    let plain = !name.is_empty()
        && !name.starts_with('.')
        && !name.contains(['/', '\\'])
        && !name.chars().any(char::is_control)
        && name.len() <= MAX_NAME_BYTES;
    if plain {
        Ok(name)
    } else {
        Err(FieldError::new(
            "name",
            format!(
                "expected a plain name (it names the output folder out/<name>): not empty, no \
                 leading `.`, no `/`, `\\` or control characters, at most {MAX_NAME_BYTES} \
                 bytes; got {}",
                crate::limits::shown(&format!("{name:?}"))
            ),
        ))
    }
}
