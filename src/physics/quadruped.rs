//! One quadruped in its own rapier world: a multibody of the base (a free root) and four
//! hip–thigh–calf chains in reduced coordinates, contact spheres for feet, a box for the base
//! and, where `calf_contacts` is set, a capsule along each calf.
//!
//! Each joint is a force-based rapier motor, τ = Kp(a − q) − Kd q̇ solved implicitly in every
//! solver substep (paper eq. 2; MuJoCo's `<position>` actuator), its force capped by a DC-motor
//! torque–speed line: the full limit when braking, falling to zero at the velocity limit when
//! driving (Isaac Lab's `DCMotor`).

use super::world::body_groups;
use crate::config::{QuadEnvConfig, SubstepMode};
use crate::embodiment::{Leg, QuadrupedBody, JOINTS, LEGS};
use rapier3d::prelude::*;
use std::sync::Arc;

/// Armature of each joint (rotor inertia reflected through the gearbox), kg·m² (MuJoCo
/// menagerie's Go2 and A1), and its passive damping, N·m·s/rad (Go2 URDF).
const ARMATURE: f32 = 0.01;
const JOINT_DAMPING: f32 = 0.01;
/// A base faster than this, m/s or rad/s, has blown up.
const MAX_LIN_VEL: f32 = 30.0;
const MAX_ANG_VEL: f32 = 100.0;

/// A leg's contact shape on its calf link: the foot's material (friction with the min rule,
/// touching the ground and obstacles only).
fn leg_collider(shape: ColliderBuilder, friction: f32) -> Collider {
    shape
        .density(0.0)
        .friction(friction)
        .friction_combine_rule(CoefficientCombineRule::Min)
        .collision_groups(body_groups())
        .build()
}

/// The calf's capsule from the knee (the calf frame's origin) to where it meets the foot's
/// sphere, its radius a share of the foot's so that the foot stays the leg's lowest point on
/// flat ground.
fn calf_capsule(body: &QuadrupedBody, leg: &Leg) -> ColliderBuilder {
    let end = leg.foot * (1.0 - body.foot_radius / leg.foot.length());
    ColliderBuilder::capsule_from_endpoints(Vector::ZERO, end, CALF_RADIUS_SHARE * body.foot_radius)
}

/// The calf capsule's radius over the foot's: Go2's calf cylinder has r 0.012 of its foot
/// sphere's 0.022 m (`../shared/robot-facts/quadrupeds.md`).
const CALF_RADIUS_SHARE: f32 = 0.55;

/// The per-episode randomisation a world is built with.
#[derive(Clone, Copy, Debug)]
pub struct Dynamics {
    pub friction: f32,
    pub added_mass: f32,
    pub gain_factor: f32,
}

impl Default for Dynamics {
    fn default() -> Self {
        Dynamics {
            friction: 1.0,
            added_mass: 0.0,
            gain_factor: 1.0,
        }
    }
}

/// Joint angles and velocities, leg-major.
#[derive(Clone, Copy, Debug, Default)]
pub struct JointState {
    pub q: [f32; JOINTS],
    pub qd: [f32; JOINTS],
}

/// One environment's quadruped physics.
pub struct QuadrupedSim {
    world: PhysicsWorld,
    base: RigidBodyHandle,
    /// The first hip's joint: the handle by which rapier finds the multibody.
    first_joint: MultibodyJointHandle,
    calves: [RigidBodyHandle; LEGS],
    body: Arc<QuadrupedBody>,
    kp: f32,
    kd: f32,
    mode: SubstepMode,
    substeps: usize,
    /// The PD torques of the last control step, as its first substep applied them.
    torques: [f32; JOINTS],
}

