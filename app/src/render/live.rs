//! A scene running live for the viewer: stepping, restarting, edits of its settings made on
//! the scene's own TOML and re-checked by the scene loader, a pull on the arm, saving, reloading
//! the file when it changes, and replaying what was run.

use super::params::{self, Choice, Param};
use super::pose::ArmPose;
use crate::experiment::Experiment;
use crate::kinematics::{self, LinkPoint};
use crate::record::Trace;
use crate::scene::{JointMode, Override, Scene};
use std::path::{Path, PathBuf};
use std::time::SystemTime;
use toml::Value;
use underarm_control::BrakeCommand;

/// Who commands the brake.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum BrakeMode {
    Controller,
    Engage,
    Release,
}

impl BrakeMode {
    pub(crate) fn next(self) -> BrakeMode {
        match self {
            BrakeMode::Controller => BrakeMode::Engage,
            BrakeMode::Engage => BrakeMode::Release,
            BrakeMode::Release => BrakeMode::Controller,
        }
    }

    pub(crate) fn label(self) -> &'static str {
        match self {
            BrakeMode::Controller => "controller",
            BrakeMode::Engage => "forced on",
            BrakeMode::Release => "forced off",
        }
    }

    fn command(self) -> Option<BrakeCommand> {
        match self {
            BrakeMode::Controller => None,
            BrakeMode::Engage => Some(BrakeCommand::Engage),
            BrakeMode::Release => Some(BrakeCommand::Release),
        }
    }
}

/// Keys of the tables whose settings are offered: the controller's (targets, gains, `alpha`,
/// `omega`, ...), the links', the joints' friction, the brake's and the plant's.
const EDITABLE: &[&str] = &[
    "controller",
    "arm.link1",
    "arm.link2",
    "arm.joint1",
    "arm.joint2",
    "brake",
    "plant",
];
/// Word settings offered even where the file leaves them to their default.
const ALWAYS_CHOSEN: &[(&str, &str)] = &[
    ("arm.joint1.mode", "motor"),
    ("arm.joint2.mode", "free"),
    ("plant.engine", "rapier"),
];
/// The spring of the mouse pull, N/m: 0.1 m of drag pulls with 10 N.
const PULL_STIFFNESS: f64 = 100.0;

/// The scene file the window watches, and when it last changed.
struct Watched {
    path: PathBuf,
    modified: Option<SystemTime>,
}

/// A pull on a link: the point grabbed and where the mouse holds it (metres).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Pull {
    pub(crate) point: LinkPoint,
    pub(crate) to: (f64, f64),
}

pub(crate) struct Live {
    pub(crate) scene: Scene,
    experiment: Experiment,
    pub(crate) params: Vec<Param>,
    pub(crate) choices: Vec<Choice>,
    pub(crate) brake: BrakeMode,
    /// Why the run stopped or an edit was refused, or what was saved.
    pub(crate) message: Option<String>,
    watched: Option<Watched>,
    pull: Option<Pull>,
    /// The sample shown instead of the latest (scrubbing or replaying a run).
    pub(crate) replay: Option<usize>,
}

impl Live {
    /// The scene live; `path` is its file, watched for changes (none for the embedded default).
    pub(crate) fn new(scene: Scene, path: Option<&Path>) -> Result<Live, String> {
        let experiment = Experiment::new(&scene).map_err(|e| e.to_string())?;
        let mut live = Live {
            params: Vec::new(),
            choices: Vec::new(),
            scene,
            experiment,
            brake: BrakeMode::Controller,
            message: None,
            watched: path.map(|p| Watched {
                path: p.to_path_buf(),
                modified: modified(p),
            }),
            pull: None,
            replay: None,
        };
        live.collect_settings();
        Ok(live)
    }

    /// Reads the settings from the scene; a slider keeps the range it had (so that a drag
    /// does not chase a range re-centred on each value), widened to the value if needed.
    fn collect_settings(&mut self) {
        let (mut params, choices) = self.settings();
        for p in &mut params {
            if let Some(old) = self.params.iter().find(|o| o.key == p.key) {
                p.min = old.min.min(p.value);
                p.max = old.max.max(p.value);
            }
        }
        self.params = params;
        self.choices = choices;
    }

