//! The reference plant: Arai eq. 1-2 (with gravity's `dV/dq`, [`ArmModel::gravity`]) integrated
//! by RK4, with exact Coulomb stick/slip on both joints (stick and breakaway instants located by
//! bisection, velocities zeroed exactly).

use super::{Gear, Plant, PlantConfig, PlantInput, dry_friction};
use nalgebra::{Matrix2, Vector2};
use underarm_control::integrate;
use underarm_control::model::solve2;
use underarm_control::{ArmModel, ArmState, Friction};

/// How each joint moves during a stretch of integration.
#[derive(Clone, Copy, Debug, PartialEq)]
enum JointMode {
    /// Held by dry friction: `q' = q'' = 0`.
    Stuck,
    /// Sliding in this direction (`+1` or `-1`), or `0.0` for a joint without dry friction.
    Sliding(f64),
}

/// Joint torques and dry-friction levels for one control period.
#[derive(Clone, Copy, Debug)]
struct Loads {
    /// Joint 1's motor torque (or the gear's, behind a compliant gear).
    motor: f64,
    /// Joint 2's motor torque (`PlantInput::torque2`).
    motor2: f64,
    /// `PlantInput::disturbance`.
    disturbance: [f64; 2],
    /// Dry friction level at each joint (static = sliding).
    dry: [f64; 2],
    viscous: [f64; 2],
}

/// The arm's equations of motion integrated directly, with the joints' dry friction as events.
pub struct AnalyticPlant {
    model: Dynamics,
    cfg: PlantConfig,
    s: ArmState,
    modes: [JointMode; 2],
    rotor: Option<Rotor>,
}

/// The motor's rotor behind a compliant gear (`PlantConfig::gear`): its own DoF, reflected to
/// the output, carrying the motor torque and joint-1 friction; link 1 feels the gear's spring
/// and damper. Stepped by symmetric splitting: the rotor steps half a physics step
/// (semi-implicit Euler, Coulomb stick/slip) against the links, the links a whole step under the
/// gear torque at the step's midpoint (link 1 extrapolated there), the rotor the other half
/// (each half by RK4 with link 1 moving at its rate).
/// The gear's mode is stiff: scenes with a gear want substeps.
#[derive(Clone, Copy, Debug)]
struct Rotor {
    gear: Gear,
    inertia: f64,
    friction: Friction,
    angle: f64,
    rate: f64,
}

impl Rotor {
    /// The torque the gear passes to link 1 at state `s`, with link 1 `ahead` seconds further
    /// along its rate.
    fn gear_torque(&self, s: &ArmState, ahead: f64) -> f64 {
        self.gear.stiffness * (self.angle - s.phi - ahead * s.phi_dot)
            + self.gear.damping * (self.rate - s.phi_dot)
    }

    /// Advances by `h` with link 1 at `phi + phi' (t + offset)` (`t` from the start of this
    /// stretch): RK4 with the friction's direction held, the rate stopped where it reverses.
    fn advance(&mut self, h: f64, motor: f64, s: &ArmState, offset: f64) {
        let (c, v) = (self.friction.coulomb, self.rate);
        let net0 = motor - self.gear_torque(s, offset);
        if v == 0.0 && net0.abs() <= c {
            return;
        }
        let direction = if v != 0.0 { v.signum() } else { net0.signum() };
        let g = self.gear;
        let acc = |t: f64, angle: f64, rate: f64| {
            let phi = s.phi + s.phi_dot * (t + offset);
            let spring = g.stiffness * (angle - phi) + g.damping * (rate - s.phi_dot);
            (motor - spring - self.friction.viscous * rate - c * direction) / self.inertia
        };
        let [angle, mut next] =
            integrate::rk4(0.0, [self.angle, v], h, |t, y| [y[1], acc(t, y[0], y[1])]);
        self.angle = angle;
        if next * direction < 0.0 {
            next = 0.0;
        }
        self.rate = next;
    }
}

/// The arm's model and what the plant adds to it.
#[derive(Clone, Copy, Debug)]
struct Dynamics {
    arm: ArmModel,
    /// A joint-2 motor's rotor inertia, on `M22` only (`PlantConfig::joint2_rotor_inertia`).
    armature2: f64,
}

impl Dynamics {
    fn mass_matrix(&self, psi: f64) -> Matrix2<f64> {
        let mut m = self.arm.mass_matrix(psi);
        m[(1, 1)] += self.armature2;
        m
    }
}

/// Bisection stops when the event is bracketed to this fraction of a physics step.
const EVENT_TOLERANCE: f64 = 1e-10;
/// A pathological stretch (chattering between modes) is cut after this many events per step.
const MAX_EVENTS_PER_STEP: usize = 16;

