//! One wheeled body in its own rapier world.
//!
//! The base is a dynamic rigid body with its height, roll and pitch locked: it stays upright
//! and drives on the floor plane, pushed by the drive's force and torque (`drive`), and stopped
//! by the obstacles it touches. Floor contact is the tyre model of `drive` (friction circle);
//! the floor itself is a half-space collider that only the sensors see.

use super::drive::{DiffDrive, DriveState};
use crate::config::{EnvConfig, SubstepMode};
use crate::embodiment::{WheeledBody, WheeledShape};
use crate::terrain::{Obstacle, ObstacleShape};
use rapier3d::prelude::*;
use std::f32::consts::FRAC_PI_2;

/// Collision groups: the body collides with obstacles only; the floor collides with nothing.
const BODY: Group = Group::GROUP_1;
const OBSTACLE: Group = Group::GROUP_2;
const FLOOR: Group = Group::GROUP_3;
/// Gap between the base and the floor, m.
const RIDE_HEIGHT: f32 = 0.01;

fn groups(member: Group, filter: Group) -> InteractionGroups {
    InteractionGroups::new(member, filter, InteractionTestMode::And)
}

/// A robot's colliders: they touch the ground and the obstacles.
pub(super) fn body_groups() -> InteractionGroups {
    groups(BODY, OBSTACLE)
}

/// Ground and obstacle colliders: they touch robots.
pub(super) fn ground_groups() -> InteractionGroups {
    groups(OBSTACLE, BODY)
}

/// The rapier collider of an obstacle: the same shape that `terrain` rasterises.
pub fn obstacle_collider(o: &Obstacle) -> Collider {
    let yaw = Vector::new(0.0, 0.0, o.yaw);
    let builder = match o.shape {
        ObstacleShape::Box { hx, hy } => ColliderBuilder::cuboid(hx, hy, 0.5 * o.height)
            .translation(Vector::new(o.x, o.y, 0.5 * o.height))
            .rotation(yaw),
        ObstacleShape::Cylinder { radius } => ColliderBuilder::cylinder(0.5 * o.height, radius)
            .translation(Vector::new(o.x, o.y, 0.5 * o.height))
            .rotation(Vector::new(FRAC_PI_2, 0.0, 0.0)),
        ObstacleShape::Pyramid { hx, hy } => {
            let points = [
                Vector::new(-hx, -hy, 0.0),
                Vector::new(hx, -hy, 0.0),
                Vector::new(hx, hy, 0.0),
                Vector::new(-hx, hy, 0.0),
                Vector::new(0.0, 0.0, o.height),
            ];
            ColliderBuilder::convex_hull(&points)
                .expect("a pyramid's five corners span a solid")
                .translation(Vector::new(o.x, o.y, 0.0))
                .rotation(yaw)
        }
    };
    builder
        .friction(0.6)
        .collision_groups(ground_groups())
        .build()
}

/// One environment's physics.
pub struct WheeledSim {
    world: PhysicsWorld,
    base: RigidBodyHandle,
    collider: ColliderHandle,
    obstacles: Vec<ColliderHandle>,
    drive: DiffDrive,
    mode: SubstepMode,
    substeps: usize,
    control_dt: f32,
    mass: f32,
    friction: f32,
}

impl WheeledSim {
    /// A world with `body` at the origin and no obstacles; a control step of `control_dt` is
    /// taken as `substeps` physics substeps in the given `mode`.
    pub fn new(body: &WheeledBody, mode: SubstepMode, control_dt: f32, substeps: usize) -> Self {
        let mut world = PhysicsWorld::new();
        world.gravity = Vector::new(0.0, 0.0, -super::G);
        match mode {
            SubstepMode::Steps => {
                world.integration_parameters.dt = control_dt / substeps as f32;
                world.integration_parameters.num_solver_iterations = 1;
            }
            SubstepMode::Solver => {
                world.integration_parameters.dt = control_dt;
                world.integration_parameters.num_solver_iterations = substeps;
            }
        }
        world.insert_collider(
            ColliderBuilder::new(SharedShape::halfspace(Vector::Z))
                .collision_groups(groups(FLOOR, Group::NONE))
                .build(),
            None,
        );
        let locked = LockedAxes::TRANSLATION_LOCKED_Z
            | LockedAxes::ROTATION_LOCKED_X
            | LockedAxes::ROTATION_LOCKED_Y;
        let rb = RigidBodyBuilder::dynamic()
            .translation(Vector::new(0.0, 0.0, RIDE_HEIGHT + 0.5 * body.height))
            .locked_axes(locked)
            .can_sleep(false);
        let shape = match body.shape {
            WheeledShape::Box => {
                ColliderBuilder::cuboid(0.5 * body.length, 0.5 * body.width, 0.5 * body.height)
            }
            WheeledShape::Cylinder => {
                ColliderBuilder::cylinder(0.5 * body.height, 0.5 * body.length)
                    .rotation(Vector::new(FRAC_PI_2, 0.0, 0.0))
            }
        };
        let collider = shape
            .mass(body.mass)
            .friction(0.3)
            .collision_groups(groups(BODY, OBSTACLE))
            .build();
        let (base, collider) = world.insert(rb, collider);
        WheeledSim {
            world,
            base,
            collider,
            obstacles: Vec::new(),
            drive: DiffDrive::new(body),
            mode,
            substeps,
            control_dt,
            mass: body.mass,
            friction: 1.0,
        }
    }

