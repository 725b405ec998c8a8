//! The perturbation families: what each changes in the plant (in the controller's model too for
//! [`Family::KnownDelay`] alone), its default levels and the unit it is reported in.

use crate::scene::Scene;
use crate::scene::controller::{HongVibrationSpec, Scoring};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::Deserialize;
use std::f64::consts::TAU;

/// One family; its level is the size of the perturbation, 0 = the scene as written.
#[derive(Deserialize, Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
#[serde(rename_all = "snake_case")]
pub enum Family {
    /// Both links' masses, centre-of-mass distances and inertias, each off by the level's
    /// fraction, its sign drawn.
    Masses,
    /// Joint-1 and (passive) joint-2 viscous and Coulomb coefficients, each off by the level's
    /// fraction, its sign drawn (clipped at zero).
    Friction,
    /// The brake's release and engage lags, each off by the level (s), its sign drawn (clipped at
    /// zero): 5 ms spans the paper's release range (10-20 ms) about its 15 ms middle, 15 ms the
    /// engage range (20-50 ms) about 35 ms; larger levels leave them.
    BrakeLag,
    /// The brake's holding torque, lowered by the level's fraction.
    HoldingTorque,
    /// Gaussian noise on each encoder's angle, its standard deviation the level in counts of
    /// that encoder (added in quadrature to the scene's own).
    EncoderNoise,
    /// Gaussian torque noise, N m (in quadrature with the scene's `[actuator] torque_noise`).
    TorqueNoise,
    /// A first-order lag of the torque's response, s (added to `[actuator] torque_lag`).
    TorqueLag,
    /// Control periods from the controller's command to its application (added to
    /// `[actuator] delay`), unknown to the controller.
    ControlDelay,
    /// The initial joint angles, each off by the level (rad), its sign drawn.
    InitialState,
    /// Viscous friction added to both joints, N m s/rad (dfki's `b1`, `b2`).
    Damping,
    /// Coulomb friction added to both joints, N m (dfki's `cf1`, `cf2`).
    Coulomb,
    /// Control periods added to `[actuator] delay` of the plant and of the scene the controller
    /// is built from: a delay the controller knows.
    KnownDelay,
}

impl Family {
    /// Every family, in the benchmark's order.
    pub const ALL: [Family; 12] = [
        Family::Masses,
        Family::Friction,
        Family::BrakeLag,
        Family::HoldingTorque,
        Family::EncoderNoise,
        Family::TorqueNoise,
        Family::TorqueLag,
        Family::ControlDelay,
        Family::InitialState,
        Family::Damping,
        Family::Coulomb,
        Family::KnownDelay,
    ];

    /// The default for the papers' kinds (and any other not scored as dfki's): the families
    /// the benchmark had before [`Family::DFKI`]. [`Family::KnownDelay`] runs where
    /// `[robustness] families` names it (the score stays one of delays the controller is not
    /// told of, as dfki's).
    pub const PAPERS: [Family; 9] = [
        Family::Masses,
        Family::Friction,
        Family::BrakeLag,
        Family::HoldingTorque,
        Family::EncoderNoise,
        Family::TorqueNoise,
        Family::TorqueLag,
        Family::ControlDelay,
        Family::InitialState,
    ];

    /// The families of dfki's robustness benchmark, the default for the kinds it scores
    /// ([`crate::scene::controller::Scoring::Goal`]): its model parameters (masses, COMs,
    /// inertias; damping; Coulomb friction), measurement noise (here on the encoders' angles,
    /// the rates by backward difference), torque noise, torque response and delay.
    pub const DFKI: [Family; 7] = [
        Family::Masses,
        Family::Damping,
        Family::Coulomb,
        Family::EncoderNoise,
        Family::TorqueNoise,
        Family::TorqueLag,
        Family::ControlDelay,
    ];

