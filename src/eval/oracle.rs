//! `--policy oracle`: the ceiling of the protocol's layouts. It sees what no robot sees (the
//! true obstacle raster and its own true pose, from `Truth`) and drives the geodesic route of
//! SPL (`FreeMap::shortest_route`, with a little more clearance where that costs little) with
//! a pure-pursuit controller (Coulter 1992, "Implementation of the pure pursuit path tracking
//! algorithm") held to the body's limits:
//! - the look-ahead point lies `LOOKAHEAD_M + LOOKAHEAD_S · |v|` along the route (v the last
//!   command), but never past a waypoint where the route bends by more than `CORNER`: it stops
//!   there and turns on the spot rather than cut the corner of the obstacle the route bends
//!   round or swing out past it;
//! - it cruises at the episode's reference speed v_ref, slower where the arc's curvature κ
//!   would ask more than `TURN_SHARE` of the top yaw rate (v ≤ TURN_SHARE·ω_max/|κ|);
//! - it turns on the spot while the look-ahead point is more than `TURN_IN_PLACE` off its
//!   heading (the start's random heading, a bend), until it is within `ALIGNED`;
//! - it brakes (v ≤ √(2 a_b s)) for the goal and for the next bend, s the route to it and a_b
//!   `BRAKE_SHARE` of the deceleration the drive and the tyres allow; within `STOP_M` of the
//!   goal it commands 0 and rests (the trial ends after 1 s at rest);
//! - on a stall (see `STALL_S`) it backs up and replans with more clearance;
//! - each command moves from the last by at most the rated accelerations times dt;
//! - it replans from its true pose when it is more than `REPLAN_M` off its route.

use super::geodesic::{route_length, FreeMap};
use crate::embodiment::WheeledBody;
use crate::obs::SensorLayout;
use crate::physics::G;
use crate::policy::{wrap_angle, Embodiment, Policy, Truth};
use crate::terrain::Raster;
use rayon::prelude::*;

/// Clearances beyond the body's radius that routes keep, widest first, m: the raster is a
/// lower bound on the obstacles (cells a cell wide; a pyramid's foot, lower than the raster's
/// threshold, is not in it), ...
pub const MARGINS_M: [f32; 5] = [0.2, 0.15, 0.1, 0.05, 0.0];
/// ... and from the subfield's edges (the trial ends when the body's centre leaves it), m,
/// widest first; the first (margin, edge) pair is taken whose route is at most `DETOUR` times
/// the shortest, else the shortest route of any pair.
pub const EDGES_M: [f32; 2] = [0.15, 0.05];
pub const DETOUR: f32 = 1.1;
/// Moving less than `STALL_M` and turning less than `STALL_RAD` in `STALL_S` (pushing against
/// an obstacle the raster does not show) makes it back up for `BACKUP_S` at `BACKUP_SHARE` of
/// v_ref, and replan with `STALL_MARGIN_M` more clearance.
pub const STALL_M: f32 = 0.05;
pub const STALL_RAD: f32 = 0.2;
pub const STALL_S: f32 = 1.0;
pub const BACKUP_S: f32 = 1.0;
pub const BACKUP_SHARE: f32 = 0.5;
pub const STALL_MARGIN_M: f32 = 0.05;
/// Look-ahead distance: `LOOKAHEAD_M + LOOKAHEAD_S · |v|`, m, v the last command.
pub const LOOKAHEAD_M: f32 = 0.3;
pub const LOOKAHEAD_S: f32 = 0.5;
/// Bends of the route (rad) whose corner the look-ahead point does not cut, and that it stops
/// at to turn on the spot.
pub const CORNER: f32 = 0.3;
/// Share of the top yaw rate that pure pursuit's arcs may ask.
pub const TURN_SHARE: f32 = 0.8;
/// Heading errors that start and end a turn on the spot, rad.
pub const TURN_IN_PLACE: f32 = 0.3;
pub const ALIGNED: f32 = 0.1;
/// Share of the available deceleration that braking plans with.
pub const BRAKE_SHARE: f32 = 0.5;
/// Distance from the goal at which it stops, m (the tolerance is 0.5 m).
pub const STOP_M: f32 = 0.15;
/// Distance from a waypoint at which it counts as passed, m.
pub const REACHED_M: f32 = 0.05;
/// Distance off its route that makes it replan, m.
pub const REPLAN_M: f32 = 0.4;