    /// A world stepped as the environment configuration says.
    pub fn configured(body: &WheeledBody, env: &EnvConfig) -> Self {
        WheeledSim::new(body, env.substep_mode, env.control_dt, env.physics_substeps)
    }

    /// Replaces the obstacles with those of another subfield.
    pub fn set_obstacles(&mut self, obstacles: &[Obstacle]) {
        for h in self.obstacles.drain(..) {
            self.world.remove_collider(h);
        }
        for o in obstacles {
            let h = self.world.insert_collider(obstacle_collider(o), None);
            self.obstacles.push(h);
        }
    }

    /// Sets the per-episode randomisation: the body's mass and the tyre friction.
    pub fn set_dynamics(&mut self, mass: f32, friction: f32) {
        self.mass = mass;
        self.friction = friction;
        self.world.colliders[self.collider].set_mass(mass);
    }

    /// Teleports the body to `(x, y)` facing `yaw`, at rest.
    pub fn place(&mut self, x: f32, y: f32, yaw: f32) {
        let rb = &mut self.world.bodies[self.base];
        let z = rb.translation().z;
        let pose = Pose::from_parts(Vector::new(x, y, z), Rotation::from_rotation_z(yaw));
        rb.set_position(pose, true);
        rb.set_linvel(Vector::ZERO, true);
        rb.set_angvel(Vector::ZERO, true);
        rb.reset_forces(true);
        rb.reset_torques(true);
        self.drive.reset();
        self.world.detect_collisions(&(), &());
    }

    /// One control step driving toward `(v, ω)`; returns whether the body touched an obstacle.
    pub fn step(&mut self, cmd: (f32, f32)) -> bool {
        let (n, dt) = match self.mode {
            SubstepMode::Steps => (self.substeps, self.control_dt / self.substeps as f32),
            SubstepMode::Solver => (1, self.control_dt),
        };
        let mut touched = false;
        for _ in 0..n {
            let state = self.drive_state();
            let (fx, fy, tz) = self.drive.wrench(cmd, &state, dt);
            let rb = &mut self.world.bodies[self.base];
            let world_force = rb.rotation() * Vector::new(fx, fy, 0.0);
            rb.reset_forces(false);
            rb.reset_torques(false);
            rb.add_force(world_force, true);
            rb.add_torque(Vector::new(0.0, 0.0, tz), true);
            self.world.step();
            touched |= self.touching();
        }
        touched
    }

    fn drive_state(&self) -> DriveState {
        let (vx, vy, wz) = self.velocity();
        DriveState {
            vx,
            vy,
            wz,
            mass: self.mass,
            inertia: self.drive.body().yaw_inertia(self.mass),
            friction: self.friction,
        }
    }

    /// Whether the body is in contact with an obstacle now.
    pub fn touching(&self) -> bool {
        self.world
            .narrow_phase
            .contact_pairs_with(self.collider)
            .any(|p| p.has_any_active_contact())
    }

    /// Planar pose `(x, y, yaw)` of the base.
    pub fn pose(&self) -> (f32, f32, f32) {
        let rb = &self.world.bodies[self.base];
        let t = rb.translation();
        let q = rb.rotation();
        let yaw = (2.0 * (q.w * q.z + q.x * q.y)).atan2(1.0 - 2.0 * (q.y * q.y + q.z * q.z));
        (t.x, t.y, yaw)
    }

    /// Base-frame velocity `(v_x, v_y, ω_z)`.
    pub fn velocity(&self) -> (f32, f32, f32) {
        let rb = &self.world.bodies[self.base];
        let v = rb.rotation().inverse() * rb.linvel();
        (v.x, v.y, rb.angvel().z)
    }

    /// The body this world moves.
    pub fn body(&self) -> &WheeledBody {
        self.drive.body()
    }

    /// The rapier world, for sensors that raycast it.
    pub fn world(&self) -> &PhysicsWorld {
        &self.world
    }

    /// The body's rigid-body handle (sensors exclude it from their rays).
    pub fn base_handle(&self) -> RigidBodyHandle {
        self.base
    }
}
