//! The arm as a Rapier 2D multibody: fixed base, link 1 on joint 1, link 2 on joint 2, no
//! colliders, the world's gravity along the arm's `down` (Rapier puts `mass * gravity` on each
//! link's centre of mass, and the multibody takes it through the link's Jacobian). Friction is Rapier's per-DoF implicit damping (viscous)
//! and dry friction (Coulomb, the brake's holding torque); reflected motor inertia is the DoF's
//! armature (joint 1's, and a joint-2 motor's). Joint 2's motor is a couple on links 1 and 2. With a compliant gear a rotor link sits between the base and link 1: the motor
//! torque, joint-1 friction and the rotor inertia act on its DoF, and link 1 turns relative to
//! it on a joint spring and damper.

use super::{Plant, PlantConfig, PlantInput, dry_friction};
use rapier2d_f64::prelude::*;
use underarm_control::ArmState;

/// The arm simulated by the Rapier physics engine.
pub struct RapierPlant {
    world: PhysicsWorld,
    arm: Arm,
}

/// One arm's bodies and multibody in a world (its own, or a [`batch`](super::batch)'s shared
/// with other arms: they share no DoF, so each steps as in a world of its own).
pub(crate) struct Arm {
    joint: MultibodyJointHandle,
    /// The bodies couples act on: the rotor (behind a compliant gear, where the motor torque
    /// acts), link 1 (the motor torque without a gear, and a disturbance's) and link 2.
    bodies: [Option<RigidBodyHandle>; 3],
    /// Every body of the arm, the fixed base first (what removing it takes out of the world).
    all_bodies: Vec<RigidBodyHandle>,
    /// The rotor's multibody link id and DoF, with a compliant gear.
    rotor: Option<(usize, usize)>,
    /// Generalized-coordinate indices of joints 1 and 2 in the multibody.
    dof: [usize; 2],
    /// Multibody link ids of links 1 and 2.
    links: [usize; 2],
    cfg: PlantConfig,
    brake_engaged: bool,
    /// The couples last put on `bodies`: a body is touched only when its couple changes, since
    /// each touch queues it for the next step's user-change pass.
    couples: [f64; 3],
}

/// An arm's multibody (its joints' coordinates and rates), copied out of its world.
pub(crate) struct Held(Multibody);

/// A world with `cfg`'s gravity stepping `cfg`'s physics steps.
pub(crate) fn world_for(cfg: &PlantConfig) -> PhysicsWorld {
    let mut world = PhysicsWorld::new();
    world.gravity = gravity_vector(cfg);
    world.integration_parameters.dt = cfg.control_period / cfg.substeps as f64;
    world.integration_parameters.num_solver_iterations = cfg.solver_iterations;
    world
}

/// The world's gravity for `cfg`'s arm: `g` along `down`, exactly zero without gravity.
pub(crate) fn gravity_vector(cfg: &PlantConfig) -> Vector {
    let g = cfg.arm.gravity;
    if g.g == 0.0 {
        return Vector::ZERO;
    }
    Vector::new(g.g * g.down.cos(), g.g * g.down.sin())
}

impl RapierPlant {
    /// A plant built from `cfg`, in its initial state.
    pub fn new(cfg: &PlantConfig) -> Self {
        let mut world = world_for(cfg);
        let arm = Arm::insert(&mut world, cfg);
        RapierPlant { world, arm }
    }
}

