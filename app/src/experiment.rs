//! One experiment, step by step: sensors -> controller -> actuator -> brake -> plant, every
//! control period, with everything recorded.
//!
//! A step splits as MuJoCo's `mj_step1`/`mj_step2` do: [`Experiment::sense`] reads the sensors,
//! [`Experiment::apply`] applies a command for one control period. [`Experiment::step`] does
//! both with the scene's controller in between; a caller may sit there instead. `apply` itself
//! splits at the plant's step (`prepare`, the input to the plant, `conclude`), so that runs on
//! one Rapier world share its step (`crate::lockstep`).

use crate::actuator::Actuator;
use crate::brake::BrakeInitially;
use crate::brake::{Brake, BrakeState};
use crate::plant::RUNAWAY_SPEED;
use crate::plant::analytic::AnalyticPlant;
use crate::plant::rapier::RapierPlant;
use crate::plant::{Plant, PlantInput};
use crate::progress::{Progress, Silent};
use crate::record::{Kept, Recorder, Sample, Trace};
use crate::scene::{Engine, JointMode, Scene, SceneError};
use crate::sensors::PhiEncoder;
use crate::sensors::Sensors;
use std::io;
use std::path::Path;
use underarm_control::{Aim, ArmState, BrakeCommand, Command, Controller, Measurement, Report};

/// Control periods between two reports of [`Experiment::run_with`]'s progress.
pub const PROGRESS_EVERY: usize = 1024;

/// Why an experiment could not be built.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ExperimentError {
    /// The scene's controller refused its plan (file, line and key where the plan is wrong).
    #[error("{0}")]
    Refused(#[source] SceneError),
}

impl ExperimentError {
    /// The reason's machine-readable code (e.g. `torque_limit`, `near_saddle`).
    pub fn code(&self) -> &str {
        let ExperimentError::Refused(e) = self;
        e.code().unwrap_or("refused")
    }
}

/// The run went non-finite or ran away: a NaN or an infinity in the state, a reading or the
/// torque, or a joint rate over `RUNAWAY_SPEED`.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub struct Divergence {
    /// When it diverged (s).
    pub t: f64,
    /// The plant's true state at the divergence.
    pub state: ArmState,
    /// What went non-finite or ran away first.
    pub cause: Cause,
}

/// What went non-finite or ran away first.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Cause {
    /// The plant's state: a NaN, an infinity, or a joint rate over `RUNAWAY_SPEED`.
    State,
    /// A sensor reading (angles and rates as measured).
    Reading(Measurement),
    /// The torque commanded.
    Torque(f64),
}

impl std::fmt::Display for Divergence {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        let s = &self.state;
        match self.cause {
            Cause::State => write!(
                f,
                "the plant diverged at t = {:.4} s (phi = {}, psi = {}, phi' = {}, psi' = {}): \
                 a NaN or a joint rate over {RUNAWAY_SPEED} rad/s",
                self.t, s.phi, s.psi, s.phi_dot, s.psi_dot
            ),
            Cause::Reading(m) => write!(
                f,
                "the run diverged at t = {:.4} s: a sensor read a non-finite value \
                 (phi = {}, psi = {}, phi' = {}, psi' = {})",
                self.t, m.phi, m.psi, m.phi_dot, m.psi_dot
            ),
            Cause::Torque(tau) => write!(
                f,
                "the run diverged at t = {:.4} s: the controller commanded a torque of {tau}",
                self.t
            ),
        }
    }
}

impl Divergence {
    /// A machine-readable name of what diverged: `runaway` (the plant's state), `bad_reading`
    /// or `bad_torque` (non-finite).
    pub(crate) fn code(&self) -> &'static str {
        match self.cause {
            Cause::State => "runaway",
            Cause::Reading(_) => "bad_reading",
            Cause::Torque(_) => "bad_torque",
        }
    }
}

fn finite(m: &Measurement) -> bool {
    [m.phi, m.psi, m.phi_dot, m.psi_dot]
        .iter()
        .all(|x| x.is_finite())
}

