//! A scene running live for the viewer: stepping, restarting, and edits of its main parameters
//! made on the scene's own TOML table and re-checked by the scene loader.

use super::pose::ArmPose;
use crate::experiment::Experiment;
use crate::kinematics;
use crate::record::Trace;
use crate::scene::{Joint2Mode, Override, Scene, angle};
use toml::{Table, Value};
use underarm_control::BrakeCommand;

/// A number of the scene the viewer offers as a slider.
#[derive(Clone, Debug, PartialEq)]
pub struct Param {
    /// Dotted key, for example `controller.target.psi` or `arm.joint1.viscous`.
    pub key: String,
    pub value: f64,
    pub min: f64,
    pub max: f64,
}

/// Who commands the brake.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BrakeMode {
    Controller,
    Engage,
    Release,
}

impl BrakeMode {
    pub fn next(self) -> BrakeMode {
        match self {
            BrakeMode::Controller => BrakeMode::Engage,
            BrakeMode::Engage => BrakeMode::Release,
            BrakeMode::Release => BrakeMode::Controller,
        }
    }

    pub fn label(self) -> &'static str {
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

/// Keys of the tables whose numbers are offered: the controller's (targets, gains, `alpha`,
/// `omega`, ...) and the joints' friction.
const EDITABLE: &[&str] = &["controller", "arm.joint1", "arm.joint2"];
/// Keys the drag sets: joint targets of either paper's controllers, or a set point for joint 1.
const TARGET_PHI: &[&str] = &["controller.target.phi", "controller.setpoint"];
const TARGET_PSI: &[&str] = &["controller.target.psi"];

pub struct Live {
    pub scene: Scene,
    experiment: Experiment,
    pub params: Vec<Param>,
    pub brake: BrakeMode,
    /// Why the run stopped or an edit was refused.
    pub message: Option<String>,
}

impl Live {
    pub fn new(scene: Scene) -> Result<Live, String> {
        let experiment = Experiment::new(&scene).map_err(|e| e.to_string())?;
        let mut live = Live {
            params: Vec::new(),
            scene,
            experiment,
            brake: BrakeMode::Controller,
            message: None,
        };
        live.params = live.collect_params();
        Ok(live)
    }

    fn collect_params(&self) -> Vec<Param> {
        let mut out = Vec::new();
        for root in EDITABLE {
            if let Some(Value::Table(t)) = self.scene.get(root) {
                collect(&t, root, &mut out);
            }
        }
        // Friction the file leaves at its default is offered too (joint 2's only when passive).
        let arm = &self.scene.arm;
        let mut friction = vec![
            ("arm.joint1.viscous", arm.joint1.viscous),
            ("arm.joint1.coulomb", arm.joint1.coulomb),
        ];
        if self.scene.joint2_mode == Joint2Mode::Passive {
            friction.extend([
                ("arm.joint2.viscous", arm.joint2.viscous),
                ("arm.joint2.coulomb", arm.joint2.coulomb),
            ]);
        }
        for (key, value) in friction {
            if !out.iter().any(|p| p.key == key) {
                let max = if value > 0.0 { 2.0 * value } else { 1.0 };
                out.push(Param {
                    key: key.into(),
                    value,
                    min: 0.0,
                    max,
                });
            }
        }
        out
    }

    pub fn trace(&self) -> &Trace {
        self.experiment.trace()
    }

    pub fn is_done(&self) -> bool {
        self.experiment.is_done()
    }

