//! Scene files: one experiment per TOML file. Loading resolves defaults (the Arai Table I arm),
//! checks every value, and reports problems with file, line and key.

pub mod angle;
pub mod controller;
mod error;
mod file;
pub mod limits;
mod overrides;
pub mod sweep;

pub use controller::{ControllerSettings, ControllerSpec, Registry};
pub use error::{FieldError, Reason, Refusal, Refused, SceneError, Source};
pub use file::{Engine, Joint2Mode};
pub use overrides::Override;

use crate::brake::{BrakeParams, BrakeSpec};
use crate::experiment::RUNAWAY_SPEED;
use crate::sensors::SensorSpec;
use file::SceneFile;
use limits::within;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use toml::Spanned;
use toml::de::{DeTable, DeValue};
use underarm_control::{ArmParams, ArmState, Friction, Link};

/// The embedded default experiment (`underarm run` with no scene).
pub const DEFAULT_SCENE: &str = include_str!("../../../scenes/default.toml");

/// The actuator's default limit, N m: a 35 W motor's short-time peak (about 0.5 N m) through
/// Arai's 1/50 gear, enough for the planned torque of Fig. 8 and the friction on top of it.
pub const DEFAULT_TORQUE_LIMIT: f64 = 25.0;

/// A checked experiment, every default resolved.
#[derive(Clone, Debug)]
pub struct Scene {
    pub name: String,
    /// Where it came from (for messages and relative paths).
    pub file: String,
    pub dir: PathBuf,
    pub duration: f64,
    pub control_period: f64,
    pub seed: u64,
    pub arm: ArmParams,
    /// `[arm.gear]`: the rotor (inertia `arm.rotor_inertia`) joined to link 1 by a spring.
    pub gear: Option<crate::plant::Gear>,
    pub joint2_mode: Joint2Mode,
    pub brake: Option<BrakeSpec>,
    pub torque_limit: f64,
    /// `[actuator]` delay, torque lag and torque noise (all off by default).
    pub actuator: crate::actuator::Response,
    pub sensors: SensorSpec,
    pub initial: ArmState,
    pub engine: Engine,
    pub substeps: usize,
    pub solver_iterations: usize,
    /// `[output] dir`, as `out/<dir>`.
    pub output_dir: Option<PathBuf>,
    pub plots: bool,
    /// `[output] figure`: the paper figure the run is drawn as, besides the usual plots.
    pub figure: Option<crate::plot::PaperFigure>,
    /// `[output] animation`: `underarm run` also draws `animation.gif`.
    pub animation: bool,
    /// `[output] trace_every`: `trace.csv` keeps every N-th row (`t = 0, N T, 2 N T, ...`).
    pub trace_every: usize,
    pub controller: ControllerSpec,
    /// The `[sweep]` table, read by `underarm sweep`.
    pub sweep: Option<sweep::SweepSpec>,
    /// The `[robustness]` table, read by `underarm robustness`.
    pub robustness: Option<crate::robustness::RobustnessSpec>,
    /// The TOML text the scene was read from (overrides edit it and read it again).
    pub(crate) source: Arc<str>,
    /// The controller kinds it was read with (and is read again with after an override).
    pub(crate) registry: Registry,
}

impl Scene {
    /// Loads a scene file, its controller one of the built-in kinds ([`Registry::builtin`]).
    pub fn load(path: &Path) -> Result<Scene, SceneError> {
        Scene::load_with(path, &Registry::builtin())
    }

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

    /// The embedded default scene ([`DEFAULT_SCENE`]), with the built-in kinds.
    pub fn default_scene() -> Scene {
        Scene::default_scene_with(&Registry::builtin())
    }

    /// The embedded default scene, read with `registry`'s kinds (which its edits may name).
    pub fn default_scene_with(registry: &Registry) -> Scene {
        Scene::parse_with("<default scene>", DEFAULT_SCENE, Path::new("."), registry)
            .expect("the embedded default scene is valid")
    }

