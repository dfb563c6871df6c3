//! The one `Policy` trait through which the evaluator (and later the trainers) drive a batch of
//! envs, and its kinds: for now the classical DWA baseline.

mod costmap;
mod dwa;

pub use dwa::Dwa;

use crate::embodiment::WheeledBody;
use crate::obs::SensorLayout;

/// What a policy may know about each env's robot: its body (limits, footprint) and where its
/// rays start in the base frame (the camera's horizontal position).
#[derive(Clone, Debug)]
pub struct Embodiment {
    pub body: WheeledBody,
    pub ray_origin: (f32, f32),
}

/// Observation rows in, one command `(v, ω)` per env out.
pub trait Policy: Send {
    /// How reports name it.
    fn name(&self) -> String;
    /// Forgets all state: a new batch of envs with these robots, stepped every `control_dt`.
    fn reset(&mut self, robots: &[Embodiment], control_dt: f32);
    /// Writes the commands for every env whose `live` flag is set; `obs` holds one row per env
    /// in `layout`.
    fn act(&mut self, layout: &SensorLayout, obs: &[f32], live: &[bool], actions: &mut [f32]);
}