impl AnalyticPlant {
    /// A plant built from `cfg`, in its initial state.
    pub fn new(cfg: &PlantConfig) -> Self {
        let mut arm = cfg.arm;
        let rotor = cfg.gear.map(|gear| Rotor {
            gear,
            inertia: arm.rotor_inertia,
            friction: arm.joint1,
            angle: cfg.initial.phi,
            rate: cfg.initial.phi_dot,
        });
        if rotor.is_some() {
            // The rotor and joint-1 friction move to the rotor's DoF.
            arm.rotor_inertia = 0.0;
            arm.joint1 = Friction::default();
        }
        AnalyticPlant {
            model: Dynamics {
                arm: arm.model(),
                armature2: cfg.joint2_rotor_inertia,
            },
            cfg: PlantConfig { arm, ..*cfg },
            s: cfg.initial,
            modes: [JointMode::Sliding(0.0); 2],
            rotor,
        }
    }

    /// The loads for a physics step of length `h` (the gear's torque at its midpoint).
    fn loads(&self, input: &PlantInput, h: f64) -> Loads {
        let arm = &self.cfg.arm;
        Loads {
            motor: self
                .rotor
                .map_or(input.torque, |r| r.gear_torque(&self.s, h / 2.0)),
            motor2: input.torque2,
            disturbance: input.disturbance,
            dry: [0, 1].map(|i| dry_friction(&self.cfg, i, input.brake_engaged)),
            viscous: [arm.joint1.viscous, arm.joint2.viscous],
        }
    }

    /// One physics step of length `h`, through any stick/slip events inside it.
    fn advance(&mut self, h: f64, loads: &Loads) {
        let mut remaining = h;
        for _ in 0..MAX_EVENTS_PER_STEP {
            self.modes = select_modes(&self.model, &self.s, loads);
            let end = rk4(&self.model, &self.s, self.modes, loads, remaining);
            if !has_event(&self.model, &self.s, &end, self.modes, loads) {
                self.s = end;
                return;
            }
            // Bracket the earliest event in (lo, hi] and step just past it.
            let (mut lo, mut hi) = (0.0, 1.0);
            while hi - lo > EVENT_TOLERANCE {
                let mid = 0.5 * (lo + hi);
                let s_mid = rk4(&self.model, &self.s, self.modes, loads, mid * remaining);
                if has_event(&self.model, &self.s, &s_mid, self.modes, loads) {
                    hi = mid;
                } else {
                    lo = mid;
                }
            }
            let start = self.s;
            self.s = rk4(&self.model, &start, self.modes, loads, hi * remaining);
            for i in 0..2 {
                if let JointMode::Sliding(d) = self.modes[i]
                    && d != 0.0
                    && velocity(&self.s, i) * d <= 0.0
                {
                    set_velocity(&mut self.s, i, 0.0);
                }
            }
            remaining *= 1.0 - hi;
        }
        self.s = rk4(&self.model, &self.s, self.modes, loads, remaining);
    }
}

impl Plant for AnalyticPlant {
    fn motor_angle(&self) -> f64 {
        self.rotor.map_or(self.s.phi, |r| r.angle)
    }

    fn state(&self) -> ArmState {
        self.s
    }

    fn step(&mut self, input: &PlantInput) {
        let h = self.cfg.control_period / self.cfg.substeps as f64;
        for _ in 0..self.cfg.substeps {
            if let Some(r) = self.rotor.as_mut() {
                r.advance(h / 2.0, input.torque, &self.s, 0.0);
            }
            let loads = self.loads(input, h);
            self.advance(h, &loads);
            if let Some(r) = self.rotor.as_mut() {
                r.advance(h / 2.0, input.torque, &self.s, -h / 2.0);
            }
        }
    }

    fn set_state(&mut self, state: ArmState) {
        self.s = state;
        self.modes = [JointMode::Sliding(0.0); 2];
        if let Some(r) = self.rotor.as_mut() {
            (r.angle, r.rate) = (state.phi, state.phi_dot);
        }
    }

    fn joint_sliding(&self, i: usize) -> bool {
        self.modes[i] != JointMode::Stuck && velocity(&self.s, i) != 0.0
    }
}

fn velocity(s: &ArmState, i: usize) -> f64 {
    if i == 0 { s.phi_dot } else { s.psi_dot }
}

fn set_velocity(s: &mut ArmState, i: usize, v: f64) {
    if i == 0 {
        s.phi_dot = v;
    } else {
        s.psi_dot = v;
    }
}

