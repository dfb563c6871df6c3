//! A robot's sidecar TOML (`assets/robots/NAME.toml`, or `--robot-config`): what its URDF does
//! not hold — velocity and acceleration limits, where the simulated camera sits, and its own
//! camera.

use super::{Check, Validate};
use serde::{Deserialize, Serialize};

#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RobotConfig {
    pub limits: Limits,
    pub camera: MountConfig,
    pub native_camera: Option<NativeCamera>,
}

#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Limits {
    pub max_lin_vel: f32,
    pub max_ang_vel: f32,
    pub max_lin_acc: f32,
    pub max_ang_acc: f32,
}

/// A camera's pose in the base frame (origin on the floor under the base's centre).
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct MountConfig {
    pub x: f32,
    pub y: f32,
    pub z: f32,
    pub pitch_deg: f32,
}

/// The robot's own depth camera, mounted where `camera` says but for its pitch.
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct NativeCamera {
    pub name: String,
    pub width: usize,
    pub height: usize,
    pub hfov_deg: f32,
    pub pitch_deg: f32,
    pub min_range: f32,
    pub max_range: f32,
}

/// A quadruped's sidecar TOML: what its URDF does not hold.
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct QuadrupedSidecar {
    pub layout: crate::embodiment::LegLayout,
    /// Joint angles FL, FR, RL, RR × (hip, thigh, calf), rad.
    pub default_pose: [f32; 12],
    pub kp: f32,
    pub kd: f32,
    pub action_scale: f32,
    /// The simulated front depth camera, in the base frame (origin at the base link).
    pub camera: MountConfig,
}

impl Validate for QuadrupedSidecar {
    fn validate(&self, c: &mut Check) {
        for (i, &q) in self.default_pose.iter().enumerate() {
            c.within(&format!("default_pose[{i}]"), q, -6.3, 6.3);
        }
        c.within("kp", self.kp, 0.1, 2000.0);
        c.within("kd", self.kd, 0.0, 200.0);
        c.within("action_scale", self.action_scale, 0.01, 2.0);
        let m = &self.camera;
        c.within("camera.x", m.x, -5.0, 5.0);
        c.within("camera.y", m.y, -5.0, 5.0);
        c.within("camera.z", m.z, -2.0, 5.0);
        c.within("camera.pitch_deg", m.pitch_deg, -45.0, 90.0);
    }
}

impl RobotConfig {
    /// Limits and mount for a URDF given without a sidecar: a cautious 1 m/s robot with the
    /// simulated camera on top of its front edge (`length`, `height` of its footprint).
    pub fn default_for(length: f32, height: f32) -> Self {
        RobotConfig {
            limits: Limits {
                max_lin_vel: 1.0,
                max_ang_vel: 2.0,
                max_lin_acc: 1.0,
                max_ang_acc: 3.0,
            },
            camera: MountConfig {
                x: 0.5 * length - 0.03,
                y: 0.0,
                z: height + 0.02,
                pitch_deg: 10.0,
            },
            native_camera: None,
        }
    }
}

impl Validate for RobotConfig {
    fn validate(&self, c: &mut Check) {
        let l = &self.limits;
        c.within("limits.max_lin_vel", l.max_lin_vel, 0.01, 20.0);
        c.within("limits.max_ang_vel", l.max_ang_vel, 0.01, 50.0);
        c.within("limits.max_lin_acc", l.max_lin_acc, 0.01, 200.0);
        c.within("limits.max_ang_acc", l.max_ang_acc, 0.01, 500.0);
        let m = &self.camera;
        c.within("camera.x", m.x, -5.0, 5.0);
        c.within("camera.y", m.y, -5.0, 5.0);
        c.within("camera.z", m.z, 0.0, 5.0);
        c.within("camera.pitch_deg", m.pitch_deg, -45.0, 90.0);
        if let Some(n) = &self.native_camera {
            c.within("native_camera.width", n.width, 8, 4096);
            c.within("native_camera.height", n.height, 4, 4096);
            c.within("native_camera.hfov_deg", n.hfov_deg, 10.0, 170.0);
            c.within("native_camera.pitch_deg", n.pitch_deg, -45.0, 90.0);
            c.within("native_camera.min_range", n.min_range, 0.0, 5.0);
            c.within("native_camera.max_range", n.max_range, 1.0, 100.0);
        }
    }
}