/// One env's state.
struct Drive {
    body: WheeledBody,
    pose: (f32, f32, f32),
    goal: (f32, f32),
    /// Taut waypoints from where it last planned to the goal; empty until planned.
    route: Vec<(f32, f32)>,
    /// The route segment it is on (from `route[segment]` to `route[segment + 1]`).
    segment: usize,
    /// The last command, which the drive's set-point follows.
    command: (f32, f32),
    turning: bool,
    arrived: bool,
    /// Where it last made progress, and the time since, s.
    anchor: (f32, f32, f32),
    stalled_s: f32,
    /// Time left backing up, s, and the clearance its stalls have added, m.
    backing_s: f32,
    extra_m: f32,
}

/// The oracle for a batch of envs.
#[derive(Default)]
pub struct Oracle {
    control_dt: f32,
    drives: Vec<Drive>,
}

impl Oracle {
    pub fn new() -> Self {
        Self::default()
    }
}

impl Policy for Oracle {
    fn name(&self) -> String {
        "oracle".into()
    }

    fn reads_rays(&self) -> bool {
        false
    }

    fn reads_truth(&self) -> bool {
        true
    }

    fn reset(&mut self, robots: &[Embodiment], control_dt: f32) {
        self.control_dt = control_dt;
        self.drives = robots
            .iter()
            .map(|r| Drive {
                body: r.body.clone(),
                pose: (0.0, 0.0, 0.0),
                goal: (0.0, 0.0),
                route: Vec::new(),
                segment: 0,
                command: (0.0, 0.0),
                turning: false,
                arrived: false,
                anchor: (f32::NAN, f32::NAN, f32::NAN),
                stalled_s: 0.0,
                backing_s: 0.0,
                extra_m: 0.0,
            })
            .collect();
    }

    fn see(&mut self, truth: &Truth) {
        self.drives.par_iter_mut().enumerate().for_each(|(i, d)| {
            d.pose = truth.poses[i];
            d.goal = truth.goals[i];
            if d.route.is_empty() || d.off_route() > REPLAN_M {
                d.plan(truth.rasters[i]);
            }
        });
    }

    fn act(&mut self, layout: &SensorLayout, obs: &[f32], live: &[bool], actions: &mut [f32]) {
        let dt = self.control_dt;
        for (i, d) in self.drives.iter_mut().enumerate() {
            if live[i] {
                let (v, w) = d.step(obs[i * layout.len + layout.v_ref], dt);
                actions[2 * i] = v;
                actions[2 * i + 1] = w;
            }
        }
    }
}

fn dist(a: (f32, f32), b: (f32, f32)) -> f32 {
    (b.0 - a.0).hypot(b.1 - a.1)
}

fn lerp(a: (f32, f32), b: (f32, f32), t: f32) -> (f32, f32) {
    (a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1))
}

/// The point of segment `a`–`b` nearest `p`.
fn project(p: (f32, f32), a: (f32, f32), b: (f32, f32)) -> (f32, f32) {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let len2 = dx * dx + dy * dy;
    if len2 < 1e-12 {
        return b;
    }
    let t = ((p.0 - a.0) * dx + (p.1 - a.1) * dy) / len2;
    lerp(a, b, t.clamp(0.0, 1.0))
}

/// The angle the path `a`–`b`–`c` turns by at `b`, rad in [0, π].
fn bend(a: (f32, f32), b: (f32, f32), c: (f32, f32)) -> f32 {
    let h1 = (b.1 - a.1).atan2(b.0 - a.0);
    let h2 = (c.1 - b.1).atan2(c.0 - b.0);
    wrap_angle(h2 - h1).abs()
}

