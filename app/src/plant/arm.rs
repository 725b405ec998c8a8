//! The `[arm]` table laid out as a chain: links from the base out, and the joint before each
//! link, each joint with its own [`JointMode`]. The scene keys stay `[arm.link1]`,
//! `[arm.joint1]`, ...; the chain is what the plant and the controller's model are built from.

use super::Gear;
use crate::limits::{self, FieldError, at_most, positive, within};
use serde::Deserialize;
use underarm_control::{ArmParams, Friction, Gravity, Link};

/// How a joint is driven (`[arm.jointN] mode`).
#[derive(Deserialize, Clone, Copy, Debug, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum JointMode {
    /// Driven by the actuator's torque, with its friction and rotor inertia.
    Motor,
    /// No friction and no torque.
    Free,
    /// No torque, its friction acting.
    Passive,
}

impl JointMode {
    /// Whether a motor drives the joint.
    pub fn is_driven(self) -> bool {
        self == JointMode::Motor
    }

    /// The mode as the scene writes it (`"motor"`, `"free"`, `"passive"`).
    pub fn as_str(self) -> &'static str {
        match self {
            JointMode::Motor => "motor",
            JointMode::Free => "free",
            JointMode::Passive => "passive",
        }
    }
}

/// One joint as the scene gives it (a key left out takes its default: no friction, no rotor).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Joint {
    pub mode: JointMode,
    /// `viscous`, N m s/rad; default: 0.
    pub viscous: Option<f64>,
    /// `coulomb`, N m; default: 0 (an ideal drive: Table I's 4.3 N m of Coulomb friction would
    /// freeze any drive under it, so the Arai scenes write Table I's values).
    pub coulomb: Option<f64>,
    /// `rotor_inertia` (a motor joint only), kg m^2; default: 0.
    pub rotor_inertia: Option<f64>,
}

/// The arm: `links[i]` turns about `joints[i]`; a link's keys left out take Arai's Table I
/// values ([`ArmParams::arai_table1`]).
#[derive(Deserialize, Clone, Debug, PartialEq)]
#[serde(from = "ArmTable")]
pub(crate) struct Chain {
    pub(crate) links: Vec<LinkTable>,
    pub(crate) joints: Vec<Joint>,
    /// `[arm.gear]`: a compliant gear between the motor and link 1.
    pub(crate) gear: Option<GearTable>,
}

impl Default for Chain {
    fn default() -> Self {
        ArmTable::default().into()
    }
}

/// The checked arm: the two-link model, its gear and each joint's mode.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Arm {
    pub params: ArmParams,
    pub gear: Option<Gear>,
    pub modes: [JointMode; 2],
    /// A joint-2 motor's rotor inertia, kg m^2 (0 without one).
    pub joint2_rotor_inertia: f64,
}

impl Chain {
    /// Checks every value, in the chain's order (links, then joints, then the gear), and gives
    /// the arm they describe.
    pub(crate) fn check(&self) -> Result<Arm, FieldError> {
        let table1 = ArmParams::arai_table1();
        let defaults = [table1.link1, table1.link2];
        let mut links = defaults;
        for (i, (f, d)) in self.links.iter().zip(defaults).enumerate() {
            links[i] = f.check(&format!("arm.link{}", i + 1), &d)?;
        }
        let mut friction = [Friction::default(); 2];
        let mut rotor_inertia = [0.0; 2];
        for (i, j) in self.joints.iter().enumerate() {
            let name = format!("arm.joint{}", i + 1);
            if j.mode == JointMode::Motor {
                rotor_inertia[i] = self.rotor_inertia(i, &name, j.rotor_inertia)?;
            } else if j.rotor_inertia.is_some() {
                return Err(FieldError::new(
                    format!("{name}.rotor_inertia"),
                    "only a motor joint has a rotor: set `mode = \"motor\"` to use it",
                ));
            }
            friction[i] = joint_friction(&name, j)?;
        }
        if !self.joints.iter().any(|j| j.mode == JointMode::Motor) {
            return Err(FieldError::new(
                "arm.joint1.mode",
                "expected at least one driven joint: `mode = \"motor\"` on `[arm.joint1]` \
                 (the default) or `[arm.joint2]`",
            ));
        }
        if self.gear.is_some() && self.joints[0].mode != JointMode::Motor {
            return Err(FieldError::new(
                "arm.gear",
                "the gear sits between joint 1's motor and link 1: `[arm.joint1] mode` must be \
                 \"motor\"",
            ));
        }
        let gear = self.gear.as_ref().map(GearTable::check).transpose()?;
        let [mode1, mode2] = [self.joints[0].mode, self.joints[1].mode];
        Ok(Arm {
            params: ArmParams {
                link1: links[0],
                link2: links[1],
                rotor_inertia: rotor_inertia[0],
                joint1: friction[0],
                joint2: friction[1],
                gravity: Gravity::default(),
            },
            gear,
            modes: [mode1, mode2],
            joint2_rotor_inertia: rotor_inertia[1],
        })
    }