    /// Parses and checks a scene's text (`file` names it in messages, `dir` resolves relative
    /// paths inside it), its controller one of the built-in kinds ([`Registry::builtin`]).
    pub fn parse(file: &str, text: &str, dir: &Path) -> Result<Scene, SceneError> {
        Scene::parse_with(file, text, dir, &Registry::builtin())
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
        let robustness = root.get_mut().remove("robustness");
        let raw: SceneFile = serde_path_to_error::deserialize(toml::Deserializer::from(root))
            .map_err(|e| src.serde_error("", e))?;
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
        let (_, control_period) = timing(&raw).map_err(|e| src.error(e))?;
        let ctx = controller::Context {
            dir,
            control_period,
        };
        let controller = registry.parse(&kind, table, &ctx, &src)?;
        let sweep = sweep.map(|t| sweep_table(t, &src)).transpose()?;
        let robustness = robustness.map(|t| robustness_table(t, &src)).transpose()?;
        let mut scene = resolve(raw, controller, registry, &src, dir).map_err(|e| src.error(e))?;
        scene.sweep = sweep;
        if let Some(r) = &robustness {
            r.applies_to(&scene).map_err(|e| src.error(e))?;
        }
        scene.robustness = robustness;
        Ok(scene)
    }

    /// The arm the controller's model is built from (the plant's own, unless a scene says
    /// otherwise).
    pub fn plant_config(&self) -> crate::plant::PlantConfig {
        crate::plant::PlantConfig {
            arm: self.arm,
            holding_torque: self.brake.map_or(0.0, |b| b.params.holding_torque),
            initial: self.initial,
            control_period: self.control_period,
            substeps: self.substeps,
            solver_iterations: self.solver_iterations,
            gear: self.gear,
        }
    }

    pub fn steps(&self) -> usize {
        (self.duration / self.control_period).round() as usize
    }