/// What lies ahead on the route from the robot's projection onto it.
struct Ahead {
    /// The look-ahead point.
    carrot: (f32, f32),
    /// Route left to the goal, m.
    remaining: f32,
    /// Route distance to the next bend sharper than `CORNER`, m.
    bend: Option<f32>,
}

impl Drive {
    fn position(&self) -> (f32, f32) {
        (self.pose.0, self.pose.1)
    }

    /// Plans on `raster` from the true pose (see `MARGINS_M`); on the bare radius (as SPL's ℓ)
    /// where no margin has a route, and the straight line to the goal where that has none.
    fn plan(&mut self, raster: &Raster) {
        let (from, r) = (self.position(), self.body.radius());
        self.segment = 0;
        let Some(shortest) = FreeMap::new(raster, r).shortest_route(from, self.goal) else {
            self.route = vec![from, self.goal];
            return;
        };
        let bound = DETOUR * route_length(&shortest);
        let mut fallback: Option<Vec<(f32, f32)>> = None;
        for edge in EDGES_M {
            for m in MARGINS_M {
                let route = FreeMap::new(raster, r + m + self.extra_m)
                    .off_edges(edge)
                    .shortest_route(from, self.goal);
                if let Some(route) = route {
                    if route_length(&route) <= bound {
                        self.route = route;
                        return;
                    }
                    if fallback
                        .as_ref()
                        .is_none_or(|n| route_length(n) > route_length(&route))
                    {
                        fallback = Some(route);
                    }
                }
            }
        }
        self.route = fallback.unwrap_or(shortest);
    }

    /// Distance from the route's current segment, m.
    fn off_route(&self) -> f32 {
        let p = self.position();
        dist(
            p,
            project(p, self.route[self.segment], self.route[self.segment + 1]),
        )
    }

    /// Moves `segment` on to the nearest of the next few segments (past the current one once
    /// within `REACHED_M` of its end); returns the robot's projection on it.
    fn advance(&mut self) -> (f32, f32) {
        let p = self.position();
        let last = self.route.len() - 2;
        if self.segment < last && dist(p, self.route[self.segment + 1]) < REACHED_M {
            self.segment += 1;
        }
        let on = |k: usize| project(p, self.route[k], self.route[k + 1]);
        self.segment = (self.segment..=(self.segment + 3).min(last))
            .min_by(|&a, &b| dist(p, on(a)).total_cmp(&dist(p, on(b))))
            .unwrap_or(self.segment);
        on(self.segment)
    }

    /// The route ahead of `from` (on segment `segment`) for a look-ahead of `lookahead`.
    fn ahead(&self, from: (f32, f32), lookahead: f32) -> Ahead {
        let mut ahead = Ahead {
            carrot: self.goal,
            remaining: 0.0,
            bend: None,
        };
        let mut carrot = None;
        let mut a = from;
        let rest = &self.route[self.segment + 1..];
        for (k, &b) in rest.iter().enumerate() {
            let len = dist(a, b);
            if carrot.is_none() && ahead.remaining + len >= lookahead {
                carrot = Some(lerp(a, b, (lookahead - ahead.remaining) / len.max(1e-6)));
            }
            ahead.remaining += len;
            let angle = rest.get(k + 1).map_or(0.0, |&c| bend(a, b, c));
            if angle > CORNER && ahead.bend.is_none() {
                ahead.bend = Some(ahead.remaining);
                carrot.get_or_insert(b);
            }
            a = b;
        }
        ahead.carrot = carrot.unwrap_or(self.goal);
        ahead
    }