impl QuadrupedSim {
    /// A world holding `ground` (colliders from `physics::ground_colliders`) and `body` with
    /// its base at `pose` and its joints at `q`, at rest.
    pub fn new(
        body: Arc<QuadrupedBody>,
        ground: &[Collider],
        env: &QuadEnvConfig,
        dynamics: Dynamics,
        pose: Pose,
        q: &[f32; JOINTS],
    ) -> Self {
        let mut world = PhysicsWorld::new();
        world.gravity = Vector::new(0.0, 0.0, -super::G);
        let p = &mut world.integration_parameters;
        match env.substep_mode {
            SubstepMode::Steps => {
                p.dt = env.physics_dt();
                p.num_solver_iterations = env.solver_iterations;
            }
            SubstepMode::Solver => {
                p.dt = env.control_dt;
                p.num_solver_iterations = env.physics_substeps * env.solver_iterations;
            }
        }
        p.num_internal_pgs_iterations = env.internal_pgs_iterations;
        for c in ground {
            world.insert_collider(c.clone(), None);
        }
        let link = |world: &mut PhysicsWorld, i: &crate::embodiment::Inertial, at: Pose| {
            let props = MassProperties::new(i.com, i.mass, i.inertia);
            world.insert_body(
                RigidBodyBuilder::dynamic()
                    .pose(at)
                    .additional_mass_properties(props)
                    .can_sleep(false),
            )
        };
        let mut base_inertial = body.base;
        base_inertial.inertia *= (body.base.mass + dynamics.added_mass) / body.base.mass;
        base_inertial.mass += dynamics.added_mass;
        let base = link(&mut world, &base_inertial, pose);
        let base_box = ColliderBuilder::cuboid(
            0.5 * body.base_size.x,
            0.5 * body.base_size.y,
            0.5 * body.base_size.z,
        )
        .translation(body.base_center)
        .density(0.0)
        .friction(0.5)
        .collision_groups(body_groups())
        .build();
        world.insert_collider(base_box, Some(base));

        let (kp, kd) = (
            body.kp * dynamics.gain_factor,
            body.kd * dynamics.gain_factor,
        );
        let mut first_joint = None;
        let mut calves = Vec::with_capacity(LEGS);
        for (i, leg) in body.legs.iter().enumerate() {
            let zero = leg.chain([0.0; 3]).0;
            let offsets = [leg.hip, leg.thigh, leg.knee];
            let axes = [Vector::X, Vector::Y, Vector::Y];
            let mut parent = base;
            for k in 0..3 {
                let at = pose * Pose::from_translation(zero[k]);
                let child = link(&mut world, &leg.links[k], at);
                let j = 3 * i + k;
                let joint = RevoluteJointBuilder::new(axes[k])
                    .local_anchor1(offsets[k])
                    .local_anchor2(Vector::ZERO)
                    .limits(body.limits[j])
                    .motor_model(MotorModel::ForceBased)
                    .motor_position(q[j], kp, kd)
                    .motor_max_force(body.torque_limit[j])
                    .contacts_enabled(false);
                let h = world
                    .insert_multibody_joint(parent, child, joint)
                    .expect("a leg chain is a tree");
                first_joint.get_or_insert(h);
                parent = child;
            }
            let foot = ColliderBuilder::ball(body.foot_radius).translation(leg.foot);
            world.insert_collider(leg_collider(foot, dynamics.friction), Some(parent));
            if env.calf_contacts {
                let calf = leg_collider(calf_capsule(&body, leg), dynamics.friction);
                world.insert_collider(calf, Some(parent));
            }
            calves.push(parent);
        }
        let mut sim = QuadrupedSim {
            world,
            base,
            first_joint: first_joint.expect("a body has legs"),
            calves: calves.try_into().expect("4 calves"),
            body,
            kp,
            kd,
            mode: env.substep_mode,
            substeps: env.physics_substeps,
            torques: [0.0; JOINTS],
        };
        sim.set_joint_damping();
        sim.set_pose(pose, q);
        sim
    }

    fn set_joint_damping(&mut self) {
        let mb = self.multibody_mut();
        let n = mb.ndofs();
        // The free root (6 dofs) is undamped; every joint gets the same small damping.
        for k in 0..n {
            let joint = k >= 6;
            mb.damping_mut()[k] = if joint { JOINT_DAMPING } else { 0.0 };
            mb.armature_mut()[k] = if joint { ARMATURE } else { 0.0 };
        }
    }

    fn multibody(&self) -> &Multibody {
        self.world
            .multibody_joints
            .get(self.first_joint)
            .expect("the body's multibody exists")
            .0
    }

    fn multibody_mut(&mut self) -> &mut Multibody {
        self.world
            .multibody_joints
            .get_mut(self.first_joint)
            .expect("the body's multibody exists")
            .0
    }

    /// Puts the base at `pose` and the joints at `q`, everything at rest.
    pub fn set_pose(&mut self, pose: Pose, q: &[f32; JOINTS]) {
        let now = self.joint_state().q;
        let w = &mut self.world;
        w.bodies[self.base].set_position(pose, true);
        let (mb, _) = w
            .multibody_joints
            .get_mut(self.first_joint)
            .expect("the body's multibody exists");
        let mut delta = vec![0.0; mb.ndofs()];
        for j in 0..JOINTS {
            let link = mb
                .link(j + 1)
                .expect("links follow the root in insertion order");
            delta[link.assembly_id()] = q[j] - now[j];
        }
        mb.apply_displacements(&delta);
        mb.generalized_velocity_mut().fill(0.0);
        mb.forward_kinematics(&w.bodies, true);
        mb.update_rigid_bodies(&mut w.bodies, false);
        let rb = &mut w.bodies[self.base];
        rb.set_linvel(Vector::ZERO, true);
        rb.set_angvel(Vector::ZERO, true);
        // No `detect_collisions` here: before a multibody's first step it leaves the bodies
        // out of rapier's active islands, and they never move (rapier 0.36.1).
    }