/// Why a step failed; the record keeps every step before it.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum StepError {
    /// The run diverged (see [`Divergence`]).
    #[error(transparent)]
    Diverged(#[from] Divergence),
    /// The controller's `record` wrote another number of values than it has `channels`.
    #[error(
        "at step {step} the controller recorded {got} values for its {} channels ({})",
        channels.len(), channels.join(", ")
    )]
    Record {
        /// The step at which the count was wrong.
        step: usize,
        /// How many values the controller recorded.
        got: usize,
        /// The controller's channel names.
        channels: Vec<String>,
    },
}

impl StepError {
    /// A machine-readable name of why the step failed: the divergence's code, or
    /// `record_mismatch`.
    pub(crate) fn code(&self) -> &'static str {
        match self {
            StepError::Diverged(d) => d.code(),
            StepError::Record { .. } => "record_mismatch",
        }
    }
}

/// Where the controller comes from.
enum ControllerSource {
    /// Built from the scene's `[controller]` (rebuilt on reset).
    Scene,
    /// The caller's (kept as it is on reset).
    Given,
}

/// A sensed, not yet applied, control period.
#[derive(Clone, Copy, Debug)]
struct Pending {
    truth: ArmState,
    measured: Measurement,
    /// Whether the controller has answered this measurement (and its values are recorded).
    controller: bool,
}

/// A control period prepared up to the plant's step ([`Experiment::prepare`]).
pub(crate) struct Prepared {
    pending: Pending,
    /// The command, the brake override applied.
    cmd: Command,
    phase: &'static str,
    /// What acts on the plant over the period.
    input: PlantInput,
}

/// A scene running one control period at a time.
pub struct Experiment {
    scene: Scene,
    plant: Box<dyn Plant>,
    /// Whether the plant is the scene's (rebuilt on reset) or the caller's (set to the state).
    scene_plant: bool,
    sensors: Sensors,
    actuator: Actuator,
    brake: Option<Brake>,
    controller: Box<dyn Controller>,
    source: ControllerSource,
    recorder: Recorder,
    /// The controller's values for the step being taken (checked against its channels).
    values: Vec<f64>,
    steps: usize,
    first_slip: Option<f64>,
    aim: Option<Aim>,
    /// Since when the arm has stayed at the aim (within its band, the brake holding, if any).
    at_aim_since: Option<f64>,
    pending: Option<Pending>,
    /// A brake command that replaces the controller's (the viewer's brake toggle).
    brake_override: Option<BrakeCommand>,
    /// Joint torques from outside the arm, N m (the viewer's mouse pull), held until changed.
    disturbance: [f64; 2],
}

/// Builds an [`Experiment`]: the scene's controller and plant unless others are given.
pub struct ExperimentBuilder {
    scene: Scene,
    controller: Option<Box<dyn Controller>>,
    plant: Option<Box<dyn Plant>>,
}

impl ExperimentBuilder {
    /// Runs this controller instead of the scene's `[controller]`.
    pub fn controller(mut self, controller: Box<dyn Controller>) -> Self {
        self.controller = Some(controller);
        self
    }

    /// Moves this plant instead of the scene's `[plant]` engine. It should start in the scene's
    /// `[initial]` state.
    pub(crate) fn plant(mut self, plant: Box<dyn Plant>) -> Self {
        self.plant = Some(plant);
        self
    }

    /// The experiment: the plant, the controller (the one given, or the scene's) and the recorder.
    pub fn build(self) -> Result<Experiment, ExperimentError> {
        let (controller, source) = match self.controller {
            Some(c) => (c, ControllerSource::Given),
            None => (scene_controller(&self.scene)?, ControllerSource::Scene),
        };
        Ok(assemble(self.scene, controller, source, self.plant))
    }
}