    /// The decelerations, linear and angular, that braking plans with: `BRAKE_SHARE` of what
    /// the drive's rated accelerations and the tyres' grip (μ = 1) allow.
    fn braking(&self) -> (f32, f32) {
        let b = &self.body;
        let grip_w = G * b.mass * 0.5 * b.width / b.yaw_inertia(b.mass);
        (
            BRAKE_SHARE * b.max_lin_acc.min(G),
            BRAKE_SHARE * b.max_ang_acc.min(grip_w),
        )
    }

    /// The command it wants now toward the goal at cruise speed `v_ref` (none before it has
    /// seen the truth).
    fn target(&mut self, v_ref: f32) -> (f32, f32) {
        if self.route.is_empty() {
            return (0.0, 0.0);
        }
        let (a_v, a_w) = self.braking();
        let b = &self.body;
        let (max_v, max_w) = (b.max_lin_vel, b.max_ang_vel);
        let from = self.advance();
        let ahead = self.ahead(from, LOOKAHEAD_M + LOOKAHEAD_S * self.command.0.abs());
        let (x, y, yaw) = self.pose;
        let alpha = wrap_angle((ahead.carrot.1 - y).atan2(ahead.carrot.0 - x) - yaw);
        if self.turning && alpha.abs() < ALIGNED {
            self.turning = false;
        } else if !self.turning && alpha.abs() > TURN_IN_PLACE {
            self.turning = true;
        }
        if self.turning {
            let w = (2.0 * a_w * alpha.abs()).sqrt().min(max_w);
            return (0.0, w.copysign(alpha));
        }
        let brake = |s: f32, v_c: f32| (v_c * v_c + 2.0 * a_v * s.max(0.0)).sqrt();
        let to_route = dist((x, y), from);
        let mut v = v_ref
            .min(max_v)
            .min(brake(ahead.remaining + to_route - 0.5 * STOP_M, 0.0));
        if let Some(s) = ahead.bend {
            v = v.min(brake(s + to_route, 0.0));
        }
        let kappa = 2.0 * alpha.sin() / dist((x, y), ahead.carrot).max(1e-3);
        let v = v.min(TURN_SHARE * max_w / kappa.abs().max(1e-6));
        (v, kappa * v)
    }

    /// Whether it has stalled: less than `STALL_M` and `STALL_RAD` of progress in `STALL_S`.
    fn stalled(&mut self, dt: f32) -> bool {
        let (x, y, yaw) = self.pose;
        let (ax, ay, ayaw) = self.anchor;
        // NaN compares false: the first call anchors.
        if !((x - ax).hypot(y - ay) < STALL_M && wrap_angle(yaw - ayaw).abs() < STALL_RAD) {
            self.anchor = self.pose;
            self.stalled_s = 0.0;
        }
        self.stalled_s += dt;
        self.stalled_s >= STALL_S
    }

    /// One command toward the goal at cruise speed `v_ref`, `dt` after the last.
    fn step(&mut self, v_ref: f32, dt: f32) -> (f32, f32) {
        if dist(self.position(), self.goal) <= STOP_M {
            self.arrived = true;
        }
        let target = if self.arrived {
            (0.0, 0.0)
        } else if self.backing_s > 0.0 {
            self.backing_s -= dt;
            if self.backing_s <= 0.0 {
                self.route.clear();
            }
            (-BACKUP_SHARE * v_ref, 0.0)
        } else if self.stalled(dt) {
            self.backing_s = BACKUP_S;
            self.extra_m += STALL_MARGIN_M;
            self.anchor.0 = f32::NAN;
            (-BACKUP_SHARE * v_ref, 0.0)
        } else {
            self.target(v_ref)
        };
        let b = &self.body;
        let (v0, w0) = self.command;
        let v = v0 + (target.0 - v0).clamp(-b.max_lin_acc * dt, b.max_lin_acc * dt);
        let w = w0 + (target.1 - w0).clamp(-b.max_ang_acc * dt, b.max_ang_acc * dt);
        self.command = (
            v.clamp(-b.max_lin_vel, b.max_lin_vel),
            w.clamp(-b.max_ang_vel, b.max_ang_vel),
        );
        self.command
    }
}