impl Arm {
    /// Builds the arm of `cfg` into `world` (whose step must be `cfg`'s).
    pub(crate) fn insert(world: &mut PhysicsWorld, cfg: &PlantConfig) -> Arm {
        let arm = &cfg.arm;
        let link_body = |link: &underarm_control::Link| {
            RigidBodyBuilder::dynamic()
                .additional_mass_properties(MassProperties::new(
                    Vector::new(link.com, 0.0),
                    link.mass,
                    link.inertia,
                ))
                .can_sleep(false)
                .build()
        };
        let base = world.bodies.insert(RigidBodyBuilder::fixed().build());
        // The rotor: its inertia is the DoF's armature; a token mass on the axis.
        let rotor = cfg.gear.map(|_| {
            world.bodies.insert(link_body(&underarm_control::Link {
                length: 0.0,
                mass: 1e-3,
                com: 0.0,
                inertia: 0.0,
            }))
        });
        let link1 = world.bodies.insert(link_body(&arm.link1));
        let link2 = world.bodies.insert(link_body(&arm.link2));
        let mbj = &mut world.multibody_joints;
        let at_axis = || {
            RevoluteJointBuilder::new()
                .local_anchor1(Vector::ZERO)
                .local_anchor2(Vector::ZERO)
        };
        let joint2 = RevoluteJointBuilder::new()
            .local_anchor1(Vector::new(arm.link1.length, 0.0))
            .local_anchor2(Vector::ZERO);
        let parent1 = match rotor {
            Some(r) => {
                mbj.insert(base, r, at_axis(), true)
                    .expect("the rotor joint closes no loop");
                r
            }
            None => base,
        };
        mbj.insert(parent1, link1, at_axis(), true)
            .expect("joint 1 closes no loop");
        let h2 = mbj
            .insert(link1, link2, joint2, true)
            .expect("joint 2 closes no loop");

        let bodies = &world.bodies;
        let (mb, _) = world
            .multibody_joints
            .get_mut(h2)
            .expect("joint 2 was just inserted");
        // Collapse the fixed root's DoFs before reading DoF indices (GROUND: they shift).
        mb.forward_kinematics(bodies, true);
        let link_of = |body| {
            mb.links()
                .find(|l| l.rigid_body_handle() == body)
                .expect("the link is in the multibody")
        };
        let links = [link_of(link1).link_id(), link_of(link2).link_id()];
        let dof = [link_of(link1).assembly_id(), link_of(link2).assembly_id()];
        let rotor_dof = rotor.map(|r| (link_of(r).link_id(), link_of(r).assembly_id()));
        // The DoF that turns with the motor: the rotor's (absolute), or joint 1's.
        let motor_dof = rotor_dof.map_or(dof[0], |(_, d)| d);
        let n = mb.ndofs();
        let mut disp = vec![0.0; n];
        // With a gear, link 1 starts at rest relative to the rotor (spring relaxed).
        disp[motor_dof] = cfg.initial.phi;
        disp[dof[1]] = cfg.initial.psi;
        mb.apply_displacements(&disp);
        {
            let mut v = mb.generalized_velocity_mut();
            v[motor_dof] = cfg.initial.phi_dot;
            v[dof[1]] = cfg.initial.psi_dot;
        }
        // Rapier gives every DoF a default damping of 0.1: replace it with the arm's own.
        mb.damping_mut().fill(0.0);
        mb.damping_mut()[motor_dof] = arm.joint1.viscous;
        mb.damping_mut()[dof[1]] = arm.joint2.viscous;
        mb.armature_mut().fill(0.0);
        mb.armature_mut()[motor_dof] = arm.rotor_inertia;
        mb.armature_mut()[dof[1]] = cfg.joint2_rotor_inertia;
        mb.frictions_mut().fill(0.0);
        mb.frictions_mut()[motor_dof] = arm.joint1.coulomb;
        mb.frictions_mut()[dof[1]] = arm.joint2.coulomb;
        if let Some(gear) = cfg.gear {
            mb.damping_mut()[dof[0]] = gear.damping;
            // Axis 2 of the 2D spatial layout is the rotation.
            mb.link_mut(links[0])
                .expect("link 1 is in the multibody")
                .joint
                .set_spring(2, gear.stiffness, 0.0);
        }
        mb.forward_kinematics(bodies, false);
        mb.update_rigid_bodies(&mut world.bodies, false);

        let mut plant = Arm {
            joint: h2,
            bodies: [rotor, Some(link1), Some(link2)],
            all_bodies: [Some(base), rotor, Some(link1), Some(link2)]
                .into_iter()
                .flatten()
                .collect(),
            rotor: rotor_dof,
            dof,
            links,
            cfg: *cfg,
            brake_engaged: false,
            couples: [0.0; 3],
        };
        plant.set_brake_friction(world, false);
        plant
    }

    /// The braked joint's dry friction (a brake on joint 1 needs joint 1 undriven: no gear).
    fn set_brake_friction(&mut self, world: &mut PhysicsWorld, brake_engaged: bool) {
        let i = self.cfg.brake_joint;
        let level = dry_friction(&self.cfg, i, brake_engaged);
        let (mb, _) = world
            .multibody_joints
            .get_mut(self.joint)
            .expect("joint 2 exists");
        mb.frictions_mut()[self.dof[i]] = level;
        self.brake_engaged = brake_engaged;
    }

