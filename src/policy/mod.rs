//! The one `Policy` trait through which the evaluator drives a batch of envs, and its kinds:
//! the classical DWA baseline, the PPO expert and Nav-ACT; and the quadrupeds' locomotion
//! policy, which turns a velocity command into joint targets. (The evaluator's oracle, which reads
//! the simulator's `Truth`, lives in `eval` beside the planner it shares with SPL.)

mod costmap;
mod dwa;
pub mod expert;
mod locomotion;
pub mod nav_act;
mod temporal_ensemble;

pub use dwa::Dwa;
pub use expert::Expert;
pub use locomotion::{expert_path, shipped_path, LocoPolicy, SHIPPED_EXPERT};
pub use nav_act::NavActPolicy;
pub use temporal_ensemble::TemporalEnsemble;

use crate::embodiment::WheeledBody;
use crate::obs::SensorLayout;
use crate::sensors::CameraSpec;
use crate::terrain::Raster;

/// What a policy may know about each env's robot: its body (limits, footprint), where its
/// rays start in the base frame (the camera's horizontal position), and whether a learned gait
/// walks its (v, ω) commands (a quadruped under a (v, ω) policy, `eval::legs`).
#[derive(Clone, Debug)]
pub struct Embodiment {
    pub body: WheeledBody,
    pub ray_origin: (f32, f32),
    pub walked: bool,
}

/// The angle in [−π, π) equal to `a` (modulo 2π).
pub fn wrap_angle(a: f32) -> f32 {
    use std::f32::consts::PI;
    (a + PI).rem_euclid(2.0 * PI) - PI
}

/// What the simulator knows and no robot sees: each env's obstacle raster and goal, and its
/// true pose `(x, y, yaw)` on that raster. The evaluator hands it over before every step to a
/// policy that `reads_truth`.
pub struct Truth<'a> {
    pub rasters: &'a [&'a Raster],
    pub goals: &'a [(f32, f32)],
    pub poses: &'a [(f32, f32, f32)],
}

/// One env's depth image (z-depth, m, 0 for no return, row-major) and the camera that took
/// it, for a policy that `reads_images`.
pub struct DepthImage<'a> {
    pub camera: &'a CameraSpec,
    pub depth: &'a [f32],
}

/// Observation rows in, one command `(v, ω)` per env out.
pub trait Policy: Send {
    /// How reports name it.
    fn name(&self) -> String;
    /// Whether it reads the rays (if not, the envs need not cast them).
    fn reads_rays(&self) -> bool {
        true
    }
    /// Whether it reads the simulator's `Truth` (only the evaluator's oracle does).
    fn reads_truth(&self) -> bool {
        false
    }
    /// The truth before the next `act`, for a policy that `reads_truth`.
    fn see(&mut self, _truth: &Truth) {}
    /// Whether it reads the envs' depth images themselves (a robot's runtime does), not only
    /// the rays converted from them.
    fn reads_images(&self) -> bool {
        false
    }
    /// Each env's image before the next `act` (none where its env renders none), for a
    /// policy that `reads_images`.
    fn see_images(&mut self, _images: &[Option<DepthImage>]) {}
    /// Forgets all state: a new batch of envs with these robots, stepped every `control_dt`.
    fn reset(&mut self, robots: &[Embodiment], control_dt: f32);
    /// Writes the commands for every env whose `live` flag is set; `obs` holds one row per env
    /// in `layout`.
    fn act(&mut self, layout: &SensorLayout, obs: &[f32], live: &[bool], actions: &mut [f32]);
}