fn assemble(
    scene: Scene,
    controller: Box<dyn Controller>,
    source: ControllerSource,
    plant: Option<Box<dyn Plant>>,
) -> Experiment {
    {
        let controller_aim = controller.aim();
        let scene_plant = plant.is_none();
        let plant = plant.unwrap_or_else(|| scene_plant_of(&scene));
        let steps = scene.steps();
        let recorder = Recorder::new(
            scene.timing.control_period,
            controller.channels(),
            plant.state(),
            steps,
        );
        Experiment {
            sensors: Sensors::new(
                scene.sensors,
                scene.timing.control_period,
                scene.timing.seed,
            ),
            actuator: scene_actuator(&scene),
            brake: scene_brake(&scene),
            scene,
            plant,
            scene_plant,
            controller,
            source,
            recorder,
            values: Vec::new(),
            steps,
            first_slip: None,
            aim: controller_aim,
            at_aim_since: None,
            pending: None,
            brake_override: None,
            disturbance: [0.0; 2],
        }
    }
}

fn holding_at_start(scene: &Scene) -> bool {
    scene
        .brake
        .is_some_and(|b| b.initially == BrakeInitially::Holding)
}

/// The actuator, its commands before the first arrives none (no torque, the brake as it
/// starts).
fn scene_actuator(scene: &Scene) -> Actuator {
    let before = Command {
        torque: 0.0,
        torque2: 0.0,
        brake: if holding_at_start(scene) {
            BrakeCommand::Engage
        } else {
            BrakeCommand::Release
        },
    };
    Actuator::new(
        scene.actuator.torque_limit,
        scene.actuator.response,
        scene.timing.control_period,
        scene.timing.seed,
        before,
        scene.joints.map(JointMode::is_driven),
    )
}

fn scene_controller(scene: &Scene) -> Result<Box<dyn Controller>, ExperimentError> {
    scene
        .controller
        .build(scene)
        .map_err(|r| ExperimentError::Refused(scene.refusal(r)))
}

fn scene_plant_of(scene: &Scene) -> Box<dyn Plant> {
    let cfg = scene.plant_config();
    match scene.plant.engine {
        Engine::Rapier => Box::new(RapierPlant::new(&cfg)),
        Engine::Analytic => Box::new(AnalyticPlant::new(&cfg)),
    }
}

fn scene_brake(scene: &Scene) -> Option<Brake> {
    let holding = holding_at_start(scene);
    scene.brake.map(|b| Brake::new(b.params, holding))
}

impl Experiment {
    /// The scene's controller on the scene's plant; the controller may refuse its plan.
    pub fn new(scene: &Scene) -> Result<Experiment, ExperimentError> {
        Experiment::builder(scene).build()
    }

    /// The scene's plant, sensors, actuator and brake driven by `controller`, which may have
    /// been built for another scene (a controller whose model is not the plant).
    pub(crate) fn with_controller(scene: &Scene, controller: Box<dyn Controller>) -> Experiment {
        assemble(scene.clone(), controller, ControllerSource::Given, None)
    }

    /// An experiment on `scene` whose controller or plant may be the caller's.
    pub fn builder(scene: &Scene) -> ExperimentBuilder {
        ExperimentBuilder {
            scene: scene.clone(),
            controller: None,
            plant: None,
        }
    }

    /// The scene the experiment runs.
    pub fn scene(&self) -> &Scene {
        &self.scene
    }

    /// Control periods taken so far.
    pub fn steps_taken(&self) -> usize {
        self.recorder.len()
    }

    /// Simulated time, s: the start of the next control period.
    pub fn t(&self) -> f64 {
        self.recorder.len() as f64 * self.scene.timing.control_period
    }

    /// Whether the scene's duration has been run (stepping on is allowed).
    pub fn is_done(&self) -> bool {
        self.recorder.len() >= self.steps
    }

    /// The trace so far; on a run streamed for plots ([`Experiment::stream_trace`]), the copy
    /// kept of it.
    pub fn trace(&self) -> &Trace {
        self.recorder.trace()
    }

    /// From the first step on, writes `trace.csv` to `path` (a new file) as the run goes,
    /// every `every`-th row (`[output] trace_every`), through a bounded buffer; memory keeps
    /// what `kept` says, and of the true states those the controller
    /// [reads](Controller::reads_truth). The streamed file has no disturbance columns
    /// (`Experiment::perturb` is for runs kept whole). A [`reset`](Experiment::reset) ends it.
    pub fn stream_trace(&mut self, path: &Path, every: usize, kept: Kept) -> io::Result<()> {
        let reads = self.controller.reads_truth();
        self.recorder.stream(path, every, kept, reads)
    }

