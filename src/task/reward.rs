//! The expert's reward, r = r_task · exp(c_reg · r_reg) (paper §IV-A4), one small function per
//! term in the manner of legged_gym's `_reward_*`. Each term is per control step and scaled by
//! its length, so that the weights read as per-second rates.

use crate::config::RewardConfig;

/// What one control step left behind, as the reward sees it.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StepState {
    /// Distance to the goal after the step, m.
    pub distance: f32,
    /// The distance the goal reward measures, m: the remaining geodesic route with the route
    /// hint on, else `distance`.
    pub route_distance: f32,
    /// World-frame velocity of the base, m/s.
    pub velocity: (f32, f32),
    /// Yaw rate, rad/s.
    pub yaw_rate: f32,
    /// Unit vector of the base's heading in the world frame.
    pub heading: (f32, f32),
    /// Unit vector from the base toward the goal (zero at the goal): along the route with the
    /// route hint on, else the straight line.
    pub to_goal: (f32, f32),
    pub v_ref: f32,
    /// Seconds of the episode left after this step.
    pub time_left_s: f32,
    pub collided: bool,
    /// This step's and the last step's normalised commands, each component in [−1, 1].
    pub action: [f32; 2],
    pub last_action: [f32; 2],
    /// The success radius, m.
    pub tolerance: f32,
}

/// The terms of one step, before their weights.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Terms {
    pub goal: f32,
    pub exploration: f32,
    pub stall: f32,
    pub tracking: f32,
    pub collision: f32,
    pub smoothness: f32,
    /// On settling at the goal: the goal reward the rest of the episode would have paid.
    pub settled: f32,
}

/// Time-based goal reward (Rudin et al. 2022, eq. 1): (1/T_r) · 1/(1 + d²) during the last
/// T_r seconds, zero before; d is `route_distance`.
pub fn goal(s: &StepState, window_s: f32) -> f32 {
    if s.time_left_s < window_s {
        1.0 / (window_s * (1.0 + s.route_distance * s.route_distance))
    } else {
        0.0
    }
}

/// The goal reward (as a share of its weight) that resting at the current distance for the
/// rest of the episode would earn: paid at once when settling ends the episode early, so that
/// ending it costs nothing.
pub fn rest_of_goal(s: &StepState, window_s: f32) -> f32 {
    s.time_left_s.min(window_s) / (window_s * (1.0 + s.route_distance * s.route_distance))
}

/// Exploration bias (Rudin et al. 2022): the velocity towards the goal as a share of the
/// reference speed, clipped to [−1, 1].
pub fn exploration(s: &StepState) -> f32 {
    let toward = s.velocity.0 * s.to_goal.0 + s.velocity.1 * s.to_goal.1;
    (toward / s.v_ref.max(1e-3)).clamp(-1.0, 1.0)
}

fn speed(s: &StepState) -> f32 {
    s.velocity.0.hypot(s.velocity.1)
}

/// Stall penalty (Rudin et al. 2022): 1 while slower than 0.1 m/s and turning slower than
/// 0.25 rad/s away from the goal. Rudin's legged robots turn while they walk; a wheeled robot
/// that turns on the spot toward its route is not stalled, and penalising it made the policy
/// drive wide arcs instead.
pub fn stall(s: &StepState) -> f32 {
    (speed(s) < 0.1 && s.yaw_rate.abs() < 0.25 && s.distance > s.tolerance) as u8 as f32
}

/// Tracking of the reference speed, |(|v| − v*)|/v_ref + c·|ω|, where the target speed
/// v* = v_ref · min(1, d / 2d_tol) · max(0, cos θ) ramps down to zero at the goal and with
/// the angle θ between the heading and `to_goal`, and the closeness c = 1 − min(1, d / 2d_tol)
/// asks for no turning at the goal: the robot should come to rest there. Without the cos θ
/// factor, slowing down to turn cost as much as stopping, and the policy drove wide arcs
/// and spiralled into its goals. The absolute value (not a square) keeps pulling small
/// residual speeds to zero.
pub fn tracking(s: &StepState) -> f32 {
    let v_ref = s.v_ref.max(1e-3);
    let ramp = (s.distance / (2.0 * s.tolerance)).min(1.0);
    let facing = (s.heading.0 * s.to_goal.0 + s.heading.1 * s.to_goal.1).max(0.0);
    (speed(s) - v_ref * ramp * facing).abs() / v_ref + (1.0 - ramp) * s.yaw_rate.abs()
}

/// Collision penalty: 1 while touching an obstacle.
pub fn collision(s: &StepState) -> f32 {
    s.collided as u8 as f32
}

/// Smoothness penalty: ‖a_t − a_{t−1}‖² of the normalised command.
pub fn smoothness(s: &StepState) -> f32 {
    let d0 = s.action[0] - s.last_action[0];
    let d1 = s.action[1] - s.last_action[1];
    d0 * d0 + d1 * d1
}

impl Terms {
    pub fn of(s: &StepState, cfg: &RewardConfig) -> Self {
        Terms {
            goal: goal(s, cfg.goal_window_s),
            exploration: exploration(s),
            stall: stall(s),
            tracking: tracking(s),
            collision: collision(s),
            smoothness: smoothness(s),
            settled: 0.0,
        }
    }