    fn settings(&self) -> (Vec<Param>, Vec<Choice>) {
        let (mut out, mut choices) = (Vec::new(), Vec::new());
        for root in EDITABLE {
            if let Some(Value::Table(t)) = self.scene.get(root) {
                params::collect(&t, root, &self.scene.controller, &mut out, &mut choices);
            }
        }
        for (key, default) in ALWAYS_CHOSEN {
            if !choices.iter().any(|c| c.key == *key) {
                choices.push(Choice {
                    key: (*key).into(),
                    value: (*default).into(),
                    options: params::choices_of(key).expect("a listed choice"),
                });
            }
        }
        // Friction the file leaves at its default is offered too (joint 2's only when passive).
        let arm = &self.scene.arm;
        let mut friction = vec![
            ("arm.joint1.viscous", arm.joint1.viscous),
            ("arm.joint1.coulomb", arm.joint1.coulomb),
        ];
        if self.scene.joints[1] == JointMode::Passive {
            friction.extend([
                ("arm.joint2.viscous", arm.joint2.viscous),
                ("arm.joint2.coulomb", arm.joint2.coulomb),
            ]);
        }
        // So are gravity and its direction: the horizontal arm can be stood up live.
        friction.extend([
            ("plant.gravity", arm.gravity.g),
            ("plant.down", arm.gravity.down),
        ]);
        for (key, value) in friction {
            if !out.iter().any(|p| p.key == key) {
                out.push(Param::new(key, value));
            }
        }
        (out, choices)
    }

    pub(crate) fn trace(&self) -> &Trace {
        self.experiment.trace()
    }

    pub(crate) fn experiment(&self) -> &Experiment {
        &self.experiment
    }

    pub(crate) fn is_done(&self) -> bool {
        self.experiment.is_done()
    }

    /// One control period; false (and a message) once the run has ended or diverged.
    pub(crate) fn step(&mut self) -> bool {
        if self.experiment.is_done() {
            return false;
        }
        self.replay = None;
        if let Some(p) = self.pull {
            let s = self.experiment.state();
            let lengths = self.lengths();
            let at = p.point.position(lengths, s.phi, s.psi);
            let f = (
                PULL_STIFFNESS * (p.to.0 - at.0),
                PULL_STIFFNESS * (p.to.1 - at.1),
            );
            self.experiment
                .perturb(p.point.torques(lengths, s.phi, s.psi, f));
        }
        match self.experiment.step() {
            Ok(()) => true,
            Err(d) => {
                self.message = Some(d.to_string());
                false
            }
        }
    }

    /// Starts the run again from the scene's initial state, keeping the brake mode.
    pub(crate) fn restart(&mut self) {
        match Experiment::new(&self.scene) {
            Ok(mut e) => {
                e.override_brake(self.brake.command());
                self.experiment = e;
                self.message = None;
                self.replay = None;
            }
            Err(why) => self.message = Some(why.to_string()),
        }
    }

    pub(crate) fn cycle_brake(&mut self) {
        self.brake = self.brake.next();
        self.experiment.override_brake(self.brake.command());
    }

    /// Sets `params[i]` and restarts; an edit the scene loader or the controller refuses is
    /// undone, with the reason in `message`.
    pub(crate) fn set_param(&mut self, i: usize, value: f64) {
        let key = self.params[i].key.clone();
        self.apply(&[Override::new(key, value)]);
    }

    /// Sets `choices[i]` to one of its words and restarts (undone if refused, as for a slider).
    pub(crate) fn set_choice(&mut self, i: usize, word: &str) {
        let key = self.choices[i].key.clone();
        self.apply(&[Override::new(key, word)]);
    }

    /// Starts (`Some`) or ends a pull on the arm: the link point nearest to `from` (metres)
    /// is pulled towards `to` by a spring from the next step on.
    pub(crate) fn pull(&mut self, from_to: Option<((f64, f64), (f64, f64))>) {
        self.pull = from_to.map(|(from, to)| {
            let s = self.experiment.state();
            Pull {
                point: self.pull.map_or_else(
                    || LinkPoint::nearest(self.lengths(), s.phi, s.psi, from),
                    |p| p.point,
                ),
                to,
            }
        });
        if self.pull.is_none() {
            self.experiment.perturb([0.0; 2]);
        }
    }

