//! The navigation task: an episode's goal and reference speed, when it ends, its reward and
//! the curriculum between levels.

pub mod curriculum;
pub mod locomotion;
pub mod quad_nav;
pub mod reward;

use crate::config::TaskConfig;
use crate::embodiment::uniform;
use crate::policy::wrap_angle;
use crate::terrain::Subfield;
use rand::Rng;
use std::collections::BTreeMap;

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
    /// A quadruped fell: its base or a knee touched the ground, or its base tilted past 60°.
    Fell(Fall),
    /// Training only: the body rested at the goal for `SETTLE_STEPS`, which ends the episode as
    /// it ends an evaluation trial.
    Settled,
}

/// What felled a quadruped, the first of the checks that held (`env::quadruped`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Fall {
    /// Its base tilted past 60° from upright.
    Tilted,
    /// A corner of its base box reached the ground.
    Base,
    /// A knee (a thigh's end) reached the ground, the base upright and clear.
    Knee,
    /// Its world blew up (non-finite or runaway state), which the evaluation counts as a fall.
    BlownUp,
}

impl Fall {
    pub const ALL: [Fall; 4] = [Fall::Tilted, Fall::Base, Fall::Knee, Fall::BlownUp];

    /// How many of `falls` each cause felled, every cause listed.
    pub fn tally(falls: impl IntoIterator<Item = Option<Fall>>) -> BTreeMap<Fall, usize> {
        let mut counts: BTreeMap<Fall, usize> = Fall::ALL.iter().map(|&c| (c, 0)).collect();
        for f in falls.into_iter().flatten() {
            *counts.entry(f).or_default() += 1;
        }
        counts
    }

    pub fn name(self) -> &'static str {
        match self {
            Fall::Tilted => "tilted",
            Fall::Base => "base",
            Fall::Knee => "knee",
            Fall::BlownUp => "blown_up",
        }
    }
}

/// A trial (and a training episode) ends once the robot has rested this many control steps
/// (1 s) at the goal.
pub const SETTLE_STEPS: u32 = 50;

/// Whether a robot `distance` from its goal with forward speed `v` and yaw rate `w` rests at
/// the goal: within `tolerance`, below 0.05 m/s and 0.05 rad/s.
pub fn at_rest(distance: f32, v: f32, w: f32, tolerance: f32) -> bool {
    distance <= tolerance && v.abs() < REST_SPEED && w.abs() < REST_YAW_RATE
}

/// Whether a body that moved from pose `then` to `now` (each `(x, y, yaw)`) over `window_s`
/// seconds rested on average: its mean speed and mean yaw rate over the window below the
/// thresholds of `at_rest`. Training reads this, not the instantaneous speed, because the
/// exploration noise of a stochastic policy keeps the instantaneous speed above them while
/// its mean command rests; the noise averages out over the window.
pub fn rested_over(then: (f32, f32, f32), now: (f32, f32, f32), window_s: f32) -> bool {
    let moved = (now.0 - then.0).hypot(now.1 - then.1);
    let turned = wrap_angle(now.2 - then.2).abs();
    moved < REST_SPEED * window_s && turned < REST_YAW_RATE * window_s
}

/// The poses of a body's last `SETTLE_STEPS` control steps, to judge by `rested_over` whether
/// it rested over that window (1 s). Training episodes and evaluation trials keep one each.
#[derive(Clone, Copy, Debug)]
pub struct RestWindow {
    /// Indexed by the step count modulo `SETTLE_STEPS`.
    poses: [(f32, f32, f32); SETTLE_STEPS as usize],
    steps: u32,
}

impl RestWindow {
    /// A window that starts at `pose`, with no step recorded yet.
    pub fn new(pose: (f32, f32, f32)) -> Self {
        Self {
            poses: [pose; SETTLE_STEPS as usize],
            steps: 0,
        }
    }

    /// Records the pose after the next control step of `control_dt` seconds; whether the body
    /// rested (`rested_over`) over the `SETTLE_STEPS` steps that end with it. False until that
    /// many steps are recorded.
    pub fn push(&mut self, pose: (f32, f32, f32), control_dt: f32) -> bool {
        self.steps += 1;
        let k = self.steps as usize % SETTLE_STEPS as usize;
        let then = std::mem::replace(&mut self.poses[k], pose);
        self.steps >= SETTLE_STEPS && rested_over(then, pose, SETTLE_STEPS as f32 * control_dt)
    }
}

/// The speed, m/s, and yaw rate, rad/s, below which a body rests.
pub const REST_SPEED: f32 = 0.05;
pub const REST_YAW_RATE: f32 = 0.05;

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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn resting_over_a_window_is_judged_by_the_mean_motion() {
        let then = (1.0, 1.0, 3.1);
        // Jitter that returns near its start rests; a slow creep or a slow turn does not.
        assert!(rested_over(then, (1.03, 0.98, 3.12), 1.0));
        assert!(!rested_over(then, (1.06, 1.0, 3.1), 1.0));
        assert!(!rested_over(then, (1.0, 1.0, 3.16), 1.0));
        // Across ±π the turn is the short way round.
        assert!(rested_over(then, (1.0, 1.0, -3.16), 1.0));
        assert!((wrap_angle(3.0 * std::f32::consts::PI) + std::f32::consts::PI).abs() < 1e-5);
    }

    #[test]
    fn a_rest_window_judges_the_last_second_once_it_is_full() {
        let dt = 0.02;
        let mut still = RestWindow::new((2.0, 0.0, 0.0));
        for _ in 1..SETTLE_STEPS {
            assert!(!still.push((2.0, 0.0, 0.0), dt));
        }
        assert!(still.push((2.0, 0.0, 0.0), dt));
        // A body that walks 0.2 m/s, then stops, rests once it moved under 0.05 m over the last
        // second: 38 steps after its stop (0.2 m/s x 12 steps x 0.02 s = 0.048 m), and from then on.
        let mut walker = RestWindow::new((0.0, 0.0, 0.0));
        let mut x = 0.0;
        for _ in 0..100 {
            x += 0.2 * dt;
            assert!(!walker.push((x, 0.0, 0.0), dt));
        }
        let rests: Vec<bool> = (0..2 * SETTLE_STEPS)
            .map(|_| walker.push((x, 0.0, 0.0), dt))
            .collect();
        let first = rests.iter().position(|&r| r).unwrap();
        assert_eq!(first, 37);
        assert!(rests[first..].iter().all(|&r| r));
    }
}
