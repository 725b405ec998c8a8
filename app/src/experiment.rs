//! One experiment, step by step: sensors -> controller -> actuator -> brake -> plant, every
//! control period, with everything recorded.

use crate::actuator::Actuator;
use crate::brake::{Brake, BrakeState};
use crate::plant::analytic::AnalyticPlant;
use crate::plant::rapier::RapierPlant;
use crate::plant::{Plant, PlantInput};
use crate::record::{Sample, Trace};
use crate::scene::{BrakeInitially, Engine, PhiEncoder, Scene};
use crate::sensors::Sensors;
use underarm_control::{Aim, ArmState, BrakeCommand, Controller, Measurement, Report};

/// Joint rates beyond this, rad/s, mean the plant has run away.
pub const RUNAWAY_SPEED: f64 = 1e4;

/// Samples reserved up front (a longer run grows its trace as it goes, so that building an
/// experiment, as `check` does, never claims a long run's memory).
const PREALLOCATED: usize = 1 << 16;

pub struct Experiment {
    pub scene: Scene,
    plant: Box<dyn Plant>,
    sensors: Sensors,
    actuator: Actuator,
    brake: Option<Brake>,
    controller: Box<dyn Controller>,
    trace: Trace,
    /// True state at every control-period boundary (one more than the samples).
    truth: Vec<ArmState>,
    steps: usize,
    first_slip: Option<f64>,
    aim: Option<Aim>,
    /// Since when the arm has stayed at the aim (within its band, the brake holding, if any).
    at_aim_since: Option<f64>,
    /// A brake command that replaces the controller's (the viewer's brake toggle).
    brake_override: Option<BrakeCommand>,
}

/// Why a run stopped early.
#[derive(Clone, Debug, PartialEq)]
pub struct Divergence {
    pub t: f64,
    pub state: ArmState,
    pub cause: Cause,
}

/// What went non-finite or ran away first.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Cause {
    /// The plant's state: a NaN, an infinity, or a joint rate over [`RUNAWAY_SPEED`].
    State,
    /// A sensor reading (angles and rates as measured).
    Reading(Measurement),
    /// The controller's torque command.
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

impl Experiment {
    /// Builds the plant and the controller; a controller may refuse its plan.
    pub fn new(scene: &Scene) -> Result<Experiment, String> {
        let controller = scene.controller.build(scene)?;
        let aim = controller.aim();
        let cfg = scene.plant_config();
        let plant: Box<dyn Plant> = match scene.engine {
            Engine::Rapier => Box::new(RapierPlant::new(&cfg)),
            Engine::Analytic => Box::new(AnalyticPlant::new(&cfg)),
        };
        let brake = scene
            .brake
            .map(|b| Brake::new(b.params, b.initially == BrakeInitially::Holding));
        let steps = scene.steps();
        let trace = Trace {
            control_period: scene.control_period,
            channels: controller.channels(),
            samples: Vec::with_capacity(steps.min(PREALLOCATED)),
            values: Vec::new(),
        };
        let mut truth = Vec::with_capacity(steps.min(PREALLOCATED) + 1);
        truth.push(plant.state());
        Ok(Experiment {
            sensors: Sensors::new(scene.sensors, scene.control_period, scene.seed),
            actuator: Actuator {
                torque_limit: scene.torque_limit,
            },
            scene: scene.clone(),
            plant,
            brake,
            controller,
            trace,
            truth,
            steps,
            first_slip: None,
            aim,
            at_aim_since: None,
            brake_override: None,
        })
    }

    pub fn is_done(&self) -> bool {
        self.trace.samples.len() >= self.steps
    }

    pub fn trace(&self) -> &Trace {
        &self.trace
    }

    pub fn state(&self) -> ArmState {
        self.plant.state()
    }

    /// From the next step on, `Some` command replaces the controller's brake command; `None`
    /// gives it back.
    pub fn override_brake(&mut self, command: Option<BrakeCommand>) {
        self.brake_override = command;
    }