    /// r = r_task · exp(c_reg · r_reg) for r_task > 0 (the penalties scale a positive reward
    /// down, Ji et al. 2022); a negative r_task is returned as it is. `explore` switches the
    /// exploration bias on; `dt` is the control step.
    pub fn reward(&self, cfg: &RewardConfig, explore: bool, dt: f32) -> f32 {
        let explore = if explore { cfg.exploration } else { 0.0 };
        let r_task = dt
            * (cfg.goal * self.goal + explore * self.exploration - cfg.stall * self.stall)
            + cfg.goal * self.settled;
        let r_reg = -dt
            * (cfg.tracking * self.tracking
                + cfg.collision * self.collision
                + cfg.smoothness * self.smoothness);
        if r_task > 0.0 {
            r_task * (cfg.c_reg * r_reg).exp()
        } else {
            r_task
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::WheelConfig;

    fn state() -> StepState {
        StepState {
            distance: 3.0,
            route_distance: 3.0,
            velocity: (0.6, 0.0),
            heading: (1.0, 0.0),
            to_goal: (1.0, 0.0),
            v_ref: 0.6,
            time_left_s: 10.0,
            tolerance: 0.5,
            ..StepState::default()
        }
    }

    #[test]
    fn goal_reward_pays_only_in_the_last_window_and_sums_to_its_weight() {
        let mut cfg = WheelConfig::shipped().reward;
        cfg.goal_window_s = 1.0;
        let dt = 0.02;
        let mut s = state();
        assert_eq!(goal(&s, 1.0), 0.0);
        s.distance = 0.0;
        s.route_distance = 0.0;
        s.velocity = (0.0, 0.0);
        let total: f32 = (0..50)
            .map(|k| {
                s.time_left_s = 1.0 - dt * (k + 1) as f32 + 1e-4;
                Terms::of(&s, &cfg).reward(&cfg, false, dt)
            })
            .sum();
        assert!((total - cfg.goal).abs() < 0.05 * cfg.goal, "{total}");
    }

    #[test]
    fn settling_pays_what_resting_to_the_end_would() {
        let cfg = WheelConfig::shipped().reward;
        let dt = 0.02;
        let mut s = state();
        s.distance = 0.2;
        s.route_distance = 0.2;
        s.velocity = (0.0, 0.0);
        s.time_left_s = 6.0;
        let per_step = Terms::of(&s, &cfg).reward(&cfg, false, dt);
        let mut terms = Terms::of(&s, &cfg);
        terms.settled = rest_of_goal(&s, cfg.goal_window_s);
        let lump = terms.reward(&cfg, false, dt) - per_step;
        let stayed = per_step * 6.0 / dt;
        assert!((lump - stayed).abs() < 1e-3 * stayed, "{lump} vs {stayed}");
    }

    #[test]
    fn exploration_and_stall_follow_the_motion() {
        let mut s = state();
        assert_eq!(exploration(&s), 1.0);
        s.velocity = (-0.3, 0.0);
        assert_eq!(exploration(&s), -0.5);
        assert_eq!(stall(&s), 0.0);
        s.velocity = (0.05, 0.0);
        assert_eq!(stall(&s), 1.0);
        s.yaw_rate = 1.0;
        assert_eq!(stall(&s), 0.0, "turning on the spot");
        s.yaw_rate = 0.0;
        s.distance = 0.2;
        assert_eq!(stall(&s), 0.0);
    }

    #[test]
    fn penalties_shrink_a_positive_reward_and_never_flip_its_sign() {
        let cfg = WheelConfig::shipped().reward;
        let s = state();
        let clean = Terms::of(&s, &cfg).reward(&cfg, true, 0.02);
        let mut hit = s;
        hit.collided = true;
        hit.action = [1.0, -1.0];
        let penalised = Terms::of(&hit, &cfg).reward(&cfg, true, 0.02);
        assert!(clean > 0.0 && penalised > 0.0 && penalised < clean);
        let expected = clean * (-cfg.c_reg * 0.02 * (cfg.collision + 2.0 * cfg.smoothness)).exp();
        assert!((penalised - expected).abs() < 1e-6);
        assert_eq!(tracking(&s), 0.0);
        let mut at_goal = s;
        at_goal.distance = 0.0;
        at_goal.velocity = (0.0, 0.0);
        assert_eq!(tracking(&at_goal), 0.0);
        at_goal.yaw_rate = 0.5;
        assert_eq!(tracking(&at_goal), 0.5);
        at_goal.velocity = (0.3, 0.0);
        assert!((tracking(&at_goal) - 1.0).abs() < 1e-6);
        let mut away = s;
        away.heading = (-1.0, 0.0);
        away.velocity = (0.0, 0.0);
        assert_eq!(
            tracking(&away),
            0.0,
            "turning toward the route costs no speed"
        );
        away.heading = (0.5, 0.75f32.sqrt());
        away.velocity = (0.15, 0.75f32.sqrt() * 0.3);
        assert!(
            tracking(&away).abs() < 1e-6,
            "half speed at 60 degrees off the route"
        );
        let mut near = s;
        near.distance = 0.5;
        near.velocity = (0.3, 0.0);
        assert!(
            tracking(&near).abs() < 1e-6,
            "half speed half-way in the ramp"
        );
    }
}
