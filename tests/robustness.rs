//! `underarm robustness`: zero perturbation succeeds, success falls the way the physics says as
//! a perturbation grows, the CSV does not depend on the thread count, and failures are rows.
//! The benchmark's logic is what is tested: Arai's Fig. 8 and Hong's Fig. 7 on the analytic
//! plant, a few runs.

#![allow(clippy::unwrap_used)] // a test crate, helpers included, may unwrap

mod cli_support;

use cli_support::{scratch, underarm};
use std::collections::BTreeMap;
use std::path::Path;
use underarm::experiment::Experiment;
use underarm::robustness::{Benchmark, Family, RobustnessSpec};
use underarm::scene::{Engine, Scene};
use underarm_control::ReportValue;

/// The scene at `path` as written (on Rapier, the default engine).
fn rapier(path: &str) -> Scene {
    Scene::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join(path)).unwrap_or_else(|e| panic!("{e}"))
}

fn scene(path: &str) -> Scene {
    let mut s = rapier(path);
    s.plant.engine = Engine::Analytic;
    s
}

/// Fig. 8 with a two-count joint-2 arrival band: its brake bites with psi 1.38 counts off
/// (issue 11), so the one-count default never arrives, perturbed or not.
fn ptp() -> Scene {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/arai/ptp.toml");
    let text = std::fs::read_to_string(&path).unwrap();
    let text = format!("{text}arrival_band = {{ phi = 3.1416e-5, psi = 5.236e-4 }}\n");
    let mut s = Scene::parse("ptp.toml", &text, Path::new(".")).unwrap_or_else(|e| panic!("{e}"));
    s.plant.engine = Engine::Analytic;
    s
}

/// `scene` benchmarked over `families` at their levels, `runs` per level, on `threads`
/// workers: the benchmark and its CSV.
fn bench(
    s: Scene,
    families: &[(Family, &[f64])],
    runs: usize,
    threads: usize,
) -> (Benchmark, String) {
    let spec = RobustnessSpec {
        runs: Some(runs),
        families: Some(families.iter().map(|(f, _)| *f).collect()),
        levels: families
            .iter()
            .map(|(f, l)| (*f, l.to_vec()))
            .collect::<BTreeMap<_, _>>(),
        band: None,
    };
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    let mut csv = Vec::new();
    let b = pool
        .install(|| {
            underarm::robustness::run(&s, &spec, None, &mut csv, &underarm::progress::Silent)
        })
        .unwrap();
    (b, String::from_utf8(csv).unwrap())
}

fn rates(b: &Benchmark, family: Family) -> Vec<f64> {
    b.family(family).map(|c| c.rate()).collect()
}

#[test]
fn zero_perturbation_succeeds_every_run_for_both_papers() {
    let zero: Vec<(Family, &[f64])> = Family::ALL.iter().map(|&f| (f, &[0.0][..])).collect();
    let (b, _) = bench(ptp(), &zero, 3, 2);
    // every family but known_delay, which Arai's controller (it reads no delay) skips
    assert_eq!(b.cells.len(), 11);
    assert_eq!(b.plan.skipped.len(), 1);
    assert_eq!(b.plan.skipped[0].0, Family::KnownDelay);
    assert!(
        b.cells.iter().all(|c| c.runs == 3 && c.successes == 3),
        "{:?}",
        b.cells
    );
    assert_eq!(b.score(), 1.0);
    // Fig. 7 has no brake: its families are the other ten (known_delay applies to Hong alone).
    let no_brake: Vec<(Family, &[f64])> = zero
        .into_iter()
        .filter(|(f, _)| !matches!(f, Family::BrakeLag | Family::HoldingTorque))
        .collect();
    let (b, _) = bench(scene("scenes/hong/pattern1.toml"), &no_brake, 2, 2);
    assert_eq!(b.score(), 1.0, "{:?}", b.cells);
}

