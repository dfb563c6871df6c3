//! One quadruped in its own rapier world: the base and four hip–thigh–calf chains, jointed as
//! one multibody in reduced coordinates (a free root) or by impulse joints between 13 rigid
//! bodies (`env.articulation`), contact spheres for feet, a box for the base and, where
//! `calf_contacts` is set, a capsule along each calf.
//!
//! Each joint is a force-based rapier motor, τ = Kp(a − q) − Kd q̇ solved implicitly in every
//! solver substep (paper eq. 2; MuJoCo's `<position>` actuator), its force capped by a DC-motor
//! torque–speed line: the full limit when braking, falling to zero at the velocity limit when
//! driving (Isaac Lab's `DCMotor`).

use super::world::body_groups;
use crate::config::{Articulation, QuadEnvConfig, SubstepMode};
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

/// The joints of a body's legs.
#[derive(Clone, Copy)]
enum Joints {
    /// The first hip's joint: the handle by which rapier finds the multibody.
    Multibody(MultibodyJointHandle),
    /// Leg-major, each joint with the link it moves.
    Impulse([(ImpulseJointHandle, RigidBodyHandle); JOINTS]),
}

/// Joint `j`'s axis in its parent link's frame (hip abduction about x, thigh and knee about y).
fn joint_axis(j: usize) -> Vector {
    if j.is_multiple_of(3) {
        Vector::X
    } else {
        Vector::Y
    }
}