    /// The plant's true state now.
    pub fn state(&self) -> ArmState {
        self.plant.state()
    }

    /// Puts the plant in `state` (the spring of a compliant gear relaxed); the run goes on from
    /// there. A measurement already sensed for this period keeps what it read.
    pub fn set_state(&mut self, state: ArmState) {
        self.plant.set_state(state);
        self.recorder.set_current(state);
        if let Some(p) = self.pending.as_mut() {
            p.truth = state;
        }
    }

    /// Starts again at time 0 from `initial` (default: the scene's `[initial]`), with an empty
    /// record and fresh sensors and brake. The scene's controller is rebuilt for the new start
    /// (and may refuse it); a caller's controller is kept as it is.
    pub fn reset(&mut self, initial: Option<ArmState>) -> Result<(), ExperimentError> {
        if let Some(s) = initial {
            self.scene.initial = s;
        }
        if let ControllerSource::Scene = self.source {
            self.controller = scene_controller(&self.scene)?;
            self.aim = self.controller.aim();
        }
        if self.scene_plant {
            self.plant = scene_plant_of(&self.scene);
        } else {
            self.plant.set_state(self.scene.initial);
        }
        let s = &self.scene;
        self.sensors = Sensors::new(s.sensors, s.timing.control_period, s.timing.seed);
        self.actuator = scene_actuator(s);
        self.brake = scene_brake(s);
        self.recorder = Recorder::new(
            s.timing.control_period,
            self.controller.channels(),
            self.plant.state(),
            self.steps,
        );
        self.first_slip = None;
        self.at_aim_since = None;
        self.pending = None;
        self.disturbance = [0.0; 2];
        Ok(())
    }

    /// From the next step on, `Some` command replaces the controller's brake command; `None`
    /// gives it back.
    pub(crate) fn override_brake(&mut self, command: Option<BrakeCommand>) {
        self.brake_override = command;
    }

    /// From the next step on, torques from outside the arm on joints 1 and 2 (N m, generalized
    /// forces: a pull on a link through the link's Jacobian), held until changed; `[0.0; 2]`
    /// ends the pull. They act on the plant beside the motor's torque, past the actuator's
    /// limit, and the trace records them (`trace.csv`'s `disturbance1`, `disturbance2`).
    pub(crate) fn perturb(&mut self, disturbance: [f64; 2]) {
        self.disturbance = disturbance;
    }

    /// The first half of a step: what the sensors read at the start of this control period
    /// (the same measurement until it is applied).
    pub fn sense(&mut self) -> Measurement {
        if let Some(p) = self.pending {
            return p.measured;
        }
        let k = self.recorder.len();
        let truth = self.plant.state();
        let mut read = truth;
        if self.scene.sensors.phi_encoder == PhiEncoder::Motor {
            read.phi = self.plant.motor_angle();
        }
        let measured = self.sensors.measure(k, &read);
        self.pending = Some(Pending {
            truth,
            measured,
            controller: false,
        });
        measured
    }

    /// The experiment's controller's command for the sensed measurement (sensing first if
    /// needed); its recorded values go with this step. A non-finite reading never reaches the
    /// controller: the command is then a NaN torque, and [`Experiment::apply`] stops the run.
    pub(crate) fn command(&mut self) -> Command {
        let m = self.sense();
        if !finite(&m) {
            return Command {
                torque: f64::NAN,
                torque2: 0.0,
                brake: BrakeCommand::Release,
            };
        }
        let cmd = self.controller.step(&m);
        if let Some(p) = self.pending.as_mut() {
            p.controller = true;
        }
        cmd
    }

    /// The second half of a step: `cmd` (torque and brake) held for one control period, and
    /// the period recorded. Senses first if [`Experiment::sense`] was not called. A step whose
    /// command did not come from `Experiment::command` records NaN for the controller's
    /// channels and the phase `external`. A non-finite reading, or torque on a driven joint, is a
    /// divergence, and the plant is not stepped.
    pub fn apply(&mut self, cmd: Command) -> Result<(), StepError> {
        let period = self.prepare(cmd)?;
        self.input_to_plant(&period);
        self.conclude(period)
    }

