//! The Dynamic Window Approach (Fox, Burgard & Thrun, "The dynamic window approach to collision
//! avoidance", IEEE RAM 1997), in the form move_base's local planner made familiar: every
//! `period_s` it samples (v, ω) in the window the accelerations reach within one period,
//! simulates each as a circular arc, drops arcs that would collide (or could not brake before an
//! obstacle), and takes the best of α·heading + β·clearance + γ·velocity + δ·progress.
//!
//! It sees only the unified rays, the goal in the base frame and its measured (v, ω), and keeps
//! the rays in an obstacle map placed by its own odometry. The window is centred on the
//! measured (v, ω), as Fox et al. have it, except on a walked body (`Embodiment::walked`), whose
//! gait tracks the commands: there it is centred on the (v, ω) last commanded, since a walking
//! base's measured speed swings with each step and drops at every riser it climbs while the
//! gait pushes on, and a window around it closed to a standstill at the first step of a stair
//! (README, "The modular baseline's window"). As in move_base, a global planner
//! (A* on that map, obstacles inflated by the robot's radius, unseen cells free) routes around
//! what has been seen, and the window's heading and progress terms aim at a look-ahead point on
//! that route, so the planner does not stall in front of an obstacle between it and the goal.

use super::costmap::Costmap;
use super::{wrap_angle, Embodiment, Policy};
use crate::config::DwaConfig;
use crate::obs::{ray_directions, SensorLayout, RAYS, RAY_MAX};
use rayon::prelude::*;
use std::f32::consts::PI;

/// One env's planner state.
struct State {
    robot: Embodiment,
    map: Costmap,
    /// Odometry pose, integrated from the measured velocity.
    pose: (f32, f32, f32),
    command: (f32, f32),
    since_plan: f32,
    since_route: f32,
    points: Vec<(f32, f32)>,
    /// The global route to the goal on the obstacle map, in odometry coordinates.
    route: Vec<(f32, f32)>,
}

/// The DWA baseline for a batch of envs.
pub struct Dwa {
    cfg: DwaConfig,
    control_dt: f32,
    states: Vec<State>,
}

impl Dwa {
    pub fn new(cfg: DwaConfig) -> Self {
        Dwa {
            cfg,
            control_dt: 0.02,
            states: Vec::new(),
        }
    }
}

impl Policy for Dwa {
    fn name(&self) -> String {
        "dwa".into()
    }

    fn reset(&mut self, robots: &[Embodiment], control_dt: f32) {
        self.control_dt = control_dt;
        self.states = robots
            .iter()
            .map(|r| State {
                robot: r.clone(),
                map: Costmap::new(self.cfg.map_cell_m),
                pose: (0.0, 0.0, 0.0),
                command: (0.0, 0.0),
                since_plan: f32::INFINITY,
                since_route: f32::INFINITY,
                points: Vec::new(),
                route: Vec::new(),
            })
            .collect();
    }

    fn act(&mut self, layout: &SensorLayout, obs: &[f32], live: &[bool], actions: &mut [f32]) {
        let (cfg, dt) = (&self.cfg, self.control_dt);
        self.states
            .par_iter_mut()
            .zip(obs.par_chunks(layout.len))
            .zip(live.par_iter())
            .zip(actions.par_chunks_mut(2))
            .for_each(|(((s, row), &live), a)| {
                if !live {
                    return;
                }
                let (v, w) = s.step(cfg, layout, row, dt);
                a[0] = v;
                a[1] = w;
            });
    }
}