/// One environment's quadruped physics.
pub struct QuadrupedSim {
    world: PhysicsWorld,
    base: RigidBodyHandle,
    joints: Joints,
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
        let mut impulse = Vec::with_capacity(JOINTS);
        let mut calves = Vec::with_capacity(LEGS);
        for (i, leg) in body.legs.iter().enumerate() {
            let zero = leg.chain([0.0; 3]).0;
            let offsets = [leg.hip, leg.thigh, leg.knee];
            let mut parent = base;
            for k in 0..3 {
                let at = pose * Pose::from_translation(zero[k]);
                let j = 3 * i + k;
                let mut inertial = leg.links[k];
                if env.articulation == Articulation::Impulse {
                    // The rotor's inertia, which a multibody adds to the joint coordinate.
                    inertial.inertia += joint_axis(j) * ARMATURE;
                }
                let child = link(&mut world, &inertial, at);
                let joint = RevoluteJointBuilder::new(joint_axis(j))
                    .local_anchor1(offsets[k])
                    .local_anchor2(Vector::ZERO)
                    .limits(body.limits[j])
                    .motor_model(MotorModel::ForceBased)
                    .motor_position(q[j], kp, kd)
                    .motor_max_force(body.torque_limit[j])
                    .contacts_enabled(false);
                match env.articulation {
                    Articulation::Multibody => {
                        let h = world
                            .insert_multibody_joint(parent, child, joint)
                            .expect("a leg chain is a tree");
                        first_joint.get_or_insert(h);
                    }
                    Articulation::Impulse => {
                        impulse.push((world.insert_impulse_joint(parent, child, joint), child));
                    }
                }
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
            joints: match first_joint {
                Some(h) => Joints::Multibody(h),
                None => Joints::Impulse(impulse.try_into().expect("12 joints")),
            },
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

    /// The multibody's joint damping and armature (impulse joints have neither: their
    /// armature is in the links' inertia).
    fn set_joint_damping(&mut self) {
        let Some(mb) = self.multibody_mut() else {
            return;
        };
        let n = mb.ndofs();
        // The free root (6 dofs) is undamped; every joint gets the same small damping.
        for k in 0..n {
            let joint = k >= 6;
            mb.damping_mut()[k] = if joint { JOINT_DAMPING } else { 0.0 };
            mb.armature_mut()[k] = if joint { ARMATURE } else { 0.0 };
        }
    }

    /// The body's multibody, if it is one.
    fn multibody(&self) -> Option<&Multibody> {
        let Joints::Multibody(h) = self.joints else {
            return None;
        };
        let (mb, _) = self
            .world
            .multibody_joints
            .get(h)
            .expect("the body's multibody exists");
        Some(mb)
    }

    /// The body's multibody, if it is one, to change.
    fn multibody_mut(&mut self) -> Option<&mut Multibody> {
        let Joints::Multibody(h) = self.joints else {
            return None;
        };
        let (mb, _) = self
            .world
            .multibody_joints
            .get_mut(h)
            .expect("the body's multibody exists");
        Some(mb)
    }

    /// The link before joint `j` in its leg (the base before each hip).
    fn parent(
        &self,
        links: &[(ImpulseJointHandle, RigidBodyHandle); JOINTS],
        j: usize,
    ) -> RigidBodyHandle {
        if j.is_multiple_of(3) {
            self.base
        } else {
            links[j - 1].1
        }
    }

    /// Puts the base at `pose` and the joints at `q`, everything at rest.
    pub fn set_pose(&mut self, pose: Pose, q: &[f32; JOINTS]) {
        let now = self.joint_state().q;
        let base = self.base;
        let w = &mut self.world;
        w.bodies[base].set_position(pose, true);
        let h = match &self.joints {
            Joints::Multibody(h) => *h,
            Joints::Impulse(links) => {
                // Each link where the leg's kinematics put it (its frame is at its joint).
                for (i, leg) in self.body.legs.iter().enumerate() {
                    let (points, turns) = leg.chain(QuadrupedBody::leg_angles(q, i));
                    for k in 0..3 {
                        let rb = &mut w.bodies[links[3 * i + k].1];
                        rb.set_position(pose * Pose::from_parts(points[k], turns[k]), true);
                        rb.set_linvel(Vector::ZERO, true);
                        rb.set_angvel(Vector::ZERO, true);
                    }
                }
                let rb = &mut w.bodies[base];
                rb.set_linvel(Vector::ZERO, true);
                rb.set_angvel(Vector::ZERO, true);
                return;
            }
        };
        let (mb, _) = w
            .multibody_joints
            .get_mut(h)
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
        let motor = |data: &mut GenericJoint, j: usize| {
            data.set_motor_position(JointAxis::AngX, a[j], kp, kd)
                .set_motor_max_force(JointAxis::AngX, caps[j]);
        };
        match self.joints {
            Joints::Multibody(_) => {
                let mb = self.multibody_mut().expect("a multibody");
                for j in 0..JOINTS {
                    motor(&mut mb.link_mut(j + 1).expect("12 links").joint.data, j);
                }
            }
            Joints::Impulse(links) => {
                for (j, &(h, _)) in links.iter().enumerate() {
                    let joint = self.world.impulse_joints.get_mut(h, false);
                    motor(&mut joint.expect("12 joints").data, j);
                }
            }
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
        let mut s = JointState::default();
        match &self.joints {
            Joints::Multibody(_) => {
                let mb = self.multibody().expect("a multibody");
                for j in 0..JOINTS {
                    let link = mb.link(j + 1).expect("12 links");
                    s.q[j] = link.joint().coords()[3];
                    s.qd[j] = mb.joint_velocity(link)[0];
                }
            }
            Joints::Impulse(links) => {
                for j in 0..JOINTS {
                    let parent = &self.world.bodies[self.parent(links, j)];
                    let child = &self.world.bodies[links[j].1];
                    let (p, c) = (parent.position().rotation, child.position().rotation);
                    // The child's turn in its parent's frame, about the joint's axis.
                    let turn = p.inverse() * c;
                    let turn = if turn.w < 0.0 { -turn } else { turn };
                    let axis = joint_axis(j);
                    s.q[j] = 2.0 * turn.xyz().dot(axis).atan2(turn.w);
                    s.qd[j] = (child.angvel() - parent.angvel()).dot(p * axis);
                }
            }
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
        let Some(mb) = self.multibody_mut() else {
            let rb = &mut self.world.bodies[self.base];
            rb.set_linvel(rb.linvel() + dv, true);
            return;
        };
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