/// Hong's closed loop (`feedback = "per_period"`) unperturbed on its scenes' own plant (Rapier):
/// landed at rest within `tolerance`, as the open loop, at level 0 of every family (issue 13;
/// both scored 0 % before the fit let the right model stand).
#[test]
fn zero_perturbation_succeeds_for_hong_closed_loop() {
    let zero: Vec<(Family, &[f64])> = Family::ALL
        .iter()
        .filter(|f| !matches!(f, Family::BrakeLag | Family::HoldingTorque))
        .map(|&f| (f, &[0.0][..]))
        .collect();
    for path in [
        "scenes/hong/pattern1_per_period.toml",
        "scenes/hong/passive_20_30_per_period.toml",
    ] {
        let (b, _) = bench(rapier(path), &zero, 1, 2);
        assert_eq!(b.score(), 1.0, "{path}: {:?}", b.cells);
    }
}

/// Hong's closed loop on Fig. 11 (Rapier) under 2 control periods of delay: known to the
/// controller (`known_delay`, which tracks and fits against the reference the plant follows,
/// `tests/hong_delay.rs`) it lands at rest within `tolerance` as without one; unknown
/// (`control_delay`) it fits joint 1's lag behind the reference, `alpha D dt` at a vibration's
/// phase, for joint 2's motion and comes to rest 1.8e-3 rad off. Both rows' plants have the
/// 2 periods.
#[test]
fn the_closed_loop_lands_under_a_known_delay_not_an_unknown_one() {
    let (b, csv) = bench(
        rapier("scenes/hong/passive_20_30_per_period.toml"),
        &[(Family::KnownDelay, &[2.0]), (Family::ControlDelay, &[2.0])],
        1,
        2,
    );
    assert_eq!(rates(&b, Family::KnownDelay), [1.0], "{csv}");
    assert_eq!(rates(&b, Family::ControlDelay), [0.0], "{csv}");
    // the unperturbed run (the reference every benchmark makes), then one run each
    assert_eq!(b.runs_made, 3);
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let delay = header.iter().position(|h| *h == "actuator.delay").unwrap();
    for row in csv.lines().skip(1) {
        assert_eq!(row.split(',').nth(delay), Some("2.0"), "{row}");
    }
}

/// Hong's open loop on Fig. 11's passive joint lands under 2 periods of control delay it is not
/// told of and a 1 ms torque lag, as the closed loop does not: there joint 1 misses its
/// reference's amplitude by several percent, and the boundary fit leaves joint 2's readings and
/// joint 1's boundary error as the model has them (`estimate::TRACKS`; without that gate both
/// were lost, docs/hong.md#what-lands-the-last-eight).
#[test]
fn the_open_loop_lands_under_an_unknown_delay_and_a_torque_lag() {
    let (b, csv) = bench(
        rapier("scenes/hong/passive_20_30.toml"),
        &[
            (Family::ControlDelay, &[2.0]),
            (Family::TorqueLag, &[0.001]),
        ],
        1,
        2,
    );
    assert_eq!(rates(&b, Family::ControlDelay), [1.0], "{csv}");
    assert_eq!(rates(&b, Family::TorqueLag), [1.0], "{csv}");
}

/// A delay or a lag of the torque takes phase from the feedback loops (`omega tau` at their
/// 41.5 rad/s poles): small ones (1-2 ms, 0.04-0.08 rad) leave the move as it was, 10 ms
/// (0.4 rad) costs the brake's bite its accuracy, and a 30 ms lag (1.2 rad) the move itself:
/// the engage waits for joint 2 to read its target count, which it never does, so the brake
/// never bites (and never slips).
#[test]
fn success_falls_as_the_control_delay_and_the_torque_lag_grow() {
    let delays = [0.0, 1.0, 2.0, 10.0];
    let lags = [0.0, 0.001, 0.002, 0.01, 0.03];
    let (b, csv) = bench(
        ptp(),
        &[(Family::ControlDelay, &delays), (Family::TorqueLag, &lags)],
        2,
        2,
    );
    assert_eq!(rates(&b, Family::ControlDelay), [1.0, 1.0, 1.0, 0.0]);
    assert_eq!(rates(&b, Family::TorqueLag), [1.0, 1.0, 1.0, 0.0, 0.0]);
    let lost = csv
        .lines()
        .filter(|l| l.starts_with("torque_lag,0.03,") && l.contains(",not_arrived,"))
        .count();
    assert_eq!(lost, 2, "{csv}");
}

