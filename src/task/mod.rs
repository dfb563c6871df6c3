//! The navigation task: an episode's goal and reference speed, when it ends, its reward and
//! the curriculum between levels.

pub mod curriculum;
pub mod reward;

use crate::config::TaskConfig;
use crate::embodiment::uniform;
use crate::terrain::Subfield;
use rand::Rng;

/// One episode's task.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Episode {
    pub start: (f32, f32),
    pub goal: (f32, f32),
    /// Reference speed, m/s, at most the body's top speed.
    pub v_ref: f32,
    /// Control steps taken so far.
    pub step: u32,
}

/// How a control step left the episode.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Outcome {
    #[default]
    Running,
    /// The time limit T was reached: a truncation, not a failure in itself.
    TimeOut,
    /// The body left its subfield.
    OutOfBounds,
    /// Training only: the body rested at the goal for `SETTLE_STEPS`, which ends the episode as
    /// it ends an evaluation trial.
    Settled,
}

/// A trial (and a training episode) ends once the robot has rested this many control steps
/// (1 s) at the goal.
pub const SETTLE_STEPS: u32 = 50;

/// Whether a robot `distance` from its goal with forward speed `v` and yaw rate `w` rests at
/// the goal: within `tolerance`, below 0.05 m/s and 0.05 rad/s.
pub fn at_rest(distance: f32, v: f32, w: f32, tolerance: f32) -> bool {
    distance <= tolerance && v.abs() < 0.05 && w.abs() < 0.05
}

impl Episode {
    /// A new episode on `subfield` from `start`, for a body of top speed `max_speed`.
    pub fn sample(
        cfg: &TaskConfig,
        subfield: &Subfield,
        start: (f32, f32),
        max_speed: f32,
        rng: &mut impl Rng,
    ) -> Self {
        let goal = subfield.sample_goal(start, cfg.goal_distance, rng);
        let v_ref = uniform(rng, cfg.ref_speed).min(max_speed);
        Episode {
            start,
            goal,
            v_ref,
            step: 0,
        }
    }

    /// The goal in the base frame of a body at `(x, y)` facing `yaw`.
    pub fn goal_in_base(&self, (x, y, yaw): (f32, f32, f32)) -> (f32, f32) {
        let (dx, dy) = (self.goal.0 - x, self.goal.1 - y);
        let (s, c) = yaw.sin_cos();
        (c * dx + s * dy, -s * dx + c * dy)
    }

    /// Distance from `(x, y)` to the goal, m.
    pub fn distance_to_goal(&self, (x, y): (f32, f32)) -> f32 {
        (self.goal.0 - x).hypot(self.goal.1 - y)
    }

    /// λ_t = 1 − t/T, the remaining share of the episode (time-based navigation, Rudin 2022).
    pub fn time_left(&self, max_steps: u32) -> f32 {
        1.0 - self.step as f32 / max_steps as f32
    }

    /// Whether the episode ends after its current step.
    pub fn outcome(&self, subfield: &Subfield, (x, y): (f32, f32), max_steps: u32) -> Outcome {
        if !subfield.contains(x, y) {
            Outcome::OutOfBounds
        } else if self.step >= max_steps {
            Outcome::TimeOut
        } else {
            Outcome::Running
        }
    }
}