    fn multibody<'w>(&self, world: &'w PhysicsWorld) -> &'w Multibody {
        world
            .multibody_joints
            .get(self.joint)
            .expect("joint 2 exists")
            .0
    }

    pub(crate) fn motor_angle(&self, world: &PhysicsWorld) -> f64 {
        match self.rotor {
            Some((link, _)) => self
                .multibody(world)
                .link(link)
                .map_or(f64::NAN, |l| l.joint().coords()[2]),
            None => self.state(world).phi,
        }
    }

    pub(crate) fn state(&self, world: &PhysicsWorld) -> ArmState {
        let mb = self.multibody(world);
        let angle = |i: usize| {
            mb.link(self.links[i])
                .map_or(f64::NAN, |l| l.joint().coords()[2])
        };
        let v = mb.generalized_velocity();
        // Behind a gear, link 1's angle is the rotor's plus the gear's twist.
        let (rotor_angle, rotor_rate) = self.rotor.map_or((0.0, 0.0), |(link, dof)| {
            (
                mb.link(link).map_or(f64::NAN, |l| l.joint().coords()[2]),
                v[dof],
            )
        });
        ArmState {
            phi: rotor_angle + angle(0),
            psi: angle(1),
            phi_dot: rotor_rate + v[self.dof[0]],
            psi_dot: v[self.dof[1]],
        }
    }

    /// Puts `input` on the arm for the world's next steps.
    pub(crate) fn set_input(&mut self, world: &mut PhysicsWorld, input: &PlantInput) {
        if input.brake_engaged != self.brake_engaged {
            self.set_brake_friction(world, input.brake_engaged);
        }
        // Joint torques (d1, d2) on the relative angles are the couples d1 - d2 on link 1 and
        // d2 on link 2 (link 2 turns by phi + psi); the motor's torque acts on the rotor, or on
        // link 1 without a gear.
        let [d1, d2] = input.disturbance;
        let mut couples = match self.rotor {
            Some(_) => [input.torque, d1 - d2, d2],
            None => [0.0, input.torque + (d1 - d2), d2],
        };
        // Joint 2's motor turns link 2 against link 1 (only where it acts, so that an arm
        // without it keeps its last bit).
        let tau2 = input.torque2;
        if tau2 != 0.0 {
            couples[1] -= tau2;
            couples[2] += tau2;
        }
        for ((h, couple), last) in self.bodies.into_iter().zip(couples).zip(&mut self.couples) {
            // Bitwise, so that a NaN couple is applied (and diverges) like any other.
            let Some(h) = h.filter(|_| couple.to_bits() != last.to_bits()) else {
                continue;
            };
            let body = world.bodies.get_mut(h).expect("the arm's bodies exist");
            body.reset_torques(true);
            body.add_torque(couple, true);
            *last = couple;
        }
    }

    /// The arm's multibody as it is now, for [`Arm::put_back`].
    pub(crate) fn hold(&self, world: &PhysicsWorld) -> Held {
        Held(self.multibody(world).clone())
    }

    /// Puts back what [`Arm::hold`] took: the arm as it was before the world's steps since
    /// (its bodies' poses and mass properties follow the multibody's links, as a step leaves
    /// them).
    pub(crate) fn put_back(&self, world: &mut PhysicsWorld, held: Held) {
        let (mb, _) = world
            .multibody_joints
            .get_mut_internal(self.joint)
            .expect("joint 2 exists");
        *mb = held.0;
        mb.update_rigid_bodies(&mut world.bodies, true);
    }

    /// Takes the arm's bodies (and with them its multibody) out of `world`.
    pub(crate) fn remove(self, world: &mut PhysicsWorld) {
        for h in self.all_bodies.into_iter().rev() {
            world.remove_body(h);
        }
    }

    /// The same arm rebuilt in `world` at `state` (the gear's spring relaxed), its brake as it
    /// was.
    pub(crate) fn rebuilt(self, world: &mut PhysicsWorld, state: ArmState) -> Arm {
        let (cfg, brake_engaged) = (self.cfg, self.brake_engaged);
        self.remove(world);
        let mut arm = Arm::insert(
            world,
            &PlantConfig {
                initial: state,
                ..cfg
            },
        );
        arm.set_brake_friction(world, brake_engaged);
        arm
    }
}

impl Plant for RapierPlant {
    fn motor_angle(&self) -> f64 {
        self.arm.motor_angle(&self.world)
    }

    fn state(&self) -> ArmState {
        self.arm.state(&self.world)
    }

    fn set_state(&mut self, state: ArmState) {
        let brake_engaged = self.arm.brake_engaged;
        *self = RapierPlant::new(&PlantConfig {
            initial: state,
            ..self.arm.cfg
        });
        self.arm.set_brake_friction(&mut self.world, brake_engaged);
    }

    fn step(&mut self, input: &PlantInput) {
        self.arm.set_input(&mut self.world, input);
        for _ in 0..self.arm.cfg.substeps {
            self.world.step();
        }
    }
}