    /// Joint `i`'s motor's rotor inertia: its own key, or for joint 1 `[arm.gear]`'s (given
    /// once).
    fn rotor_inertia(&self, i: usize, joint: &str, own: Option<f64>) -> Result<f64, FieldError> {
        match (self.gear.as_ref().filter(|_| i == 0), own) {
            (Some(_), Some(_)) => Err(FieldError::new(
                format!("{joint}.rotor_inertia"),
                "with [arm.gear] the rotor inertia is `arm.gear.rotor_inertia`: give it once",
            )),
            (Some(g), None) => at_most(
                "arm.gear.rotor_inertia",
                positive("arm.gear.rotor_inertia", g.rotor_inertia)?,
                limits::MAX_INERTIA,
            ),
            (None, r) => at_most(
                &format!("{joint}.rotor_inertia"),
                r.unwrap_or(0.0),
                limits::MAX_INERTIA,
            ),
        }
    }
}

/// A joint's friction as its mode allows it (a free joint has none).
fn joint_friction(joint: &str, j: &Joint) -> Result<Friction, FieldError> {
    let key = |k: &str| format!("{joint}.{k}");
    if j.mode == JointMode::Free {
        for (k, v) in [("viscous", j.viscous), ("coulomb", j.coulomb)] {
            if v.is_some_and(|v| v != 0.0) {
                return Err(FieldError::new(
                    key(k),
                    "a free joint has no friction: set `mode = \"passive\"` to use it",
                ));
            }
        }
        return Ok(Friction::default());
    }
    Ok(Friction {
        viscous: at_most(
            &key("viscous"),
            j.viscous.unwrap_or(0.0),
            limits::MAX_FRICTION,
        )?,
        coulomb: at_most(
            &key("coulomb"),
            j.coulomb.unwrap_or(0.0),
            limits::MAX_FRICTION,
        )?,
    })
}

/// `[arm.linkN]`: every key optional.
#[derive(Deserialize, Clone, Copy, Debug, Default, PartialEq)]
#[serde(deny_unknown_fields)]
pub(crate) struct LinkTable {
    pub length: Option<f64>,
    pub mass: Option<f64>,
    pub com: Option<f64>,
    pub inertia: Option<f64>,
}

impl LinkTable {
    /// The link `name` (`arm.link1`), the keys it leaves out taken from `d`.
    fn check(&self, name: &str, d: &Link) -> Result<Link, FieldError> {
        let key = |k: &str| format!("{name}.{k}");
        let length = positive(&key("length"), self.length.unwrap_or(d.length))?;
        let length = within(&key("length"), length, limits::LENGTH, " m")?;
        let mass = positive(&key("mass"), self.mass.unwrap_or(d.mass))?;
        Ok(Link {
            length,
            mass: within(&key("mass"), mass, limits::MASS, " kg")?,
            com: within(
                &key("com"),
                self.com.unwrap_or(d.com),
                [0.0, length],
                " m from the joint (on the link)",
            )?,
            inertia: at_most(
                &key("inertia"),
                self.inertia.unwrap_or(d.inertia),
                limits::MAX_INERTIA,
            )?,
        })
    }
}

/// `[arm.gear]`: a compliant gear between the motor and link 1.
#[derive(Deserialize, Clone, Copy, Debug, PartialEq)]
#[serde(deny_unknown_fields)]
pub(crate) struct GearTable {
    pub stiffness: f64,
    pub damping: f64,
    pub rotor_inertia: f64,
}

impl GearTable {
    fn check(&self) -> Result<Gear, FieldError> {
        Ok(Gear {
            stiffness: at_most(
                "arm.gear.stiffness",
                positive("arm.gear.stiffness", self.stiffness)?,
                limits::MAX_STIFFNESS,
            )?,
            damping: at_most("arm.gear.damping", self.damping, limits::MAX_FRICTION)?,
        })
    }
}

/// `[arm]` as written.
#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct ArmTable {
    #[serde(default)]
    link1: LinkTable,
    #[serde(default)]
    link2: LinkTable,
    #[serde(default)]
    joint1: Joint1Table,
    #[serde(default)]
    joint2: Joint2Table,
    gear: Option<GearTable>,
}

/// `[arm.joint1]`: `mode` default: `"motor"`.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Joint1Table {
    #[serde(default = "motor")]
    mode: JointMode,
    viscous: Option<f64>,
    coulomb: Option<f64>,
    rotor_inertia: Option<f64>,
}

impl Default for Joint1Table {
    fn default() -> Self {
        Joint1Table {
            mode: JointMode::Motor,
            viscous: None,
            coulomb: None,
            rotor_inertia: None,
        }
    }
}

fn motor() -> JointMode {
    JointMode::Motor
}

fn free() -> JointMode {
    JointMode::Free
}

/// `[arm.joint2]`: `mode` default: `"free"`.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Joint2Table {
    #[serde(default = "free")]
    mode: JointMode,
    viscous: Option<f64>,
    coulomb: Option<f64>,
    rotor_inertia: Option<f64>,
}

impl Default for Joint2Table {
    fn default() -> Self {
        Joint2Table {
            mode: JointMode::Free,
            viscous: None,
            coulomb: None,
            rotor_inertia: None,
        }
    }
}

impl From<ArmTable> for Chain {
    fn from(t: ArmTable) -> Self {
        let joint1 = Joint {
            mode: t.joint1.mode,
            viscous: t.joint1.viscous,
            coulomb: t.joint1.coulomb,
            rotor_inertia: t.joint1.rotor_inertia,
        };
        let joint2 = Joint {
            mode: t.joint2.mode,
            viscous: t.joint2.viscous,
            coulomb: t.joint2.coulomb,
            rotor_inertia: t.joint2.rotor_inertia,
        };
        Chain {
            links: vec![t.link1, t.link2],
            joints: vec![joint1, joint2],
            gear: t.gear,
        }
    }
}