impl State {
    fn step(&mut self, cfg: &DwaConfig, l: &SensorLayout, row: &[f32], dt: f32) -> (f32, f32) {
        let (v, w) = (row[l.proprio.start], row[l.proprio.start + 1]);
        let (x, y, th) = self.pose;
        let mid = th + 0.5 * w * dt;
        self.pose = (
            x + v * dt * mid.cos(),
            y + v * dt * mid.sin(),
            wrap_angle(th + w * dt),
        );
        self.since_plan += dt;
        self.since_route += dt;
        if self.since_plan + 1e-6 < cfg.period_s {
            return self.command;
        }
        self.since_plan = 0.0;
        self.map_rays(&row[l.rays.clone()]);
        let (x, y, th) = self.pose;
        let (gx, gy) = (row[l.goal.start], row[l.goal.start + 1]);
        let goal = (
            x + th.cos() * gx - th.sin() * gy,
            y + th.sin() * gx + th.cos() * gy,
        );
        if gx.hypot(gy) < cfg.goal_stop_m {
            self.command = (0.0, 0.0);
            return self.command;
        }
        if self.since_route >= cfg.route_period_s || self.route.is_empty() {
            self.since_route = 0.0;
            let b = &self.robot.body;
            let (lethal, inflated) = (b.inscribed_radius(), b.radius() + cfg.safety_margin_m);
            self.route = self
                .map
                .global_path((x, y), goal, lethal, inflated, cfg.route_window_m)
                .unwrap_or_else(|| vec![goal]);
        }
        let carrot = self.carrot(cfg.lookahead_m, goal);
        let current = if self.robot.walked {
            self.command
        } else {
            (v, w)
        };
        self.command = self.plan(cfg, current, carrot, row[l.v_ref]);
        self.command
    }

    /// The point of the route `lookahead` ahead of the robot (the goal near its end).
    fn carrot(&self, lookahead: f32, goal: (f32, f32)) -> (f32, f32) {
        let (x, y, _) = self.pose;
        let d = |p: &(f32, f32)| (p.0 - x).hypot(p.1 - y);
        let nearest = (0..self.route.len())
            .min_by(|&a, &b| d(&self.route[a]).total_cmp(&d(&self.route[b])))
            .unwrap_or(0);
        self.route[nearest..]
            .iter()
            .find(|p| d(p) >= lookahead)
            .copied()
            .unwrap_or(goal)
    }

    /// Adds the current rays to the obstacle map.
    fn map_rays(&mut self, rays: &[f32]) {
        let (x, y, th) = self.pose;
        let (s, c) = th.sin_cos();
        let (ox, oy) = self.robot.ray_origin;
        let origin = (x + c * ox - s * oy, y + s * ox + c * oy);
        for (&d, &(cb, sb)) in rays.iter().zip(ray_directions()).take(RAYS) {
            let dir = (c * cb - s * sb, s * cb + c * sb);
            self.map.ray(origin, dir, d, d < RAY_MAX);
        }
    }

    /// The best admissible (v, ω) in the dynamic window toward `goal` (the route's look-ahead
    /// point), or a turn toward it in place when none is admissible.
    fn plan(
        &mut self,
        cfg: &DwaConfig,
        (v0, w0): (f32, f32),
        goal: (f32, f32),
        v_ref: f32,
    ) -> (f32, f32) {
        let b = &self.robot.body;
        let (x, y, th) = self.pose;
        self.points.clear();
        self.map
            .obstacles_near((x, y), cfg.map_range_m, &mut self.points);
        let radius = b.radius() + cfg.safety_margin_m;
        let v_cap = b.max_lin_vel.min(v_ref.max(0.05));
        let dv = b.max_lin_acc * cfg.period_s;
        let dw = b.max_ang_acc * cfg.period_s;
        let (v_lo, v_hi) = ((v0 - dv).max(0.0), (v0 + dv).min(v_cap));
        let (w_lo, w_hi) = ((w0 - dw).max(-b.max_ang_vel), (w0 + dw).min(b.max_ang_vel));
        let d0 = (goal.0 - x).hypot(goal.1 - y);
        let mut best = None;
        let mut best_score = f32::NEG_INFINITY;
        for i in 0..cfg.v_samples {
            let v = v_lo + (v_hi - v_lo).max(0.0) * i as f32 / (cfg.v_samples - 1) as f32;
            // Long enough to brake to a stop within the simulated arc (Fox's admissibility).
            let horizon = cfg.sim_time_s.max(v / b.max_lin_acc + cfg.sim_dt_s);
            for j in 0..cfg.w_samples {
                let w = w_lo + (w_hi - w_lo).max(0.0) * j as f32 / (cfg.w_samples - 1) as f32;
                let Some((end, clearance)) = self.rollout(cfg, (x, y, th), (v, w), horizon, radius)
                else {
                    continue;
                };
                let to_goal = (goal.1 - end.1).atan2(goal.0 - end.0);
                let heading = 1.0 - wrap_angle(to_goal - end.2).abs() / PI;
                let clear = clearance.min(cfg.clearance_cap_m) / cfg.clearance_cap_m;
                let speed = v / v_cap;
                let gained = (d0 - (goal.0 - end.0).hypot(goal.1 - end.1)) / (v_cap * horizon);
                let score = cfg.heading_weight * heading
                    + cfg.clearance_weight * clear
                    + cfg.velocity_weight * speed
                    + cfg.progress_weight * gained;
                if score > best_score {
                    best_score = score;
                    best = Some((v, w));
                }
            }
        }
        best.unwrap_or_else(|| {
            let bearing = wrap_angle((goal.1 - y).atan2(goal.0 - x) - th);
            (0.0, bearing.signum() * b.max_ang_vel.min(w0.abs() + dw))
        })
    }