    /// The controller kinds the scene was read with (and is read again with after an override).
    pub fn registry(&self) -> &Registry {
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

/// Reads and checks `[robustness]`.
fn robustness_table(
    value: Spanned<DeValue<'_>>,
    src: &Source,
) -> Result<crate::robustness::RobustnessSpec, SceneError> {
    let span = value.span();
    let DeValue::Table(table) = value.into_inner() else {
        return Err(src.error(FieldError::new(
            "robustness",
            "expected a table: [robustness] with `runs`, `families` or `levels`",
        )));
    };
    let spec: crate::robustness::RobustnessSpec =
        serde_path_to_error::deserialize(toml::Deserializer::from(Spanned::new(span, table)))
            .map_err(|e| src.serde_error("robustness", e))?;
    spec.check().map_err(|e| {
        src.error(FieldError {
            key: format!("robustness.{}", e.key),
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

fn resolve(
    raw: SceneFile,
    controller: ControllerSpec,
    registry: &Registry,
    src: &Source,
    dir: &Path,
) -> Result<Scene, FieldError> {
    let (duration, control_period) = timing(&raw)?;
    let defaults = ArmParams::arai_table1();
    let link = |name: &str, f: &file::LinkFile, d: &Link| -> Result<Link, FieldError> {
        let key = |k: &str| format!("arm.{name}.{k}");
        let length = positive(&key("length"), f.length.unwrap_or(d.length))?;
        let length = within(&key("length"), length, limits::LENGTH, " m")?;
        Ok(Link {
            length,
            mass: within(
                &key("mass"),
                positive(&key("mass"), f.mass.unwrap_or(d.mass))?,
                limits::MASS,
                " kg",
            )?,
            com: within(
                &key("com"),
                f.com.unwrap_or(d.com),
                [0.0, length],
                " m from the joint (on the link)",
            )?,
            inertia: at_most(
                &key("inertia"),
                f.inertia.unwrap_or(d.inertia),
                limits::MAX_INERTIA,
            )?,
        })
    };
    let j1 = &raw.arm.joint1;
    let j2 = &raw.arm.joint2;
    let joint2 = match j2.mode {
        Joint2Mode::Free => {
            for (k, v) in [("viscous", j2.viscous), ("coulomb", j2.coulomb)] {
                if v.is_some_and(|v| v != 0.0) {
                    return Err(FieldError::new(
                        format!("arm.joint2.{k}"),
                        "a free joint has no friction: set `mode = \"passive\"` to use it",
                    ));
                }
            }
            Friction::default()
        }
        Joint2Mode::Passive => Friction {
            viscous: at_most(
                "arm.joint2.viscous",
                j2.viscous.unwrap_or(0.0),
                limits::MAX_FRICTION,
            )?,
            coulomb: at_most(
                "arm.joint2.coulomb",
                j2.coulomb.unwrap_or(0.0),
                limits::MAX_FRICTION,
            )?,
        },
    };
    let arm = ArmParams {
        link1: link("link1", &raw.arm.link1, &defaults.link1)?,
        link2: link("link2", &raw.arm.link2, &defaults.link2)?,
        rotor_inertia: match (&raw.arm.gear, j1.rotor_inertia) {
            (Some(_), Some(_)) => {
                return Err(FieldError::new(
                    "arm.joint1.rotor_inertia",
                    "with [arm.gear] the rotor inertia is `arm.gear.rotor_inertia`: give it once",
                ));
            }
            (Some(g), None) => at_most(
                "arm.gear.rotor_inertia",
                positive("arm.gear.rotor_inertia", g.rotor_inertia)?,
                limits::MAX_INERTIA,
            )?,
            (None, r) => at_most(
                "arm.joint1.rotor_inertia",
                r.unwrap_or(0.0),
                limits::MAX_INERTIA,
            )?,
        },
        // An ideal drive unless the scene gives friction: Table I's 4.3 N m of Coulomb friction
        // would freeze any drive under it (the Arai scenes write Table I's values).
        joint1: Friction {
            viscous: at_most(
                "arm.joint1.viscous",
                j1.viscous.unwrap_or(0.0),
                limits::MAX_FRICTION,
            )?,
            coulomb: at_most(
                "arm.joint1.coulomb",
                j1.coulomb.unwrap_or(0.0),
                limits::MAX_FRICTION,
            )?,
        },
        joint2,
    };
    let gear = raw
        .arm
        .gear
        .as_ref()
        .map(|g| -> Result<crate::plant::Gear, FieldError> {
            Ok(crate::plant::Gear {
                stiffness: at_most(
                    "arm.gear.stiffness",
                    positive("arm.gear.stiffness", g.stiffness)?,
                    limits::MAX_STIFFNESS,
                )?,
                damping: at_most("arm.gear.damping", g.damping, limits::MAX_FRICTION)?,
            })
        })
        .transpose()?;
    let brake = raw
        .brake
        .map(|b| -> Result<BrakeSpec, FieldError> {
            let lag = |k: &str, v: f64| -> Result<f64, FieldError> {
                let v = non_negative(&format!("brake.{k}"), v)?;
                if v >= duration {
                    return Err(FieldError::new(
                        format!("brake.{k}"),
                        format!("expected a lag shorter than the run ({duration} s), got {v} s"),
                    ));
                }
                Ok(v)
            };
            Ok(BrakeSpec {
                params: BrakeParams {
                    holding_torque: at_most(
                        "brake.holding_torque",
                        positive("brake.holding_torque", b.holding_torque.unwrap_or(12.0))?,
                        limits::MAX_TORQUE,
                    )?,
                    release_lag: lag("release_lag", b.release_lag.unwrap_or(0.015))?,
                    engage_lag: lag("engage_lag", b.engage_lag.unwrap_or(0.035))?,
                },
                initially: b.initially,
            })
        })
        .transpose()?;
    let s = &raw.sensors;
    let phase = |k: &str, v: Option<f64>| -> Result<f64, FieldError> {
        let v = finite(&format!("sensors.{k}"), v.unwrap_or(0.5))?;
        if !(0.0..1.0).contains(&v) {
            return Err(FieldError::new(
                format!("sensors.{k}"),
                format!("expected 0 <= phase < 1, got {v}"),
            ));
        }
        Ok(v)
    };
    let counts = |k: &str, v: Option<u64>, default: u64| -> Result<u64, FieldError> {
        match v.unwrap_or(default) {
            n if n <= limits::MAX_COUNTS => Ok(n),
            n => Err(FieldError::new(
                format!("sensors.{k}"),
                format!(
                    "expected at most {} counts per revolution, got {n}",
                    limits::MAX_COUNTS
                ),
            )),
        }
    };
    let nyquist = 0.5 / control_period;
    let sensors = SensorSpec {
        counts_per_rev: [
            counts("phi_counts_per_rev", s.phi_counts_per_rev, 200_000)?,
            counts("psi_counts_per_rev", s.psi_counts_per_rev, 24_000)?,
        ],
        count_phase: [
            phase("phi_count_phase", s.phi_count_phase)?,
            phase("psi_count_phase", s.psi_count_phase)?,
        ],
        lowpass_hz: within(
            "sensors.lowpass_hz",
            s.lowpass_hz.unwrap_or(0.0),
            [0.0, nyquist],
            " Hz (at most the Nyquist frequency 1 / (2 control_period))",
        )?,
        noise: [
            at_most(
                "sensors.phi_noise",
                s.phi_noise.unwrap_or(0.0),
                limits::MAX_NOISE,
            )?,
            at_most(
                "sensors.psi_noise",
                s.psi_noise.unwrap_or(0.0),
                limits::MAX_NOISE,
            )?,
        ],
        phi_encoder: s.phi_encoder.unwrap_or_default(),
    };
    let i = &raw.initial;
    let angle = [-limits::MAX_ANGLE, limits::MAX_ANGLE];
    let rate = [-RUNAWAY_SPEED, RUNAWAY_SPEED];
    let initial = ArmState {
        phi: within("initial.phi", i.phi.unwrap_or_default().0, angle, " rad")?,
        psi: within("initial.psi", i.psi.unwrap_or_default().0, angle, " rad")?,
        phi_dot: within("initial.phi_dot", i.phi_dot.unwrap_or(0.0), rate, " rad/s")?,
        psi_dot: within("initial.psi_dot", i.psi_dot.unwrap_or(0.0), rate, " rad/s")?,
    };
    let count = |k: &str, v: Option<u64>, default: u64, max: u64| -> Result<usize, FieldError> {
        match v.unwrap_or(default) {
            n if (1..=max).contains(&n) => Ok(n as usize),
            n => Err(FieldError::new(
                format!("plant.{k}"),
                format!("expected 1 to {max}, got {n}"),
            )),
        }
    };
    let substeps = count("substeps", raw.plant.substeps, 1, limits::MAX_SUBSTEPS)?;
    let steps = duration / control_period;
    if steps * substeps as f64 > limits::MAX_PHYSICS_STEPS {
        return Err(FieldError::new(
            "plant.substeps",
            format!(
                "expected at most {:e} physics steps in the run ({steps} control periods times \
                 substeps), got {:e}",
                limits::MAX_PHYSICS_STEPS,
                steps * substeps as f64
            ),
        ));
    }
    Ok(Scene {
        name: folder_name(raw.name)?,
        file: src.file.to_string(),
        dir: dir.to_path_buf(),
        duration,
        control_period,
        seed: raw.seed,
        arm,
        gear,
        joint2_mode: j2.mode,
        brake,
        torque_limit: at_most(
            "actuator.torque_limit",
            positive(
                "actuator.torque_limit",
                raw.actuator.torque_limit.unwrap_or(DEFAULT_TORQUE_LIMIT),
            )?,
            limits::MAX_TORQUE,
        )?,
        actuator: actuator_response(&raw.actuator, duration / control_period)?,
        sensors,
        initial,
        engine: raw.plant.engine,
        substeps,
        solver_iterations: count(
            "solver_iterations",
            raw.plant.solver_iterations,
            4,
            limits::MAX_SOLVER_ITERATIONS,
        )?,
        output_dir: raw.output.dir.map(|d| inside_out(&d)).transpose()?,
        plots: raw.output.plots.unwrap_or(true),
        figure: match raw.output.figure.as_deref() {
            None => None,
            Some(name) => Some(crate::plot::PaperFigure::parse(name).ok_or_else(|| {
                let names: Vec<&str> = crate::plot::PAPER_FIGURES.iter().map(|f| f.0).collect();
                FieldError::new(
                    "output.figure",
                    format!(
                        "unknown figure `{name}`: expected one of {}",
                        names.join(", ")
                    ),
                )
            })?),
        },
        animation: raw.output.animation.unwrap_or(false),
        trace_every: match raw.output.trace_every.unwrap_or(1) {
            0 => {
                return Err(FieldError::new(
                    "output.trace_every",
                    "expected an integer >= 1 (every N-th row is written), got 0",
                ));
            }
            n => usize::try_from(n).unwrap_or(usize::MAX),
        },
        controller,
        sweep: None,
        robustness: None,
        source: src.text.into(),
        registry: registry.clone(),
    })
}

/// `[actuator]`'s delay, torque lag and torque noise; `steps` is the run's length in periods.
fn actuator_response(
    a: &file::ActuatorFile,
    steps: f64,
) -> Result<crate::actuator::Response, FieldError> {
    let delay = a.delay.unwrap_or(0);
    if delay as f64 >= steps {
        return Err(FieldError::new(
            "actuator.delay",
            format!("expected fewer control periods than the run has ({steps}), got {delay}"),
        ));
    }
    Ok(crate::actuator::Response {
        delay: delay as usize,
        torque_lag: non_negative("actuator.torque_lag", a.torque_lag.unwrap_or(0.0))?,
        torque_noise: non_negative("actuator.torque_noise", a.torque_noise.unwrap_or(0.0))?,
    })
}

/// `duration` and `control_period`: positive, a whole number of periods in the run (to
/// [`limits::PERIOD_TOLERANCE`]), and at most [`limits::MAX_STEPS`] of them.
fn timing(raw: &SceneFile) -> Result<(f64, f64), FieldError> {
    let duration = positive("duration", raw.duration)?;
    let control_period = positive("control_period", raw.control_period.unwrap_or(1e-3))?;
    if control_period > duration {
        return Err(FieldError::new(
            "control_period",
            format!("expected at most the duration ({duration} s), got {control_period} s"),
        ));
    }
    let steps = duration / control_period;
    if steps > limits::MAX_STEPS {
        return Err(FieldError::new(
            "duration",
            format!(
                "expected at most {:e} control periods in the run, got {steps:e} \
                 ({duration} s / {control_period} s)",
                limits::MAX_STEPS
            ),
        ));
    }
    if (steps - steps.round()).abs() > limits::PERIOD_TOLERANCE * steps {
        return Err(FieldError::new(
            "control_period",
            format!(
                "expected a period that divides the duration ({duration} s) a whole number of \
                 times, got {control_period} s ({steps} periods)"
            ),
        ));
    }
    Ok((duration, control_period))
}

/// A scene's `name`, which names its output folder `out/<name>`: one plain folder name.
fn folder_name(name: String) -> Result<String, FieldError> {
    let plain =
        !name.is_empty() && name != "." && name != ".." && !name.contains(['/', '\\', '\0']);
    if plain {
        Ok(name)
    } else {
        Err(FieldError::new(
            "name",
            format!(
                "expected a plain name (it names the output folder out/<name>): not empty, \
                 `.` or `..`, no `/` or `\\`; got {name:?}"
            ),
        ))
    }
}

/// `[output] dir`: a relative path inside `out/` (a scene names no folder elsewhere; `--out`
/// does).
fn inside_out(dir: &str) -> Result<PathBuf, FieldError> {
    let path = Path::new(dir);
    let normal = path
        .components()
        .all(|c| matches!(c, std::path::Component::Normal(_)));
    if dir.is_empty() || !normal || dir.contains('\0') {
        return Err(FieldError::new(
            "output.dir",
            format!(
                "expected a folder inside out/ (relative, without `..`; give --out to write \
                 elsewhere), got {dir:?}"
            ),
        ));
    }
    Ok(Path::new("out").join(path))
}

/// Zero to `max`.
pub fn at_most(key: &str, v: f64, max: f64) -> Result<f64, FieldError> {
    within(key, non_negative(key, v)?, [0.0, max], "")
}

pub fn finite(key: &str, v: f64) -> Result<f64, FieldError> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(FieldError::new(
            key,
            format!("expected a finite number, got {v}"),
        ))
    }
}

pub fn positive(key: &str, v: f64) -> Result<f64, FieldError> {
    if finite(key, v)? > 0.0 {
        Ok(v)
    } else {
        Err(FieldError::new(
            key,
            format!("expected a positive number, got {v}"),
        ))
    }
}

pub fn non_negative(key: &str, v: f64) -> Result<f64, FieldError> {
    if finite(key, v)? >= 0.0 {
        Ok(v)
    } else {
        Err(FieldError::new(
            key,
            format!("expected zero or a positive number, got {v}"),
        ))
    }
}
