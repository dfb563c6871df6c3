//! The wheeled drive: a velocity controller that tracks the commanded (v, ω) through a force and
//! a yaw torque, limited by the controller's accelerations, the motors, and tyre friction.
//!
//! - The set-point moves toward the command at most at the rated accelerations, as ROS's
//!   `diff_drive_controller` limits it.
//! - The motors push with F = m̂ (a_ff + (v* − v)/τ), saturated at the motor limits, where m̂ is
//!   the body's nominal mass: added mass makes a body respond more slowly.
//! - The tyres hold the base against sideways slip; forward and sideways force share the
//!   friction circle |F| ≤ μ m g, and the yaw torque is held to μ m g · w/2.

use crate::embodiment::WheeledBody;

/// Time constant of the velocity loop, s.
const TAU: f32 = 0.05;
/// Gravity, m/s².
pub const G: f32 = 9.81;

/// The body's state in its base frame as the drive sees it.
#[derive(Clone, Copy, Debug)]
pub struct DriveState {
    pub vx: f32,
    pub vy: f32,
    pub wz: f32,
    /// Current (randomised) mass, kg, and yaw inertia, kg·m².
    pub mass: f32,
    pub inertia: f32,
    /// Tyre–floor friction coefficient.
    pub friction: f32,
}

/// Force and torque on the base, in its base frame: (F_x, F_y, τ_z).
pub type Wrench = (f32, f32, f32);

/// Set-points and limits of one body's drive.
#[derive(Clone, Debug)]
pub struct DiffDrive {
    body: WheeledBody,
    nominal_inertia: f32,
    v_set: f32,
    w_set: f32,
}

impl DiffDrive {
    pub fn new(body: &WheeledBody) -> Self {
        DiffDrive {
            body: body.clone(),
            nominal_inertia: body.yaw_inertia(body.mass),
            v_set: 0.0,
            w_set: 0.0,
        }
    }

    /// Forgets the set-points (after a teleport).
    pub fn reset(&mut self) {
        self.v_set = 0.0;
        self.w_set = 0.0;
    }

    /// The body this drive moves.
    pub fn body(&self) -> &WheeledBody {
        &self.body
    }

    /// Advances the set-points toward the command `(v, ω)` by one step of `dt` and returns the
    /// wrench for that step.
    pub fn wrench(&mut self, cmd: (f32, f32), s: &DriveState, dt: f32) -> Wrench {
        let b = &self.body;
        let v_cmd = cmd.0.clamp(-b.max_lin_vel, b.max_lin_vel);
        let w_cmd = cmd.1.clamp(-b.max_ang_vel, b.max_ang_vel);
        let a = (v_cmd - self.v_set).clamp(-b.max_lin_acc * dt, b.max_lin_acc * dt);
        let alpha = (w_cmd - self.w_set).clamp(-b.max_ang_acc * dt, b.max_ang_acc * dt);
        self.v_set += a;
        self.w_set += alpha;

        let fx = b.mass * (a / dt + (self.v_set - s.vx) / TAU);
        let fx = fx.clamp(-b.max_force, b.max_force);
        let tz = self.nominal_inertia * (alpha / dt + (self.w_set - s.wz) / TAU);
        let grip = s.friction * s.mass * G;
        let tz = tz.clamp(-b.max_torque, b.max_torque);
        let tz = tz.clamp(-grip * 0.5 * b.width, grip * 0.5 * b.width);

        let fy = -s.mass * s.vy / dt;
        let total = fx.hypot(fy);
        let scale = if total > grip { grip / total } else { 1.0 };
        (fx * scale, fy * scale, tz)
    }
}