/// The brake bites where the measured psi says the target is: with encoder noise of a count or
/// less the true psi stays within the two-count band, with 5 or 10 counts it does not.
#[test]
fn success_falls_as_the_encoder_noise_grows() {
    let (b, _) = bench(
        ptp(),
        &[(Family::EncoderNoise, &[0.0, 0.5, 1.0, 5.0, 10.0])],
        4,
        2,
    );
    let r = rates(&b, Family::EncoderNoise);
    assert_eq!(r[..3], [1.0, 1.0, 1.0], "{r:?}");
    assert!(r[3] <= 0.5 && r[4] == 0.0, "{r:?}");
}

#[test]
fn the_csv_is_the_same_for_any_thread_count() {
    let families: &[(Family, &[f64])] = &[
        (Family::Masses, &[0.0, 0.05]),
        (Family::EncoderNoise, &[2.0]),
        (Family::TorqueNoise, &[0.3]),
    ];
    let (_, one) = bench(ptp(), families, 3, 1);
    let (_, two) = bench(ptp(), families, 3, 2);
    assert_eq!(one.lines().count(), 1 + 4 * 3);
    assert_eq!(one, two);
}

#[test]
fn refused_plans_and_divergences_are_failures_with_their_reason() {
    let mut s = ptp();
    s.timing.duration = 0.5;
    let (b, csv) = bench(s, &[(Family::ControlDelay, &[0.0, 1.0])], 2, 2);
    assert_eq!(b.score(), 0.0);
    assert!(
        b.cells
            .iter()
            .all(|c| c.failures.get("refused") == Some(&2))
    );
    // every row keeps its reason, the rows that share a refused run included
    assert_eq!(
        csv.matches("longer than the run's duration").count(),
        4,
        "{csv}"
    );

    // 1e6 N m on the free arm: joint rates pass 1e4 rad/s within milliseconds
    let text = "name = \"runaway\"\nduration = 0.1\n[actuator]\ntorque_limit = 1e7\n\
                [controller]\nkind = \"open_loop\"\ntorque = { kind = \"step\", amplitude = 1e6 }\n";
    let s = Scene::parse("runaway.toml", text, Path::new(".")).unwrap();
    let (b, csv) = bench(s, &[(Family::TorqueLag, &[0.0, 0.001])], 1, 2);
    assert_eq!(b.score(), 0.0);
    let diverged: Vec<&str> = csv.lines().filter(|l| l.contains(",diverged,")).collect();
    assert_eq!(diverged.len(), 2, "{csv}");
    assert!(
        diverged
            .iter()
            .all(|l| l.ends_with("rad/s\"") && l.contains("the plant diverged at t = ")),
        "{csv}"
    );
}