    /// One control period.
    pub fn step(&mut self) -> Result<(), Divergence> {
        let k = self.trace.samples.len();
        let t = k as f64 * self.scene.control_period;
        let truth = self.plant.state();
        let mut read = truth;
        if self.scene.sensors.phi_encoder == PhiEncoder::Motor {
            read.phi = self.plant.motor_angle();
        }
        let measured = self.sensors.measure(t, &read);
        let stop = |cause| Divergence {
            t,
            state: truth,
            cause,
        };
        let readings = [
            measured.phi,
            measured.psi,
            measured.phi_dot,
            measured.psi_dot,
        ];
        if !readings.iter().all(|x| x.is_finite()) {
            return Err(stop(Cause::Reading(measured)));
        }
        let mut cmd = self.controller.step(&measured);
        if !cmd.torque.is_finite() {
            return Err(stop(Cause::Torque(cmd.torque)));
        }
        if let Some(brake) = self.brake_override {
            cmd.brake = brake;
        }
        let tau = self.actuator.apply(cmd.torque);
        let dt = self.scene.control_period;
        let brake_engaged = self.brake.as_mut().is_some_and(|b| b.update(cmd.brake, dt));
        self.plant.step(&PlantInput {
            torque: tau,
            brake_engaged,
        });
        let next = self.plant.state();
        let brake = self.brake.as_ref().map_or(BrakeState::Released, |b| {
            b.state(self.plant.joint2_sliding())
        });
        if brake == BrakeState::Slipping && self.first_slip.is_none() {
            self.first_slip = Some(t);
        }
        if let Some(aim) = self.aim {
            let there = aim.holds(&truth) && (self.brake.is_none() || brake == BrakeState::Holding);
            self.at_aim_since = if there {
                self.at_aim_since.or(Some(t))
            } else {
                None
            };
        }
        self.controller.record(&mut self.trace.values);
        self.trace.samples.push(Sample {
            truth,
            measured,
            tau_cmd: cmd.torque,
            tau,
            brake_cmd: if self.brake.is_some() {
                cmd.brake
            } else {
                BrakeCommand::Release
            },
            brake,
            phase: self.controller.phase(),
        });
        self.truth.push(next);
        let finite = [next.phi, next.psi, next.phi_dot, next.psi_dot]
            .iter()
            .all(|x| x.is_finite());
        if !finite || next.phi_dot.abs().max(next.psi_dot.abs()) > RUNAWAY_SPEED {
            return Err(Divergence {
                t: t + dt,
                state: next,
                cause: Cause::State,
            });
        }
        Ok(())
    }

    /// Runs to the end (or to a divergence, keeping what was recorded).
    pub fn run(mut self) -> RunResult {
        let start = std::time::Instant::now();
        let mut divergence = None;
        while !self.is_done() {
            if let Err(d) = self.step() {
                divergence = Some(d);
                break;
            }
        }
        let wall_time = start.elapsed().as_secs_f64();
        self.finish(wall_time, divergence)
    }

    /// The run's results so far.
    pub fn finish(self, wall_time: f64, divergence: Option<Divergence>) -> RunResult {
        let report = self
            .controller
            .report(&self.truth, self.scene.control_period);
        let peak_torque = self
            .trace
            .samples
            .iter()
            .map(|s| s.tau.abs())
            .fold(0.0, f64::max);
        RunResult {
            final_state: *self.truth.last().expect("truth holds the initial state"),
            scene: self.scene,
            trace: self.trace,
            report,
            peak_torque,
            first_slip: self.first_slip,
            aim: self.aim,
            arrival: self.at_aim_since,
            wall_time,
            divergence,
        }
    }
}

/// What a run produced.
pub struct RunResult {
    pub scene: Scene,
    pub trace: Trace,
    pub final_state: ArmState,
    /// The controller's own results.
    pub report: Report,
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
    pub divergence: Option<Divergence>,
}