    /// One control period; false (and a message) once the run has ended or diverged.
    pub fn step(&mut self) -> bool {
        if self.experiment.is_done() {
            return false;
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
    pub fn restart(&mut self) {
        match Experiment::new(&self.scene) {
            Ok(mut e) => {
                e.override_brake(self.brake.command());
                self.experiment = e;
                self.message = None;
            }
            Err(why) => self.message = Some(why.to_string()),
        }
    }

    pub fn cycle_brake(&mut self) {
        self.brake = self.brake.next();
        self.experiment.override_brake(self.brake.command());
    }

    /// Sets `params[i]` and restarts; an edit the scene loader or the controller refuses is
    /// undone, with the reason in `message`.
    pub fn set_param(&mut self, i: usize, value: f64) {
        let key = self.params[i].key.clone();
        self.apply(&[(key.as_str(), value)]);
    }

    /// Drags the target: the joint angles putting the end point at `end` (metres), on the
    /// elbow side the target already has, written to whichever target keys the controller has.
    pub fn set_target(&mut self, end: (f64, f64)) {
        let psi_now = TARGET_PSI
            .iter()
            .find_map(|k| self.params.iter().find(|p| p.key == *k))
            .map_or(1.0, |p| p.value);
        let lengths = [self.scene.arm.link1.length, self.scene.arm.link2.length];
        let (phi, psi) = kinematics::inverse(lengths, end, psi_now);
        let mut edits = Vec::new();
        for p in &self.params {
            if TARGET_PHI.contains(&p.key.as_str()) {
                edits.push((p.key.clone(), phi));
            } else if TARGET_PSI.contains(&p.key.as_str()) {
                edits.push((p.key.clone(), psi));
            }
        }
        if edits.is_empty() {
            self.message = Some(format!(
                "the `{}` controller has no target to drag",
                self.scene.controller.kind()
            ));
            return;
        }
        let edits: Vec<(&str, f64)> = edits.iter().map(|(k, v)| (k.as_str(), *v)).collect();
        self.apply(&edits);
    }

    fn apply(&mut self, edits: &[(&str, f64)]) {
        let overrides: Vec<Override> = edits.iter().map(|(k, v)| Override::new(*k, *v)).collect();
        let mut scene = self.scene.clone();
        let scene = scene
            .apply(&overrides)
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
                self.params = self.collect_params();
                self.message = None;
            }
            Err(why) => self.message = Some(why),
        }
    }

    /// The latest sample as a pose (the scene's initial state before the first step).
    pub fn pose(&self) -> ArmPose {
        let lengths = [self.scene.arm.link1.length, self.scene.arm.link2.length];
        let trace = self.experiment.trace();
        match trace.samples.len() {
            0 => {
                let s = self.experiment.state();
                ArmPose {
                    lengths,
                    phi: s.phi,
                    psi: s.psi,
                    brake: crate::brake::BrakeState::Released,
                    torque: 0.0,
                    torque_limit: self.scene.torque_limit,
                    desired: None,
                    t: 0.0,
                    phase: "start".into(),
                }
            }
            n => ArmPose::from_trace(trace, n - 1, lengths, self.scene.torque_limit),
        }
    }
}

/// Every number (or angle written as text) under `t`, with a slider range: angles over a full
/// turn around zero, other numbers from zero to twice their value.
fn collect(t: &Table, prefix: &str, out: &mut Vec<Param>) {
    for (k, v) in t {
        let key = format!("{prefix}.{k}");
        let (value, is_angle) = match v {
            Value::Table(inner) => {
                collect(inner, &key, out);
                continue;
            }
            Value::Float(x) => (*x, false),
            Value::Integer(i) => (*i as f64, false),
            Value::String(s) => match angle::parse(s) {
                Some(x) => (x, true),
                None => continue,
            },
            _ => continue,
        };
        let angle_key = is_angle || ["phi", "psi", "setpoint"].iter().any(|a| k.contains(a));
        let (min, max) = if angle_key {
            (-std::f64::consts::PI, std::f64::consts::PI)
        } else if value > 0.0 {
            (0.0, 2.0 * value)
        } else if value < 0.0 {
            (2.0 * value, 0.0)
        } else {
            (0.0, 1.0)
        };
        out.push(Param {
            key,
            value,
            min,
            max,
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn edits_go_through_the_scene_loader() {
        let text = "name = \"sine\"\nduration = 1.0\n[controller]\nkind = \"open_loop\"\n\
                    torque = { kind = \"sine\", amplitude = 0.5, frequency_hz = 1.5 }\n";
        let scene = Scene::parse("sine.toml", text, std::path::Path::new(".")).unwrap();
        let mut live = Live::new(scene).unwrap();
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
        let mut pd = Live::new(scene).unwrap();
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
}