/// Rows whose plants agree bit for bit and draw no noise share one run: every level 0, and
/// `initial_state`'s two drawn signs make its 8 runs at a level 4 runs. A row that shared a run
/// is what a run of its own plant gives.
#[test]
fn rows_alike_share_one_run_and_read_as_their_own_run() {
    let s = ptp();
    let (b, csv) = bench(
        s.clone(),
        &[
            (Family::InitialState, &[0.0, 0.001]),
            (Family::TorqueLag, &[0.0, 0.001]),
        ],
        8,
        2,
    );
    // the unperturbed run, the four sign patterns, the one lag
    assert_eq!(b.runs_made, 1 + 4 + 1);
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let rows: Vec<Vec<&str>> = csv
        .lines()
        .filter(|l| l.starts_with("initial_state,0.001,"))
        .map(|l| l.split(',').collect())
        .collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let start = |r: &[&str]| -> [f64; 2] {
        ["initial.phi", "initial.psi"].map(|c| r[col(c)].parse().unwrap())
    };
    let last = rows.last().unwrap();
    assert!(rows[..7].iter().any(|r| start(r) == start(last)), "{csv}");
    let mut plant = s.clone();
    plant.timing.seed = s.timing.seed + 7;
    [plant.initial.phi, plant.initial.psi] = start(last);
    let own = Experiment::builder(&plant)
        .controller(s.controller.build(&s).unwrap())
        .build()
        .unwrap()
        .run();
    let Some(ReportValue::Map(error)) = own.report.get("final_error") else {
        panic!("no final_error in {:?}", own.report)
    };
    for joint in ["phi", "psi"] {
        let Some(ReportValue::Number(e)) = error.get(joint) else {
            panic!("no {joint} error")
        };
        let shared: f64 = last[col(&format!("error_{joint}"))].parse().unwrap();
        assert_eq!(shared.to_bits(), e.to_bits(), "{joint}");
    }
    let arrived = own.arrival.is_some() && own.first_slip.is_none();
    assert_eq!(last[col("success")], if arrived { "1" } else { "0" });
}

#[test]
fn bad_robustness_and_actuator_values_are_named_by_line_and_key() {
    let base = "name = \"x\"\nduration = 1.0\n[controller]\nkind = \"pd\"\nsetpoint = 0.1\n\
                kp = 1.0\nkd = 0.1\n";
    for (extra, key, says) in [
        (
            "[robustness]\nlevels = { masses = [0.1, 1.5] }\n",
            "robustness.levels.masses",
            "below 1",
        ),
        (
            "[robustness]\nlevels = { control_delay = [0.5] }\n",
            "robustness.levels.control_delay",
            "whole numbers",
        ),
        (
            "[robustness]\nfamilies = [\"brake_lag\"]\n",
            "robustness.families",
            "no [brake]",
        ),
        (
            "[robustness]\nfamilies = [\"known_delay\"]\n",
            "robustness.families",
            "does not read [actuator] delay",
        ),
        (
            "[robustness]\nlevels = { known_delay = [1.5] }\n",
            "robustness.levels.known_delay",
            "whole numbers",
        ),
        (
            "[robustness]\nfamilies = [\"mass\"]\n",
            "robustness.families[0]",
            "unknown variant",
        ),
        (
            "[robustness]\nruns = 0\n",
            "robustness.runs",
            "expected 1 to 2000",
        ),
        (
            "[robustness]\nruns = 1000000\n",
            "robustness.runs",
            "expected 1 to 2000, got 1000000",
        ),
        (
            "[actuator]\ntorque_lag = -0.01\n",
            "actuator.torque_lag",
            "zero or a positive",
        ),
        (
            "[actuator]\ndelay = 1000\n",
            "actuator.delay",
            "fewer control periods",
        ),
    ] {
        let text = format!("{base}{extra}");
        let e = Scene::parse("bad.toml", &text, Path::new(".")).unwrap_err();
        assert_eq!(e.key.as_deref(), Some(key), "{e}");
        assert!(e.message.contains(says), "{e}");
        assert!(e.line.is_some(), "{e}");
    }
}