    /// The pull now: the grabbed point (where it is) and the mouse (metres).
    pub(crate) fn pulling(&self) -> Option<((f64, f64), (f64, f64))> {
        let s = self.experiment.state();
        self.pull
            .map(|p| (p.point.position(self.lengths(), s.phi, s.psi), p.to))
    }

    fn lengths(&self) -> [f64; 2] {
        [self.scene.arm.link1.length, self.scene.arm.link2.length]
    }

    /// Writes the edited scene (`scene`) and the run so far (`trace`): a scene that runs the
    /// same as what the window ran, edits and all (a pull is not part of the scene, only of the
    /// trace).
    pub(crate) fn save(&mut self, scene: &Path, trace: &Path) -> Result<(), String> {
        let write = |path: &Path, f: &dyn Fn(&mut dyn std::io::Write) -> std::io::Result<()>| {
            crate::safe_write::write_atomically(path, f)
                .map_err(|e| format!("cannot write {}: {e}", path.display()))
        };
        let text = self.scene.to_toml();
        write(scene, &|w| w.write_all(text.as_bytes()))?;
        write(trace, &|w| {
            crate::record::write_trace(w, self.trace(), self.scene.output.trace_every)
        })?;
        self.message = Some(format!("saved {} and {}", scene.display(), trace.display()));
        Ok(())
    }

    /// Loads the scene file again if it changed since it was read (or if `force`); the edits
    /// made in the window give way to the file. True when the scene was reloaded.
    pub(crate) fn reload_if_changed(&mut self, force: bool) -> bool {
        let Some(w) = self.watched.as_mut() else {
            return false;
        };
        let now = modified(&w.path);
        if !force && now == w.modified {
            return false;
        }
        w.modified = now;
        let path = w.path.clone();
        match Scene::load_with(&path, self.scene.registry())
            .map_err(|e| e.to_string())
            .and_then(|s| {
                Experiment::new(&s)
                    .map(|e| (s, e))
                    .map_err(|e| e.to_string())
            }) {
            Ok((scene, mut experiment)) => {
                experiment.override_brake(self.brake.command());
                self.scene = scene;
                self.experiment = experiment;
                self.params.clear();
                self.collect_settings();
                self.replay = None;
                self.message = Some(format!("reloaded {}", path.display()));
                true
            }
            Err(why) => {
                self.message = Some(why);
                false
            }
        }
    }

    /// Drags the target: the joint angles putting the end point at `end` (metres), on the
    /// elbow side the target already has, written to whichever target keys the controller has.
    pub(crate) fn set_target(&mut self, end: (f64, f64)) {
        let targets = self.scene.controller.targets();
        let key = |k: Option<&str>| k.map(|k| format!("controller.{k}"));
        let (phi_key, psi_key) = (key(targets.phi), key(targets.psi));
        let psi_now = self
            .params
            .iter()
            .find(|p| psi_key.as_ref() == Some(&p.key))
            .map_or(1.0, |p| p.value);
        let (phi, psi) = kinematics::inverse(self.lengths(), end, psi_now);
        let mut edits = Vec::new();
        for p in &self.params {
            if phi_key.as_ref() == Some(&p.key) {
                edits.push(Override::new(p.key.clone(), phi));
            } else if psi_key.as_ref() == Some(&p.key) {
                edits.push(Override::new(p.key.clone(), psi));
            }
        }
        if edits.is_empty() {
            self.message = Some(format!(
                "the `{}` controller has no target to drag",
                self.scene.controller.kind()
            ));
            return;
        }
        self.apply(&edits);
    }

    fn apply(&mut self, overrides: &[Override]) {
        let mut scene = self.scene.clone();
        let scene = scene
            .apply(overrides)
            .map(|()| scene)
            .map_err(|e| e.to_string());
        match scene.and_then(|s| {
            Experiment::new(&s)
                .map(|e| (s, e))
                .map_err(|e| e.to_string())
        }) {
            Ok((scene, mut experiment)) => {
                experiment.override_brake(self.brake.command());
                self.scene = scene;
                self.experiment = experiment;
                self.collect_settings();
                self.message = None;
                self.replay = None;
            }
            Err(why) => self.message = Some(why),
        }
    }

    /// The latest sample as a pose, or the replayed one (the scene's initial state before the
    /// first step).
    /// Which joints have a motor.
    pub(crate) fn motors(&self) -> [bool; 2] {
        super::pose::motors(&self.scene)
    }