/// Accelerations in the given modes, and the friction reaction each stuck joint needs.
fn solve(
    model: &Dynamics,
    s: &ArmState,
    modes: [JointMode; 2],
    loads: &Loads,
) -> (Vector2<f64>, Vector2<f64>) {
    let m = model.mass_matrix(s.psi);
    let v = [s.phi_dot, s.psi_dot];
    let [d1, d2] = loads.disturbance;
    // Joint 2's torque only where there is one, so that an arm without it keeps its last bit.
    let j2 = if loads.motor2 != 0.0 {
        d2 + loads.motor2
    } else {
        d2
    };
    let mut r = Vector2::new(loads.motor + d1, j2) - model.arm.bias(s);
    if model.arm.has_gravity() {
        r -= model.arm.gravity(s.phi, s.psi);
    }
    for i in 0..2 {
        r[i] -= loads.viscous[i] * v[i];
        if let JointMode::Sliding(d) = modes[i] {
            r[i] -= loads.dry[i] * d;
        }
    }
    let stuck = modes.map(|mode| mode == JointMode::Stuck);
    let acc = match stuck {
        [false, false] => solve2(&m, &r),
        [true, false] => Vector2::new(0.0, r.y / m[(1, 1)]),
        [false, true] => Vector2::new(r.x / m[(0, 0)], 0.0),
        [true, true] => Vector2::zeros(),
    };
    // M acc = r + reaction on the stuck joints.
    let reaction =
        (m * acc - r).zip_map(
            &Vector2::new(stuck[0], stuck[1]),
            |f, st| {
                if st { f } else { 0.0 }
            },
        );
    (acc, reaction)
}

/// The consistent modes at a state: moving joints slide their way; a joint at rest with dry
/// friction sticks if the reaction it needs is within its friction level, else it breaks away in
/// the direction it accelerates. The most-stuck consistent combination wins (for a positive
/// definite mass matrix the consistent accelerations are unique).
fn select_modes(model: &Dynamics, s: &ArmState, loads: &Loads) -> [JointMode; 2] {
    let v = [s.phi_dot, s.psi_dot];
    let at_rest = [0, 1].map(|i| v[i] == 0.0 && loads.dry[i] > 0.0);
    let moving = |i: usize| {
        if loads.dry[i] > 0.0 {
            JointMode::Sliding(v[i].signum())
        } else {
            JointMode::Sliding(0.0)
        }
    };
    let options = |i: usize| -> Vec<JointMode> {
        if at_rest[i] {
            vec![
                JointMode::Stuck,
                JointMode::Sliding(1.0),
                JointMode::Sliding(-1.0),
            ]
        } else {
            vec![moving(i)]
        }
    };
    for m0 in options(0) {
        for m1 in options(1) {
            let modes = [m0, m1];
            if consistent(model, s, modes, loads, at_rest) {
                return modes;
            }
        }
    }
    [0, 1].map(|i| {
        if at_rest[i] {
            JointMode::Stuck
        } else {
            moving(i)
        }
    })
}

fn consistent(
    model: &Dynamics,
    s: &ArmState,
    modes: [JointMode; 2],
    loads: &Loads,
    at_rest: [bool; 2],
) -> bool {
    let (acc, reaction) = solve(model, s, modes, loads);
    (0..2).all(|i| match modes[i] {
        JointMode::Stuck => reaction[i].abs() <= loads.dry[i],
        JointMode::Sliding(d) if at_rest[i] => acc[i] * d > 0.0,
        JointMode::Sliding(_) => true,
    })
}

/// Whether the stretch from `start` to `end` crossed a mode boundary: a sliding joint's velocity
/// reached zero, or a stuck joint needs more than its friction level.
fn has_event(
    model: &Dynamics,
    start: &ArmState,
    end: &ArmState,
    modes: [JointMode; 2],
    loads: &Loads,
) -> bool {
    let stuck_breaks = modes.contains(&JointMode::Stuck) && {
        let (_, reaction) = solve(model, end, modes, loads);
        (0..2).any(|i| modes[i] == JointMode::Stuck && reaction[i].abs() > loads.dry[i])
    };
    stuck_breaks
        || (0..2).any(|i| match modes[i] {
            JointMode::Sliding(d) if d != 0.0 => {
                velocity(start, i) * d >= 0.0 && velocity(end, i) * d <= 0.0
            }
            _ => false,
        })
}

fn derivative(model: &Dynamics, s: &ArmState, modes: [JointMode; 2], loads: &Loads) -> [f64; 4] {
    let (acc, _) = solve(model, s, modes, loads);
    [s.phi_dot, s.psi_dot, acc.x, acc.y]
}

fn rk4(model: &Dynamics, s: &ArmState, modes: [JointMode; 2], loads: &Loads, h: f64) -> ArmState {
    integrate::rk4_mean(0.0, (*s).into(), h, |_, x| {
        derivative(model, &(*x).into(), modes, loads)
    })
    .into()
}
