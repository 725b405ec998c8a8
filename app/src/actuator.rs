//! The actuators: the controller's command, delayed by whole control periods, each motor's
//! torque clipped at the amplifier's limit, lagged by the torque response, with torque noise on
//! top; an undriven joint gets none. Delay, lag and noise are the `[actuator]` keys `delay`,
//! `torque_lag` and `torque_noise`, all off by default (an ideal torque source behind the
//! limit), the same for each motor.

use crate::limits::{self, FieldError, at_most, non_negative, positive};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};
use std::collections::VecDeque;
use underarm_control::Command;

/// The `[actuator]` table: the amplifier's limit and how the torque departs from the command.
#[derive(serde::Deserialize, Clone, Copy, Debug, PartialEq)]
#[serde(from = "Table")]
pub struct Settings {
    /// `torque_limit`, N m, each motor's; default: 25.0, a 35 W motor's short-time peak (about 0.5 N m)
    /// through Arai's 1/50 gear, enough for the planned torque of Fig. 8 and the friction on top
    /// of it.
    pub torque_limit: f64,
    /// Delay, torque lag and torque noise; default: all off.
    pub response: Response,
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            torque_limit: 25.0,
            response: Response::default(),
        }
    }
}

impl Settings {
    /// Checks the values for a run of `steps` control periods.
    pub(crate) fn check(&self, steps: f64) -> Result<(), FieldError> {
        at_most(
            "actuator.torque_limit",
            positive("actuator.torque_limit", self.torque_limit)?,
            limits::MAX_TORQUE,
        )?;
        let r = &self.response;
        if r.delay as f64 >= steps {
            return Err(FieldError::new(
                "actuator.delay",
                format!(
                    "expected fewer control periods than the run has ({steps}), got {}",
                    r.delay
                ),
            ));
        }
        non_negative("actuator.torque_lag", r.torque_lag)?;
        non_negative("actuator.torque_noise", r.torque_noise)?;
        Ok(())
    }
}

/// `[actuator]` as written: every key optional.
#[derive(serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct Table {
    torque_limit: Option<f64>,
    delay: Option<u64>,
    torque_lag: Option<f64>,
    torque_noise: Option<f64>,
}

impl From<Table> for Settings {
    fn from(t: Table) -> Self {
        let d = Settings::default();
        Settings {
            torque_limit: t.torque_limit.unwrap_or(d.torque_limit),
            response: Response {
                delay: t.delay.map_or(d.response.delay, |n| {
                    usize::try_from(n).unwrap_or(usize::MAX)
                }),
                torque_lag: t.torque_lag.unwrap_or(d.response.torque_lag),
                torque_noise: t.torque_noise.unwrap_or(d.response.torque_noise),
            },
        }
    }
}

/// How the actuator departs from an ideal torque source; every field 0 (off) by default.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Response {
    /// `delay`: control periods from the controller's command (torque and brake) to its
    /// application; until the first command arrives the initial one holds (no torque, the brake
    /// as it starts).
    pub delay: usize,
    /// `torque_lag`: time constant of the first-order response of the applied torque to the
    /// clipped command, s.
    pub torque_lag: f64,
    /// `torque_noise`: standard deviation of a Gaussian torque added each control period, N m
    /// (seeded by the scene's `seed`).
    pub torque_noise: f64,
}

pub(crate) struct Actuator {
    torque_limit: f64,
    response: Response,
    period: f64,
    /// Which joints have a motor (`[arm.jointN] mode = "motor"`).
    driven: [bool; 2],
    /// Each motor's lagged torque at the start of the period, N m.
    lagged: [f64; 2],
    /// Commands on their way, oldest first (`delay` of them).
    pending: VecDeque<Command>,
    rng: ChaCha8Rng,
}

impl Actuator {
    /// The actuators of the `driven` joints, whose commands before the first one arrives are
    /// `initial`.
    pub(crate) fn new(
        torque_limit: f64,
        response: Response,
        period: f64,
        seed: u64,
        initial: Command,
        driven: [bool; 2],
    ) -> Self {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        // stream 0 is the sensors', 1 a sweep's draws
        rng.set_stream(2);
        Actuator {
            torque_limit,
            response,
            period,
            driven,
            lagged: [0.0; 2],
            pending: std::iter::repeat_n(initial, response.delay).collect(),
            rng,
        }
    }

    /// The command applied over this control period, given the controller's: each motor's
    /// torque shaped, 0 on an undriven joint.
    pub(crate) fn apply(&mut self, command: Command) -> Command {
        let mut c = if self.response.delay > 0 {
            self.pending.push_back(command);
            self.pending.pop_front().unwrap_or(command)
        } else {
            command
        };
        c.torque = self.motor(0, c.torque);
        c.torque2 = self.motor(1, c.torque2);
        c
    }

