//! Which rows of the benchmark need a run of their own. A run is decided by the scene its
//! controller is built from (the nominal scene, or for `known_delay` that scene with the delay),
//! the perturbed plant and, where that plant draws noise, the seed: the seed reaches only the
//! sensors' and the actuator's noise (and the families' signs, which are in the plant). Rows
//! whose controllers' scenes and plants agree bit for bit and draw no noise are one run: every
//! family's level 0, the 4 sign patterns of `initial_state` at a level, the at most 16 of
//! `friction`, every run of a deterministic family on a noise-free scene.

use super::Family;
use super::tables::{PLANT_COLUMNS, plant_values};
use crate::scene::Scene;

/// What decides a run besides the nominal scene.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub(super) struct RunKey {
    /// The perturbed plant's [`PLANT_COLUMNS`] (every value a family changes), as bits.
    plant: [Option<u64>; PLANT_COLUMNS.len()],
    /// The same of the scene the controller is built from.
    model: [Option<u64>; PLANT_COLUMNS.len()],
    /// The run's seed, where the plant draws noise (`None`: the seed changes nothing).
    seed: Option<u64>,
}

impl RunKey {
    /// The key of a run on `plant` whose controller is built from `model`.
    pub(super) fn of(plant: &Scene, model: &Scene) -> RunKey {
        let bits = |s: &Scene| plant_values(s).map(|v| v.map(f64::to_bits));
        RunKey {
            plant: bits(plant),
            model: bits(model),
            seed: draws_noise(plant).then_some(plant.timing.seed),
        }
    }

    /// The key of the run with seed `seed` of `nominal` perturbed by `perturbation`.
    pub(super) fn of_run(
        nominal: &Scene,
        perturbation: Option<(Family, f64)>,
        seed: u64,
    ) -> RunKey {
        RunKey::of(
            &plant(nominal, perturbation, seed),
            &model(nominal, perturbation, seed),
        )
    }

    /// Whether the run draws noise: its result is its own, shared with no other row.
    pub(super) fn is_noisy(&self) -> bool {
        self.seed.is_some()
    }
}

fn draws_noise(s: &Scene) -> bool {
    s.sensors.noise.iter().any(|&n| n > 0.0) || s.actuator.response.torque_noise > 0.0
}

/// The plant of a run with seed `seed`: `nominal` perturbed (`None`: as written).
pub(super) fn plant(nominal: &Scene, perturbation: Option<(Family, f64)>, seed: u64) -> Scene {
    let mut plant = nominal.clone();
    plant.timing.seed = seed;
    if let Some((family, level)) = perturbation {
        family.apply(&mut plant, level, seed);
    }
    plant
}

/// The scene the controller of a run with seed `seed` is built from: `nominal`, perturbed only
/// by a family that [reaches the controller](Family::reaches_controller).
pub(super) fn model(nominal: &Scene, perturbation: Option<(Family, f64)>, seed: u64) -> Scene {
    plant(
        nominal,
        perturbation.filter(|(f, _)| f.reaches_controller()),
        seed,
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::HashMap;

    /// A noise-free scene with a brake and friction on joint 1 only.
    fn scene() -> Scene {
        let text = "name = \"x\"\nduration = 1.0\n[arm.joint1]\nviscous = 0.05\ncoulomb = 0.02\n\
                    [arm.joint2]\nmode = \"passive\"\nviscous = 0.0\ncoulomb = 0.0\n[brake]\n\
                    [controller]\nkind = \"pd\"\nsetpoint = 0.1\nkp = 1.0\nkd = 0.1\n";
        Scene::parse("x.toml", text, std::path::Path::new(".")).unwrap()
    }

    /// Rows with one key have one plant and one controller's scene: the key holds everything a
    /// family changes in either, and the seed wherever noise is drawn.
    #[test]
    fn one_key_is_one_plant() {
        let nominal = scene();
        let mut plants: HashMap<RunKey, String> = HashMap::new();
        let mut rows = 0;
        for family in Family::ALL {
            for level in family.default_levels() {
                for seed in 0..16 {
                    let perturbation = Some((family, level));
                    let mut p = plant(&nominal, perturbation, seed);
                    let mut m = model(&nominal, perturbation, seed);
                    let key = RunKey::of(&p, &m);
                    if !key.is_noisy() {
                        p.timing.seed = 0;
                        m.timing.seed = 0;
                    }
                    let run = format!("{p:?} {m:?}");
                    let seen = plants.entry(key).or_insert_with(|| run.clone());
                    assert_eq!(*seen, run, "{family:?} {level} {seed}");
                    rows += 1;
                }
            }
        }
        // level 0 of all twelve families is one plant; joint 2's zero friction takes two of
        // friction's four signs out; initial_state draws two signs, masses six
        let nominal_key = RunKey::of_run(&nominal, None, 5);
        assert!(plants.contains_key(&nominal_key));
        let distinct = plants.len();
        assert!(distinct < rows / 2, "{distinct} of {rows}");
        let friction = (0..16)
            .map(|s| RunKey::of_run(&nominal, Some((Family::Friction, 0.5)), s))
            .collect::<std::collections::HashSet<_>>();
        assert_eq!(friction.len(), 4);
    }

    /// A known delay and an unknown one of the same length share the plant, not the run: the
    /// one controller is built with the delay, the other without.
    #[test]
    fn a_known_delay_is_not_the_unknown_one() {
        let nominal = scene();
        let known = Some((Family::KnownDelay, 2.0));
        let unknown = Some((Family::ControlDelay, 2.0));
        assert_eq!(
            plant_values(&plant(&nominal, known, 1)),
            plant_values(&plant(&nominal, unknown, 1))
        );
        assert_eq!(model(&nominal, known, 1).actuator.response.delay, 2);
        assert_eq!(model(&nominal, unknown, 1).actuator.response.delay, 0);
        assert_ne!(
            RunKey::of_run(&nominal, known, 1),
            RunKey::of_run(&nominal, unknown, 1)
        );
    }

    #[test]
    fn noise_keeps_every_seed_its_own() {
        let nominal = scene();
        let a = RunKey::of_run(&nominal, Some((Family::TorqueNoise, 0.1)), 1);
        let b = RunKey::of_run(&nominal, Some((Family::TorqueNoise, 0.1)), 2);
        assert!(a.is_noisy() && a != b);
        let c = RunKey::of_run(&nominal, Some((Family::TorqueLag, 0.01)), 1);
        let d = RunKey::of_run(&nominal, Some((Family::TorqueLag, 0.01)), 2);
        assert!(!c.is_noisy() && c == d);
    }
}