    pub(crate) fn pose(&self) -> ArmPose {
        let lengths = self.lengths();
        let trace = self.experiment.trace();
        if let Some(k) = self.replay.filter(|&k| k < trace.samples.len()) {
            return ArmPose::from_trace(trace, k, &self.scene);
        }
        match trace.samples.len() {
            0 => {
                let s = self.experiment.state();
                ArmPose {
                    lengths,
                    phi: s.phi,
                    psi: s.psi,
                    brake: crate::brake::BrakeState::Released,
                    torque: 0.0,
                    torque_limit: self.scene.actuator.torque_limit,
                    torque2: 0.0,
                    motors: super::pose::motors(&self.scene),
                    brake_joint: super::pose::brake_joint(&self.scene),
                    desired: None,
                    t: 0.0,
                    phase: "start".into(),
                    down: self.scene.arm.gravity.down,
                    energy: super::pose::energy(&self.scene.arm, &s),
                }
            }
            n => ArmPose::from_trace(trace, n - 1, &self.scene),
        }
    }
}

fn modified(path: &Path) -> Option<SystemTime> {
    std::fs::metadata(path).and_then(|m| m.modified()).ok()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn edits_go_through_the_scene_loader() {
        let text = "name = \"sine\"\nduration = 1.0\n[controller]\nkind = \"open_loop\"\n\
                    torque = { kind = \"sine\", amplitude = 0.5, frequency_hz = 1.5 }\n";
        let scene = Scene::parse("sine.toml", text, std::path::Path::new(".")).unwrap();
        let mut live = Live::new(scene, None).unwrap();
        let i = live
            .params
            .iter()
            .position(|p| p.key == "controller.torque.amplitude")
            .unwrap();
        assert_eq!(live.params[i].value, 0.5);
        assert!(live.step());
        live.set_param(i, 0.8);
        assert!(live.message.is_none(), "{:?}", live.message);
        assert_eq!(live.trace().samples.len(), 0, "an edit restarts the run");
        assert_eq!(
            live.params
                .iter()
                .find(|p| p.key == "controller.torque.amplitude")
                .unwrap()
                .value,
            0.8
        );
        // Joint-1 friction is offered; a negative value is refused by the loader and the edit
        // undone.
        let j = live
            .params
            .iter()
            .position(|p| p.key == "arm.joint1.viscous")
            .unwrap();
        live.set_param(j, 1.5);
        assert!(live.message.is_none(), "{:?}", live.message);
        assert_eq!(live.scene.arm.joint1.viscous, 1.5);
        live.set_param(j, -1.0);
        assert!(
            live.message
                .as_deref()
                .is_some_and(|m| m.contains("viscous")),
            "{:?}",
            live.message
        );
        assert_eq!(live.params[j].value, 1.5);
        assert_eq!(live.scene.arm.joint1.viscous, 1.5);
        // A scene that leaves friction at its default still offers it, and the edit creates the
        // table.
        let text = "name = \"x\"\nduration = 0.1\n[controller]\nkind = \"pd\"\nsetpoint = \"pi/4\"\nkp = 5.0\nkd = 1.0\n";
        let scene = Scene::parse("x.toml", text, std::path::Path::new(".")).unwrap();
        let mut pd = Live::new(scene, None).unwrap();
        let c = pd
            .params
            .iter()
            .position(|p| p.key == "arm.joint1.coulomb")
            .unwrap();
        assert_eq!(pd.params[c].value, 0.0);
        pd.set_param(c, 2.0);
        assert!(pd.message.is_none(), "{:?}", pd.message);
        assert_eq!(pd.scene.arm.joint1.coulomb, 2.0);
        // Dragging sets the PD set point to the angle putting the end point there.
        pd.set_target((0.0, 0.6));
        let sp = pd
            .params
            .iter()
            .find(|p| p.key == "controller.setpoint")
            .unwrap()
            .value;
        assert!((sp - std::f64::consts::FRAC_PI_2).abs() < 1e-9, "{sp}");
        // The open-loop controller has no target.
        live.set_target((0.3, 0.3));
        assert!(
            live.message
                .as_deref()
                .is_some_and(|m| m.contains("no target"))
        );
    }

    fn free_pd(dir: &Path) -> PathBuf {
        let path = dir.join("free_pd.toml");
        std::fs::write(
            &path,
            "name = \"free-pd\"\nduration = 0.3\n[initial]\npsi = 0.5\n[controller]\n\
             kind = \"pd\"\nsetpoint = 0.4\nkp = 20.0\nkd = 2.0\n",
        )
        .unwrap();
        path
    }

    fn scratch(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("underarm-live-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    #[test]
    fn a_saved_edit_runs_the_same_as_the_window_did() {
        let dir = scratch("save");
        let path = free_pd(&dir);
        let mut live = Live::new(Scene::load(&path).unwrap(), Some(&path)).unwrap();
        let kp = live
            .params
            .iter()
            .position(|p| p.key == "controller.kp")
            .unwrap();
        let range = (live.params[kp].min, live.params[kp].max);
        live.set_param(kp, 35.0);
        assert_eq!(
            (live.params[kp].min, live.params[kp].max),
            range,
            "the range stays"
        );
        while live.step() {}
        let (scene, trace) = (dir.join("edited.toml"), dir.join("window.csv"));
        live.save(&scene, &trace).unwrap();
        let again = Experiment::new(&Scene::load(&scene).unwrap())
            .unwrap()
            .run();
        let mut csv = Vec::new();
        crate::record::write_trace(&mut csv, &again.trace, 1).unwrap();
        assert_eq!(std::fs::read(&trace).unwrap(), csv);
        assert!(
            std::fs::read_to_string(&scene)
                .unwrap()
                .contains("kp = 35.0")
        );
    }

    #[test]
    fn a_pull_moves_the_arm_and_is_recorded() {
        let dir = scratch("pull");
        let path = free_pd(&dir);
        let scene = Scene::load(&path).unwrap();
        let mut quiet = Live::new(scene.clone(), None).unwrap();
        let mut pulled = Live::new(scene, None).unwrap();
        // Grab link 2's end and pull it sideways for 0.1 s.
        let s = pulled.experiment.state();
        let end = kinematics::joints(pulled.lengths(), s.phi, s.psi)[2];
        for k in 0..300 {
            if k == 50 {
                pulled.pull(Some((end, (end.0 - 0.05, end.1 + 0.1))));
            }
            if k == 150 {
                pulled.pull(None);
            }
            quiet.step();
            pulled.step();
        }
        let d = &pulled.trace().disturbance;
        assert_eq!(d.len(), 300);
        assert_eq!(d[49], [0.0, 0.0]);
        assert!(d[50][1] > 0.0 && d[149][1] != 0.0, "{:?}", d[50]);
        assert_eq!(d[150], [0.0, 0.0]);
        assert!(quiet.trace().disturbance.is_empty());
        let psi = |l: &Live| l.experiment.state().psi;
        assert!((psi(&pulled) - psi(&quiet)).abs() > 0.01);
        let mut csv = Vec::new();
        crate::record::write_trace(&mut csv, pulled.trace(), 1).unwrap();
        let header = String::from_utf8(csv).unwrap();
        assert!(
            header
                .lines()
                .next()
                .unwrap()
                .ends_with(",disturbance1,disturbance2")
        );
    }

    #[test]
    fn a_changed_file_is_reloaded_and_a_run_replayed() {
        let dir = scratch("reload");
        let path = free_pd(&dir);
        let mut live = Live::new(Scene::load(&path).unwrap(), Some(&path)).unwrap();
        while live.step() {}
        live.replay = Some(10);
        assert_eq!(live.pose().t, live.trace().time(10));
        assert!(!live.reload_if_changed(false));
        let text = std::fs::read_to_string(&path)
            .unwrap()
            .replace("kp = 20.0", "kp = 7.0");
        std::fs::write(&path, text).unwrap();
        assert!(live.reload_if_changed(true));
        assert_eq!(
            live.scene.get("controller.kp"),
            Some(toml::Value::Float(7.0))
        );
        assert!(live.trace().samples.is_empty() && live.replay.is_none());
        // A broken file is reported and the scene kept.
        std::fs::write(&path, "name = ").unwrap();
        assert!(!live.reload_if_changed(true));
        assert!(live.message.is_some());
        assert_eq!(
            live.scene.get("controller.kp"),
            Some(toml::Value::Float(7.0))
        );
    }
}