    /// What joint `i`'s motor applies for the commanded `torque`.
    fn motor(&mut self, i: usize, torque: f64) -> f64 {
        if !self.driven[i] {
            return 0.0;
        }
        let u = torque.clamp(-self.torque_limit, self.torque_limit);
        let mut applied = if self.response.torque_lag > 0.0 {
            // The exact response of `tau' = (u - tau) / torque_lag` to `u` held over the
            // period: the plant gets its mean, which carries the same impulse.
            let r = self.period / self.response.torque_lag;
            let decay = (-r).exp();
            let lagged = &mut self.lagged[i];
            let mean = u + (*lagged - u) * (1.0 - decay) / r;
            *lagged = u + (*lagged - u) * decay;
            mean
        } else {
            u
        };
        if self.response.torque_noise > 0.0 {
            let noise = Normal::new(0.0, self.response.torque_noise)
                .expect("the noise's std is checked finite");
            applied += noise.sample(&mut self.rng);
        }
        applied
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use underarm_control::BrakeCommand;

    /// The papers' arm: a motor at joint 1 only.
    const JOINT1: [bool; 2] = [true, false];

    fn torque(t: f64) -> Command {
        Command {
            torque: t,
            torque2: 0.0,
            brake: BrakeCommand::Release,
        }
    }

    #[test]
    fn an_ideal_actuator_only_clips() {
        let mut a = Actuator::new(
            2.0,
            Response::default(),
            1e-3,
            0,
            Command::default(),
            JOINT1,
        );
        assert_eq!(a.apply(torque(3.0)).torque, 2.0);
        assert_eq!(a.apply(torque(-1.5)).torque, -1.5);
    }

    #[test]
    fn each_motor_is_clipped_and_lagged_on_its_own_and_an_undriven_joint_gets_none() {
        let both = |t1, t2| Command {
            torque: t1,
            torque2: t2,
            brake: BrakeCommand::Release,
        };
        let mut a = Actuator::new(
            2.0,
            Response::default(),
            1e-3,
            0,
            Command::default(),
            [false, true],
        );
        assert_eq!(a.apply(both(1.0, -3.0)), both(0.0, -2.0));
        let lagged = Response {
            torque_lag: 5e-3,
            ..Default::default()
        };
        let mut a = Actuator::new(10.0, lagged, 1e-3, 0, Command::default(), [true, true]);
        let mut one = Actuator::new(10.0, lagged, 1e-3, 0, Command::default(), JOINT1);
        for k in 0..5 {
            let c = a.apply(both(1.0, if k < 2 { 0.0 } else { -4.0 }));
            // Joint 1's lag is the same as alone; joint 2's starts from rest at its own step.
            assert_eq!(c.torque, one.apply(torque(1.0)).torque);
            assert_eq!(c.torque2 == 0.0, k < 2);
        }
    }

    #[test]
    fn a_delay_holds_the_initial_command_then_replays_in_order() {
        let initial = Command {
            torque: 0.0,
            torque2: 0.0,
            brake: BrakeCommand::Engage,
        };
        let response = Response {
            delay: 2,
            ..Default::default()
        };
        let mut a = Actuator::new(10.0, response, 1e-3, 0, initial, JOINT1);
        let applied: Vec<Command> = [1.0, 2.0, 3.0, 4.0].map(|t| a.apply(torque(t))).to_vec();
        assert_eq!(applied[..2], [initial, initial]);
        assert_eq!(applied[2..], [torque(1.0), torque(2.0)]);
    }

    #[test]
    fn a_lagged_step_carries_the_continuous_lags_impulse() {
        // After a unit step the first-order response's integral over [0, t] is
        // t - tau (1 - exp(-t / tau)).
        let (tau, dt) = (5e-3, 1e-3);
        let response = Response {
            torque_lag: tau,
            ..Default::default()
        };
        let mut a = Actuator::new(10.0, response, dt, 0, Command::default(), JOINT1);
        let impulse: f64 = (0..20).map(|_| a.apply(torque(1.0)).torque * dt).sum();
        let t = 20.0 * dt;
        let exact = t - tau * (1.0 - (-t / tau).exp());
        assert!((impulse - exact).abs() < 1e-15, "{impulse} vs {exact}");
    }

    #[test]
    fn torque_noise_has_the_stated_spread_and_is_seeded() {
        let response = Response {
            torque_noise: 0.5,
            ..Default::default()
        };
        let draw = |seed| {
            let mut a = Actuator::new(10.0, response, 1e-3, seed, Command::default(), JOINT1);
            (0..20_000)
                .map(|_| a.apply(torque(1.0)).torque)
                .collect::<Vec<_>>()
        };
        let x = draw(7);
        assert_eq!(x, draw(7));
        let n = x.len() as f64;
        let mean = x.iter().sum::<f64>() / n;
        let std = (x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
        // 20 000 draws: the mean within 4 standard errors (0.014), the std within 2 %.
        assert!((mean - 1.0).abs() < 0.014, "{mean}");
        assert!((std - 0.5).abs() < 0.01, "{std}");
    }
}
