//! Differential-drive wheeled bodies: a box or an upright cylinder with velocity, acceleration
//! and motor limits.

use super::{log_uniform, uniform};
use crate::config::WheeledRanges;
use rand::Rng;
use serde::{Deserialize, Serialize};

/// The base's collision shape.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum WheeledShape {
    Box,
    /// An upright cylinder whose diameter is the body's length (and width).
    Cylinder,
}

/// One wheeled body. The base frame is REP 103: x forward, y left, z up, origin on the floor
/// under the centre of the base.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct WheeledBody {
    pub shape: WheeledShape,
    /// kg
    pub mass: f32,
    /// Extent along x, m.
    pub length: f32,
    /// Extent along y, m (equal to `length` for a cylinder).
    pub width: f32,
    /// m
    pub height: f32,
    /// Speed limits of the velocity controller, m/s and rad/s.
    pub max_lin_vel: f32,
    pub max_ang_vel: f32,
    /// Acceleration limits of the velocity controller, m/s² and rad/s².
    pub max_lin_acc: f32,
    pub max_ang_acc: f32,
    /// Motor limits: the largest forward force and yaw torque the drive produces, N and N·m.
    pub max_force: f32,
    pub max_torque: f32,
}

impl WheeledBody {
    /// Builds a body whose motors are sized to give exactly its rated accelerations at its own
    /// mass: added mass (domain randomisation) then makes it respond more slowly.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        shape: WheeledShape,
        mass: f32,
        length: f32,
        width: f32,
        height: f32,
        max_lin_vel: f32,
        max_ang_vel: f32,
        max_lin_acc: f32,
        max_ang_acc: f32,
    ) -> Self {
        let width = if shape == WheeledShape::Cylinder {
            length
        } else {
            width
        };
        let mut body = WheeledBody {
            shape,
            mass,
            length,
            width,
            height,
            max_lin_vel,
            max_ang_vel,
            max_lin_acc,
            max_ang_acc,
            max_force: 0.0,
            max_torque: 0.0,
        };
        body.max_force = mass * max_lin_acc;
        body.max_torque = body.yaw_inertia(mass) * max_ang_acc;
        body
    }

    /// A random body of the training distribution.
    pub fn sample(ranges: &WheeledRanges, rng: &mut impl Rng) -> Self {
        let shape = if rng.random::<f32>() < ranges.cylinder_prob {
            WheeledShape::Cylinder
        } else {
            WheeledShape::Box
        };
        let mass = log_uniform(rng, ranges.mass);
        let length = uniform(rng, ranges.length);
        let width = uniform(rng, ranges.width);
        let height = uniform(rng, ranges.height);
        let max_lin_vel = uniform(rng, ranges.max_lin_vel);
        let max_ang_vel = uniform(rng, ranges.max_ang_vel);
        let max_lin_acc = log_uniform(rng, ranges.max_lin_acc);
        let max_ang_acc = log_uniform(rng, ranges.max_ang_acc);
        WheeledBody::new(
            shape,
            mass,
            length,
            width,
            height,
            max_lin_vel,
            max_ang_vel,
            max_lin_acc,
            max_ang_acc,
        )
    }

    /// o_embod of the expert's observation: mass and the base's length, width and height.
    pub fn features(&self) -> [f32; 4] {
        [self.mass, self.length, self.width, self.height]
    }

    /// The privileged limits the expert may observe (`sensors.body_limits`): top speed (m/s),
    /// top yaw rate (rad/s) and the two rated accelerations (m/s², rad/s²).
    pub fn limits(&self) -> [f32; 4] {
        [
            self.max_lin_vel,
            self.max_ang_vel,
            self.max_lin_acc,
            self.max_ang_acc,
        ]
    }

    /// Radius of the smallest vertical cylinder around the base, m.
    pub fn radius(&self) -> f32 {
        match self.shape {
            WheeledShape::Box => 0.5 * self.length.hypot(self.width),
            WheeledShape::Cylinder => 0.5 * self.length,
        }
    }

    /// Radius of the largest vertical cylinder inside the base, m.
    pub fn inscribed_radius(&self) -> f32 {
        0.5 * self.length.min(self.width)
    }

    /// Moment of inertia about the vertical axis of a solid base of `mass`, kg·m².
    pub fn yaw_inertia(&self, mass: f32) -> f32 {
        match self.shape {
            WheeledShape::Box => mass * (self.length.powi(2) + self.width.powi(2)) / 12.0,
            WheeledShape::Cylinder => mass * (0.5 * self.length).powi(2) / 2.0,
        }
    }
}