    /// [`Experiment::apply`] up to the plant's step: the command through the actuator and the
    /// brake, checked, and the controller's values taken.
    pub(crate) fn prepare(&mut self, cmd: Command) -> Result<Prepared, StepError> {
        self.sense();
        let Some(pending) = self.pending.take() else {
            unreachable!("sense() leaves a pending measurement");
        };
        let stop = |cause| Divergence {
            t: pending.measured.t,
            state: pending.truth,
            cause,
        };
        if !finite(&pending.measured) {
            return Err(stop(Cause::Reading(pending.measured)).into());
        }
        if self.scene.joints[0].is_driven() && !cmd.torque.is_finite() {
            return Err(stop(Cause::Torque(cmd.torque)).into());
        }
        if self.scene.joints[1].is_driven() && !cmd.torque2.is_finite() {
            return Err(stop(Cause::Torque(cmd.torque2)).into());
        }
        let k = self.recorder.len();
        let channels = self.recorder.trace().channels.len();
        self.values.clear();
        let phase = if pending.controller {
            self.controller.record(&mut self.values);
            if self.values.len() != channels {
                return Err(StepError::Record {
                    step: k,
                    got: self.values.len(),
                    channels: self.recorder.trace().channels.clone(),
                });
            }
            self.controller.phase()
        } else {
            self.values.resize(channels, f64::NAN);
            "external"
        };
        let mut cmd = cmd;
        if let Some(brake) = self.brake_override {
            cmd.brake = brake;
        }
        let applied = self.actuator.apply(cmd);
        let dt = self.scene.timing.control_period;
        let brake_engaged = self
            .brake
            .as_mut()
            .is_some_and(|b| b.update(applied.brake, dt));
        Ok(Prepared {
            pending,
            cmd,
            phase,
            input: PlantInput {
                torque: applied.torque,
                torque2: applied.torque2,
                brake_engaged,
                disturbance: self.disturbance,
            },
        })
    }

    /// Steps the plant with the prepared period's input (on a batch's arm, puts the input on
    /// it for the batch's step).
    pub(crate) fn input_to_plant(&mut self, period: &Prepared) {
        self.plant.step(&period.input);
    }

    /// [`Experiment::apply`] after the plant's step: the period recorded and the new state
    /// checked.
    pub(crate) fn conclude(&mut self, period: Prepared) -> Result<(), StepError> {
        let Prepared {
            pending,
            cmd,
            phase,
            input,
        } = period;
        let t = pending.measured.t;
        let tau = input.torque;
        let dt = self.scene.timing.control_period;
        let next = self.plant.state();
        let brake = self.brake.as_ref().map_or(BrakeState::Released, |b| {
            let joint = self.scene.brake.map_or(1, |s| s.joint - 1);
            b.state(self.plant.joint_sliding(joint))
        });
        if brake == BrakeState::Slipping && self.first_slip.is_none() {
            self.first_slip = Some(t);
        }
        if let Some(aim) = self.aim {
            let there =
                aim.holds(&pending.truth) && (self.brake.is_none() || brake == BrakeState::Holding);
            self.at_aim_since = if there {
                self.at_aim_since.or(Some(t))
            } else {
                None
            };
        }
        let sample = Sample {
            truth: pending.truth,
            measured: pending.measured,
            tau_cmd: cmd.torque,
            tau,
            tau2: input.torque2,
            brake_cmd: if self.brake.is_some() {
                cmd.brake
            } else {
                BrakeCommand::Release
            },
            brake,
            phase,
        };
        self.recorder
            .push(sample, &self.values, self.disturbance, next);
        let finite = [next.phi, next.psi, next.phi_dot, next.psi_dot]
            .iter()
            .all(|x| x.is_finite());
        if !finite || next.phi_dot.abs().max(next.psi_dot.abs()) > RUNAWAY_SPEED {
            return Err(Divergence {
                t: t + dt,
                state: next,
                cause: Cause::State,
            }
            .into());
        }
        Ok(())
    }

