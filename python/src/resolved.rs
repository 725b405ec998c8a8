//! The values a checked scene runs with, by dotted key: the file's or their defaults, in SI
//! units (angles in rad), for `Scene.get`.

use toml::Value;
use underarm::brake::BrakeInitially;
use underarm::plant::Engine;
use underarm::scene::Scene;
use underarm::sensors::PhiEncoder;

fn float(v: f64) -> Option<Value> {
    Some(Value::Float(v))
}

fn int(v: u64) -> Option<Value> {
    Some(Value::Integer(i64::try_from(v).unwrap_or(i64::MAX)))
}

fn word(v: &str) -> Option<Value> {
    Some(Value::String(v.to_string()))
}

/// The value in force at `key`: `Some(None)` where the scene has none (a key of a table it
/// lacks: `brake.*` without `[brake]`), `None` for a key this table does not resolve (the
/// controller's, the runners' tables).
pub fn value(s: &Scene, key: &str) -> Option<Option<Value>> {
    let arm = &s.arm;
    let link = |i: usize, field: &str| {
        let l = if i == 1 { &arm.link1 } else { &arm.link2 };
        Some(match field {
            "length" => float(l.length),
            "mass" => float(l.mass),
            "com" => float(l.com),
            "inertia" => float(l.inertia),
            _ => return None,
        })
    };
    let brake =
        |f: fn(&underarm::brake::Settings) -> Option<Value>| Some(s.brake.and_then(|b| f(&b)));
    let gear = |f: fn(&underarm::plant::Gear, f64) -> Option<Value>| {
        Some(s.gear.and_then(|g| f(&g, arm.rotor_inertia)))
    };
    let sensors = &s.sensors;
    let response = &s.actuator.response;
    Some(match key {
        "name" => word(&s.name),
        "duration" => float(s.timing.duration),
        "control_period" => float(s.timing.control_period),
        "seed" => int(s.timing.seed),
        "arm.link1.length" | "arm.link1.mass" | "arm.link1.com" | "arm.link1.inertia" => {
            return link(1, &key[10..]);
        }
        "arm.link2.length" | "arm.link2.mass" | "arm.link2.com" | "arm.link2.inertia" => {
            return link(2, &key[10..]);
        }
        "arm.joint1.viscous" => float(arm.joint1.viscous),
        "arm.joint1.coulomb" => float(arm.joint1.coulomb),
        "arm.joint1.rotor_inertia" if s.gear.is_none() => float(arm.rotor_inertia),
        "arm.joint2.viscous" => float(arm.joint2.viscous),
        "arm.joint2.coulomb" => float(arm.joint2.coulomb),
        "arm.joint1.mode" => word(&format!("{:?}", s.joints[0]).to_lowercase()),
        "arm.joint2.mode" => word(&format!("{:?}", s.joints[1]).to_lowercase()),
        "arm.gear.stiffness" => return gear(|g, _| float(g.stiffness)),
        "arm.gear.damping" => return gear(|g, _| float(g.damping)),
        "arm.gear.rotor_inertia" => return gear(|_, j| float(j)),
        "brake.holding_torque" => return brake(|b| float(b.params.holding_torque)),
        "brake.release_lag" => return brake(|b| float(b.params.release_lag)),
        "brake.engage_lag" => return brake(|b| float(b.params.engage_lag)),
        "brake.initially" => {
            return brake(|b| {
                word(match b.initially {
                    BrakeInitially::Released => "released",
                    BrakeInitially::Holding => "holding",
                })
            });
        }
        "actuator.torque_limit" => float(s.actuator.torque_limit),
        "actuator.delay" => int(response.delay as u64),
        "actuator.torque_lag" => float(response.torque_lag),
        "actuator.torque_noise" => float(response.torque_noise),
        "sensors.phi_counts_per_rev" => int(sensors.counts_per_rev[0]),
        "sensors.psi_counts_per_rev" => int(sensors.counts_per_rev[1]),
        "sensors.phi_count_phase" => float(sensors.count_phase[0]),
        "sensors.psi_count_phase" => float(sensors.count_phase[1]),
        "sensors.lowpass_hz" => float(sensors.lowpass_hz),
        "sensors.phi_noise" => float(sensors.noise[0]),
        "sensors.psi_noise" => float(sensors.noise[1]),
        "sensors.phi_encoder" => word(match sensors.phi_encoder {
            PhiEncoder::Link => "link",
            PhiEncoder::Motor => "motor",
        }),
        "initial.phi" => float(s.initial.phi),
        "initial.psi" => float(s.initial.psi),
        "initial.phi_dot" => float(s.initial.phi_dot),
        "initial.psi_dot" => float(s.initial.psi_dot),
        "plant.engine" => word(match s.plant.engine {
            Engine::Rapier => "rapier",
            Engine::Analytic => "analytic",
        }),
        "plant.gravity" => float(s.plant.gravity.g),
        "plant.down" => float(s.plant.gravity.down),
        "plant.substeps" => int(s.plant.substeps as u64),
        "plant.solver_iterations" => int(s.plant.solver_iterations as u64),
        "output.dir" => s
            .output
            .dir
            .as_ref()
            .map(|d| Value::String(d.display().to_string())),
        "output.plots" => Some(Value::Boolean(s.output.plots)),
        "output.animation" => Some(Value::Boolean(s.output.animation)),
        "output.trace_every" => int(s.output.trace_every as u64),
        "controller.kind" => word(s.controller.kind()),
        _ => return None,
    })
}