    /// The families run where `[robustness] families` does not say: [`Family::DFKI`] for the
    /// kinds scored as dfki's ([`Scoring::Goal`]), else [`Family::PAPERS`].
    pub(crate) fn defaults(scene: &Scene) -> &'static [Family] {
        match scene.controller.scoring() {
            Scoring::Goal(_) => &Family::DFKI,
            _ => &Family::PAPERS,
        }
    }

    /// The family's name in the benchmark's files and messages.
    pub fn name(self) -> &'static str {
        match self {
            Family::Masses => "masses",
            Family::Friction => "friction",
            Family::BrakeLag => "brake_lag",
            Family::HoldingTorque => "holding_torque",
            Family::EncoderNoise => "encoder_noise",
            Family::TorqueNoise => "torque_noise",
            Family::TorqueLag => "torque_lag",
            Family::ControlDelay => "control_delay",
            Family::KnownDelay => "known_delay",
            Family::InitialState => "initial_state",
            Family::Damping => "damping",
            Family::Coulomb => "coulomb",
        }
    }

    /// What is perturbed, for tables and plots.
    pub(crate) fn description(self) -> &'static str {
        match self {
            Family::Masses => "link masses, COMs, inertias",
            Family::Friction => "joint friction",
            Family::BrakeLag => "brake lags",
            Family::HoldingTorque => "brake holding torque",
            Family::EncoderNoise => "encoder noise",
            Family::TorqueNoise => "torque noise",
            Family::TorqueLag => "torque lag",
            Family::ControlDelay => "control delay",
            Family::KnownDelay => "known control delay",
            Family::InitialState => "initial angles",
            Family::Damping => "joint damping added",
            Family::Coulomb => "joint Coulomb friction added",
        }
    }

    /// The levels run unless `[robustness.levels]` says otherwise.
    pub(crate) fn default_levels(self) -> Vec<f64> {
        match self {
            Family::Masses => vec![0.0, 0.02, 0.05, 0.1, 0.2, 0.3],
            Family::Friction => vec![0.0, 0.25, 0.5, 0.75, 1.0],
            Family::BrakeLag => vec![0.0, 0.005, 0.015, 0.03, 0.05],
            Family::HoldingTorque => vec![0.0, 0.1, 0.2, 0.35, 0.5],
            Family::EncoderNoise => vec![0.0, 1.0, 2.0, 5.0, 10.0],
            Family::TorqueNoise => vec![0.0, 0.01, 0.03, 0.1, 0.3, 1.0, 3.0],
            Family::TorqueLag => vec![0.0, 0.001, 0.003, 0.01, 0.03],
            Family::ControlDelay => vec![0.0, 1.0, 2.0, 5.0, 10.0],
            Family::KnownDelay => vec![0.0, 1.0, 2.0, 3.0, 5.0, 10.0],
            Family::InitialState => vec![0.0, 0.001, 0.01, 0.03, 0.1],
            // dfki's ranges: |b| <= 0.1 N m s/rad, |cf| <= 0.2 N m
            Family::Damping => vec![0.0, 0.01, 0.02, 0.05, 0.1],
            Family::Coulomb => vec![0.0, 0.02, 0.05, 0.1, 0.2],
        }
    }

    /// How a level is shown: its unit and the factor from the level (SI) to it.
    pub(crate) fn unit(self) -> (&'static str, f64) {
        match self {
            Family::Masses | Family::Friction => ("± %", 100.0),
            Family::HoldingTorque => ("− %", 100.0),
            Family::BrakeLag => ("± ms", 1000.0),
            Family::TorqueLag => ("ms", 1000.0),
            Family::EncoderNoise => ("counts", 1.0),
            Family::TorqueNoise => ("N m", 1.0),
            Family::ControlDelay | Family::KnownDelay => ("periods", 1.0),
            Family::InitialState => ("± rad", 1.0),
            Family::Damping => ("N m s/rad", 1.0),
            Family::Coulomb => ("N m", 1.0),
        }
    }

    /// Why a level cannot be run, if it cannot.
    pub(crate) fn check_level(self, level: f64) -> Result<(), String> {
        if !(level.is_finite() && level >= 0.0) {
            return Err(format!("expected levels >= 0, got {level}"));
        }
        match self {
            Family::Masses | Family::HoldingTorque if level >= 1.0 => Err(format!(
                "expected fractions below 1 (a mass or torque stays positive), got {level}"
            )),
            Family::ControlDelay | Family::KnownDelay if level.fract() != 0.0 || level > 1e6 => {
                Err(format!(
                    "expected whole numbers of control periods, got {level}"
                ))
            }
            _ => Ok(()),
        }
    }

    /// Why the family does not apply to `scene`, if it does not.
    pub(crate) fn inapplicable(self, scene: &Scene) -> Option<&'static str> {
        match self {
            Family::BrakeLag | Family::HoldingTorque if scene.brake.is_none() => {
                Some("the scene has no [brake]")
            }
            Family::EncoderNoise if scene.sensors.counts_per_rev == [0, 0] => {
                Some("both encoders are ideal (no count to scale the noise by)")
            }
            // the one kind whose controller reads `[actuator] delay`; to any other a known
            // delay is `control_delay`
            Family::KnownDelay if scene.controller.settings::<HongVibrationSpec>().is_none() => {
                Some("the controller does not read [actuator] delay (hong_vibration's does)")
            }
            _ => None,
        }
    }

    /// Whether the family perturbs the scene the controller is built from as well as the plant.
    pub(crate) fn reaches_controller(self) -> bool {
        self == Family::KnownDelay
    }

    /// Perturbs the plant side of `scene` by `level` (the controller is built from the scene as
    /// written, or so perturbed where [`Family::reaches_controller`]), with signs drawn from
    /// `seed`: the same seed draws the same signs at every level, so a run's perturbation grows
    /// along one direction as the level grows.
    pub(crate) fn apply(self, scene: &mut Scene, level: f64, seed: u64) {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        // stream 0 is the sensors', 1 a sweep's draws, 2 the actuator's noise
        rng.set_stream(3);
        let mut sign = || if rng.random::<bool>() { 1.0 } else { -1.0 };
        let relative = |x: &mut f64, sign: f64| *x = (*x * (1.0 + sign * level)).max(0.0);
        match self {
            Family::Masses => {
                for link in [&mut scene.arm.link1, &mut scene.arm.link2] {
                    for x in [&mut link.mass, &mut link.com, &mut link.inertia] {
                        relative(x, sign());
                    }
                }
            }
            Family::Friction => {
                let a = &mut scene.arm;
                for f in [&mut a.joint1, &mut a.joint2] {
                    for x in [&mut f.viscous, &mut f.coulomb] {
                        relative(x, sign());
                    }
                }
            }
            Family::BrakeLag => {
                if let Some(b) = scene.brake.as_mut() {
                    for lag in [&mut b.params.release_lag, &mut b.params.engage_lag] {
                        *lag = (*lag + sign() * level).max(0.0);
                    }
                }
            }
            Family::HoldingTorque => {
                if let Some(b) = scene.brake.as_mut() {
                    b.params.holding_torque *= 1.0 - level;
                }
            }
            Family::EncoderNoise => {
                let s = &mut scene.sensors;
                for i in 0..2 {
                    if s.counts_per_rev[i] > 0 {
                        let count = TAU / s.counts_per_rev[i] as f64;
                        s.noise[i] = s.noise[i].hypot(level * count);
                    }
                }
            }
            Family::TorqueNoise => {
                let a = &mut scene.actuator;
                a.response.torque_noise = a.response.torque_noise.hypot(level);
            }
            Family::TorqueLag => scene.actuator.response.torque_lag += level,
            Family::ControlDelay | Family::KnownDelay => {
                scene.actuator.response.delay += level as usize
            }
            Family::InitialState => {
                for q in [&mut scene.initial.phi, &mut scene.initial.psi] {
                    *q += sign() * level;
                }
            }
            Family::Damping => {
                scene.arm.joint1.viscous += level;
                scene.arm.joint2.viscous += level;
            }
            Family::Coulomb => {
                scene.arm.joint1.coulomb += level;
                scene.arm.joint2.coulomb += level;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robustness::tables::plant_values;

    fn scene() -> Scene {
        let text = "name = \"x\"\nduration = 1.0\n[arm.joint2]\nmode = \"passive\"\n\
                    viscous = 0.01\ncoulomb = 0.02\n[brake]\n[sensors]\nphi_noise = 1e-5\n\
                    [controller]\nkind = \"pd\"\nsetpoint = 0.1\nkp = 1.0\nkd = 0.1\n";
        Scene::parse("x.toml", text, std::path::Path::new(".")).unwrap()
    }

    #[test]
    fn level_zero_is_the_scene_as_written() {
        let nominal = plant_values(&scene());
        for family in Family::ALL {
            let mut s = scene();
            family.apply(&mut s, 0.0, 7);
            assert_eq!(plant_values(&s), nominal, "{family:?}");
        }
    }

    #[test]
    fn a_seed_draws_one_direction_at_every_level() {
        let nominal = plant_values(&scene());
        let offsets = |level: f64| -> Vec<f64> {
            let mut s = scene();
            Family::Masses.apply(&mut s, level, 3);
            let v = plant_values(&s);
            (0..6)
                .map(|i| v[i].unwrap() / nominal[i].unwrap() - 1.0)
                .collect()
        };
        let (small, large) = (offsets(0.1), offsets(0.3));
        for (a, b) in small.iter().zip(&large) {
            assert!((a.abs() - 0.1).abs() < 1e-12 && (b - 3.0 * a).abs() < 1e-12);
        }
        assert!(small.iter().any(|&x| x > 0.0) && small.iter().any(|&x| x < 0.0));
    }

    #[test]
    fn noise_adds_in_quadrature_to_the_scenes_own() {
        let mut s = scene();
        Family::EncoderNoise.apply(&mut s, 2.0, 0);
        let count = TAU / 200_000.0;
        assert!((s.sensors.noise[0] - 1e-5f64.hypot(2.0 * count)).abs() < 1e-18);
        assert!((s.sensors.noise[1] - 2.0 * TAU / 24_000.0).abs() < 1e-15);
    }
}