    /// One control step toward the joint targets `a`: the physics substeps of the config.
    pub fn step(&mut self, a: &[f32; JOINTS]) {
        let state = self.joint_state();
        let (kp, kd, b) = (self.kp, self.kd, &self.body);
        let mut torques = [0.0; JOINTS];
        let caps: [f32; JOINTS] = std::array::from_fn(|j| {
            let (q, qd) = (state.q[j], state.qd[j]);
            let tau = kp * (a[j] - q) - kd * qd;
            let limit = b.torque_limit[j];
            // Rapier reads a motor with zero stiffness and damping as a rigid lock; with no
            // gains there is no motor, so its force is capped at zero.
            let cap = if kp <= 0.0 && kd <= 0.0 {
                0.0
            } else if tau * qd > 0.0 {
                limit * (1.0 - qd.abs() / b.velocity_limit[j]).clamp(0.0, 1.0)
            } else {
                limit
            };
            torques[j] = tau.clamp(-cap, cap);
            cap
        });
        self.torques = torques;
        let mb = self.multibody_mut();
        for (j, (&target, &cap)) in a.iter().zip(&caps).enumerate() {
            let link = mb.link_mut(j + 1).expect("12 links");
            link.joint
                .data
                .set_motor_position(JointAxis::AngX, target, kp, kd)
                .set_motor_max_force(JointAxis::AngX, cap);
        }
        let n = match self.mode {
            SubstepMode::Steps => self.substeps,
            SubstepMode::Solver => 1,
        };
        for _ in 0..n {
            self.world.step();
        }
    }

    /// Joint angles and velocities now.
    pub fn joint_state(&self) -> JointState {
        let mb = self.multibody();
        let mut s = JointState::default();
        for j in 0..JOINTS {
            let link = mb.link(j + 1).expect("12 links");
            s.q[j] = link.joint().coords()[3];
            s.qd[j] = mb.joint_velocity(link)[0];
        }
        s
    }

    /// The base's pose in the world.
    pub fn base_pose(&self) -> Pose {
        *self.world.bodies[self.base].position()
    }

    /// The base's linear and angular velocity in the world frame.
    pub fn base_velocity(&self) -> (Vector, Vector) {
        let rb = &self.world.bodies[self.base];
        (rb.linvel(), rb.angvel())
    }

    /// Adds `dv` to the base's velocity (a push, legged_gym's `_push_robots`).
    pub fn push(&mut self, dv: Vector) {
        let mb = self.multibody_mut();
        let mut v = mb.generalized_velocity_mut();
        // The root's generalized velocity is its linear velocity, then its angular velocity.
        v[0] += dv.x;
        v[1] += dv.y;
        v[2] += dv.z;
    }

    /// Whether the state has blown up: a non-finite number (in the state, or in a body that
    /// rapier quarantined for it), a runaway velocity, or the base more than 0.5 m below
    /// `ground_z` (through the ground).
    pub fn blown_up(&self, ground_z: f32) -> bool {
        let p = self.base_pose().translation;
        let (v, w) = self.base_velocity();
        let s = self.joint_state();
        let finite = p.is_finite() && v.is_finite() && w.is_finite();
        !(finite && self.world.quarantine().is_empty())
            || s.q.iter().chain(&s.qd).any(|x| !x.is_finite())
            || v.length() > MAX_LIN_VEL
            || w.length() > MAX_ANG_VEL
            || p.z < ground_z - 0.5
    }

    /// Foot `leg`'s centre in the world (from its calf, whose pose is current even before
    /// the first step syncs the colliders).
    pub fn foot_position(&self, leg: usize) -> Vector {
        *self.world.bodies[self.calves[leg]].position() * self.body.legs[leg].foot
    }

    /// Knee `leg`'s joint (the thigh's far end) in the world.
    pub fn knee_position(&self, leg: usize) -> Vector {
        self.world.bodies[self.calves[leg]].position().translation
    }

    /// The corners of the base's collision box in the world.
    pub fn base_corners(&self) -> [Vector; 8] {
        let (pose, b) = (self.base_pose(), &self.body);
        std::array::from_fn(|k| {
            let sign = |bit: usize| if k >> bit & 1 == 1 { 0.5 } else { -0.5 };
            let corner = Vector::new(sign(0), sign(1), sign(2)) * b.base_size;
            pose * (b.base_center + corner)
        })
    }

    /// The PD torques of the last control step (at its first substep), N·m.
    pub fn torques(&self) -> &[f32; JOINTS] {
        &self.torques
    }

    /// The body this world moves.
    pub fn body(&self) -> &QuadrupedBody {
        &self.body
    }
}