    /// One control period with the experiment's controller: sense, command, apply.
    pub fn step(&mut self) -> Result<(), StepError> {
        let cmd = self.command();
        self.apply(cmd)
    }

    /// Runs to the end (or to a failed step, keeping what was recorded).
    pub fn run(self) -> RunResult {
        self.run_with(&Silent)
    }

    /// As [`Experiment::run`], telling `progress` of every [`PROGRESS_EVERY`] control periods.
    pub fn run_with(mut self, progress: &dyn Progress) -> RunResult {
        let start = std::time::Instant::now();
        let mut stopped = None;
        progress.start(self.steps.saturating_sub(self.recorder.len()) as u64);
        while !self.is_done() {
            if let Err(e) = self.step() {
                stopped = Some(e);
                break;
            }
            if self.recorder.len().is_multiple_of(PROGRESS_EVERY) {
                progress.advance(PROGRESS_EVERY as u64);
            }
        }
        progress.finish();
        let wall_time = start.elapsed().as_secs_f64();
        self.finish(wall_time, stopped)
    }

    /// The run's results so far; `stopped` says why it ended early, if it did.
    pub fn finish(mut self, wall_time: f64, stopped: Option<StepError>) -> RunResult {
        let report = self
            .controller
            .report(self.recorder.truth(), self.scene.timing.control_period);
        let final_state = self.recorder.current();
        let (first_slip, aim, arrival) = (self.first_slip, self.aim, self.at_aim_since);
        RunResult {
            peak_torque: self.recorder.peak_torque(),
            steps: self.recorder.len(),
            streamed: self.recorder.finish_stream(),
            final_state,
            scene: self.scene,
            trace: self.recorder.into_trace(),
            report,
            first_slip,
            aim,
            arrival,
            wall_time,
            stopped,
        }
    }

    /// The results so far of an experiment that may run on (the trace copied; a streamed one
    /// is not finished).
    pub fn results_so_far(&self, wall_time: f64, stopped: Option<StepError>) -> RunResult {
        RunResult {
            peak_torque: self.recorder.peak_torque(),
            steps: self.recorder.len(),
            streamed: None,
            final_state: self.recorder.current(),
            scene: self.scene.clone(),
            trace: self.recorder.trace().clone(),
            report: self
                .controller
                .report(self.recorder.truth(), self.scene.timing.control_period),
            first_slip: self.first_slip,
            aim: self.aim,
            arrival: self.at_aim_since,
            wall_time,
            stopped,
        }
    }
}

/// What a run produced.
pub struct RunResult {
    /// The scene that was run.
    pub scene: Scene,
    /// The samples, or on a run streamed for plots the copy kept of them.
    pub trace: Trace,
    /// Control periods run.
    pub steps: usize,
    /// Whether the streamed trace ([`Experiment::stream_trace`]) was written whole; `None` when
    /// it was not streamed.
    pub streamed: Option<io::Result<()>>,
    /// The plant's true state at the end of the run.
    pub final_state: ArmState,
    /// The controller's own results.
    pub report: Report,
    /// The largest applied torque's magnitude over the samples (N m); `peak_torque`.
    pub peak_torque: f64,
    /// When the brake first slipped, if it did.
    pub first_slip: Option<f64>,
    /// What the controller aimed at, if anything.
    pub aim: Option<Aim>,
    /// The first period's start from which, to the end of the run, the true state stayed within
    /// the aim's band with the brake (if any) holding; `None` if it never did.
    pub arrival: Option<f64>,
    /// Seconds of wall time the run took (the only wall-clock value in any output).
    pub wall_time: f64,
    /// Why the run ended before its duration, if it did.
    pub stopped: Option<StepError>,
}

impl RunResult {
    /// The divergence that ended the run, if one did.
    pub fn divergence(&self) -> Option<&Divergence> {
        match &self.stopped {
            Some(StepError::Diverged(d)) => Some(d),
            _ => None,
        }
    }
}