    /// Simulates the arc `(v, ω)` from `pose`: its end pose and the smallest clearance along
    /// it, or `None` when the footprint circle of `radius` would touch an obstacle.
    fn rollout(
        &self,
        cfg: &DwaConfig,
        (mut x, mut y, mut th): (f32, f32, f32),
        (v, w): (f32, f32),
        horizon: f32,
        radius: f32,
    ) -> Option<((f32, f32, f32), f32)> {
        let steps = (horizon / cfg.sim_dt_s).ceil() as usize;
        let mut clearance = f32::INFINITY;
        for _ in 0..steps {
            let mid = th + 0.5 * w * cfg.sim_dt_s;
            x += v * cfg.sim_dt_s * mid.cos();
            y += v * cfg.sim_dt_s * mid.sin();
            th += w * cfg.sim_dt_s;
            for &(px, py) in &self.points {
                let d = (px - x).hypot(py - y) - radius;
                if d <= 0.0 {
                    return None;
                }
                clearance = clearance.min(d);
            }
        }
        Some(((x, y, th), clearance))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::embodiment::{WheeledBody, WheeledShape};

    /// The commands of 1 s of planning toward a goal 5 m ahead in open space, at v_ref 0.8,
    /// while the base's measured (v, ω) stays zero (a gait stalled at a riser). In open space
    /// the shipped weights cruise at about 0.42 m/s, where the 1.5 s arc ends at the route's
    /// look-ahead point (0.6 m).
    fn commands_while_stalled(walked: bool) -> Vec<f32> {
        let body = WheeledBody::new(WheeledShape::Box, 15.0, 0.6, 0.4, 0.4, 1.0, 1.0, 1.0, 2.0);
        let mut dwa = Dwa::new(DwaConfig::shipped());
        let robot = Embodiment {
            body,
            ray_origin: (0.0, 0.0),
            walked,
        };
        dwa.reset(&[robot], 0.02);
        let l = SensorLayout::wheeled(0);
        let mut row = vec![0.0; l.len];
        row[l.goal.start] = 5.0;
        row[l.v_ref] = 0.8;
        row[l.rays.clone()].fill(RAY_MAX);
        let mut a = [0.0; 2];
        (0..50)
            .map(|_| {
                dwa.act(&l, &row, &[true], &mut a);
                a[0]
            })
            .collect()
    }

    #[test]
    fn a_walked_body_is_commanded_on_through_a_stall_and_a_driven_one_is_not() {
        let walked = commands_while_stalled(true);
        assert!(walked[49] >= 0.4, "walked: {walked:?}");
        let driven = commands_while_stalled(false);
        let top = driven.iter().cloned().fold(0.0, f32::max);
        assert!(top <= 0.1 + 1e-6, "driven: {driven:?}");
    }
}