#[test]
fn the_command_writes_the_table_the_plot_and_the_rows() {
    let dir = scratch("robustness");
    let scene = dir.join("pd.toml");
    std::fs::write(
        &scene,
        "name = \"pd\"\nduration = 0.5\n[controller]\nkind = \"pd\"\nsetpoint = 0.2\nkp = 40.0\n\
         kd = 4.0\n[robustness]\nfamilies = [\"masses\", \"control_delay\"]\n\
         levels = { masses = [0, 0.3], control_delay = [0, 2] }\n",
    )
    .unwrap();
    let out = underarm(
        &["robustness", "pd.toml", "--out", "bench", "--runs", "2"],
        &dir,
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    for f in [
        "robustness.csv",
        "robustness.json",
        "robustness.md",
        "robustness.png",
    ] {
        assert!(dir.join("bench").join(f).is_file(), "{f}");
    }
    let csv = std::fs::read_to_string(dir.join("bench/robustness.csv")).unwrap();
    assert_eq!(csv.lines().count(), 1 + 4 * 2);
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("bench/robustness.json")).unwrap())
            .unwrap();
    assert_eq!(json["families"][0]["levels"][0]["success_rate"], 1.0);
    let md = std::fs::read_to_string(dir.join("bench/robustness.md")).unwrap();
    assert!(
        md.contains("| masses (link masses, COMs, inertias) | ± % | 0: 100 %"),
        "{md}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A user's kind: a constant joint-1 torque, the brake holding joint 2; its `torque` a typed
/// slider, its runs scored by its own criterion (joint 1 turned at least `reach`).
mod user_kind {
    use super::*;
    use std::sync::Arc;
    use underarm::scene::controller::{Finished, Quantity, Score, Scoring, Slider};
    use underarm::scene::{ControllerSettings, Refusal, Registry};
    use underarm_control::{BrakeCommand, Command, Controller, Measurement};

    #[derive(serde::Deserialize, Clone, Debug)]
    struct Push {
        torque: f64,
        reach: f64,
    }

    impl Controller for Push {
        fn step(&mut self, _: &Measurement) -> Command {
            Command {
                torque: self.torque,
                torque2: 0.0,
                brake: BrakeCommand::Engage,
            }
        }
    }

    #[derive(Debug)]
    struct Reached(f64);

    impl Score for Reached {
        fn description(&self) -> String {
            format!("phi >= {} rad at the end", self.0)
        }
        fn judge(&self, run: &Finished) -> Option<(&'static str, String)> {
            (run.end.phi < self.0).then(|| ("short", format!("phi {:.3} rad", run.end.phi)))
        }
    }

    impl ControllerSettings for Push {
        fn build(&self, _: &Scene) -> Result<Box<dyn Controller>, Refusal> {
            Ok(Box::new(self.clone()))
        }
        fn scoring(&self) -> Scoring {
            Scoring::Custom(Arc::new(Reached(self.reach)))
        }
        fn slider(&self, key: &str) -> Slider {
            match key {
                "torque" => Slider::new(Quantity::Torque).within(-5.0, 5.0),
                _ => Slider::new(Quantity::Angle),
            }
        }
    }

    fn push(reach: f64) -> Scene {
        let mut kinds = Registry::builtin();
        kinds.register::<Push>("push");
        let text = format!(
            "name = \"push\"\nduration = 0.3\n[brake]\n[controller]\nkind = \"push\"\n\
             torque = 2.0\nreach = {reach}\n"
        );
        let mut s = Scene::parse_with("push.toml", &text, Path::new("."), &kinds).unwrap();
        s.plant.engine = Engine::Analytic;
        s
    }

    #[test]
    fn a_users_kind_types_its_sliders_and_scores_its_runs() {
        let s = push(0.0);
        let torque = s.controller.slider("torque");
        assert_eq!(torque.quantity, Quantity::Torque);
        assert_eq!(torque.range_at(2.0), (-5.0, 5.0));
        assert_eq!(s.controller.slider("reach").quantity, Quantity::Angle);
        let zero: &[(Family, &[f64])] = &[(Family::ControlDelay, &[0.0])];
        let (b, _) = bench(s, zero, 2, 1);
        assert_eq!(b.score(), 1.0, "{:?}", b.cells);
        let (b, csv) = bench(push(100.0), zero, 2, 1);
        assert_eq!(b.score(), 0.0);
        assert_eq!(b.cells[0].failures.get("short"), Some(&2), "{:?}", b.cells);
        assert!(csv.contains("short"), "{csv}");
    }
}
