//! Why a trial ended as it did: one class per trial, from how it ended and the trace of its
//! last seconds (positions, heading, velocities and contacts, a sample every `SAMPLE_STEPS`
//! control steps).
//!
//! The classes, tested in this order (the first that holds wins):
//! - `out_of_bounds`: the body left its subfield.
//! - `fell`: a quadruped fell (base or knee on the ground, or its base tilted past 60°).
//! - `success_rested`: within the tolerance and at rest there for 1 s before the time-out
//!   (the trial ended early).
//! - `success_unrested`: within the tolerance at the time-out, never having rested 1 s.
//! - `arrived_left`: within the tolerance at some time, outside it at the time-out.
//!
//! The rest timed out without ever reaching the goal, and are told apart by their last seconds:
//! - `collision_stopped`: in contact with an obstacle on at least `CONTACT_SHARE` (half) of the
//!   control steps of the last `CONTACT_S` (3 s).
//! - `circling`: over the last `CIRCLING_S` (10 s) it drove at least `CIRCLING_PATH_M` (1 m),
//!   its net displacement was at most `CIRCLING_RATIO` (a quarter) of that path, and its
//!   heading turned at least one full turn net in one direction.
//! - `oscillating`: a net displacement under `STUCK_DISPLACEMENT_M` (0.5 m) over the last
//!   `STUCK_S` (5 s), with at least `REVERSALS` (4) sign changes of its forward velocity (each
//!   side beyond ±`V_MOVING`, 0.05 m/s) or of its yaw rate (beyond ±`W_TURNING`, 0.2 rad/s):
//!   back and forth in front of an obstacle.
//! - `stuck`: a net displacement under `STUCK_DISPLACEMENT_M` over the last `STUCK_S`,
//!   otherwise: stopped (or turning on the spot) in a pocket.
//! - `wandering`: none of the above: still moving somewhere when the time ran out.
//!
//! Velocities are the body's true ones, sampled every `SAMPLE_STEPS` (5) control steps.

use crate::policy::wrap_angle;
use serde::Serialize;
use std::collections::VecDeque;
use std::f32::consts::TAU;

/// Control steps per trace sample (0.1 s at 0.02 s a step).
pub const SAMPLE_STEPS: u32 = 5;
/// Window and share of contact steps for `collision_stopped`.
pub const CONTACT_S: f32 = 3.0;
pub const CONTACT_SHARE: f32 = 0.5;
/// Window, least path and largest displacement-to-path ratio for `circling`.
pub const CIRCLING_S: f32 = 10.0;
pub const CIRCLING_PATH_M: f32 = 1.0;
pub const CIRCLING_RATIO: f32 = 0.25;
/// Window and largest net displacement for `stuck` and `oscillating`, m.
pub const STUCK_S: f32 = 5.0;
pub const STUCK_DISPLACEMENT_M: f32 = 0.5;
/// Sign changes that make `oscillating`, and the speeds a sign needs to count, m/s and rad/s.
pub const REVERSALS: usize = 4;
pub const V_MOVING: f32 = 0.05;
pub const W_TURNING: f32 = 0.2;

/// A trial's class (see the module's doc for the definitions).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum TrialClass {
    SuccessRested,
    SuccessUnrested,
    ArrivedLeft,
    CollisionStopped,
    Stuck,
    Circling,
    Oscillating,
    #[default]
    Wandering,
    OutOfBounds,
    Fell,
}

impl TrialClass {
    /// Every class, in the report's column order.
    pub const ALL: [TrialClass; 10] = [
        TrialClass::SuccessRested,
        TrialClass::SuccessUnrested,
        TrialClass::ArrivedLeft,
        TrialClass::CollisionStopped,
        TrialClass::Stuck,
        TrialClass::Circling,
        TrialClass::Oscillating,
        TrialClass::Wandering,
        TrialClass::OutOfBounds,
        TrialClass::Fell,
    ];

    /// Its name in the JSON and the text report.
    pub fn name(self) -> &'static str {
        match self {
            TrialClass::SuccessRested => "success_rested",
            TrialClass::SuccessUnrested => "success_unrested",
            TrialClass::ArrivedLeft => "arrived_left",
            TrialClass::CollisionStopped => "collision_stopped",
            TrialClass::Stuck => "stuck",
            TrialClass::Circling => "circling",
            TrialClass::Oscillating => "oscillating",
            TrialClass::Wandering => "wandering",
            TrialClass::OutOfBounds => "out_of_bounds",
            TrialClass::Fell => "fell",
        }
    }
}

/// How a trial ended, as far as the classes need it.
#[derive(Clone, Copy, Debug, Default)]
pub struct Ending {
    pub out_of_bounds: bool,
    pub fell: bool,
    /// Within the tolerance at the end.
    pub success: bool,
    /// Ended early, at rest at the goal.
    pub rested: bool,
    /// Was within the tolerance at some time.
    pub reached: bool,
}

/// One trace sample: the state at the sample's last step, and the share of its steps with a
/// contact.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Sample {
    x: f32,
    y: f32,
    /// Heading, unwrapped (continuous across ±π), rad.
    yaw: f32,
    v: f32,
    w: f32,
    contact: f32,
}

/// The last `CIRCLING_S` (the longest window) of a trial, a sample every `SAMPLE_STEPS`.
#[derive(Clone, Debug)]
pub struct Trace {
    sample_dt: f32,
    samples: VecDeque<Sample>,
    steps: u32,
    contacts: u32,
}

impl Trace {
    /// An empty trace for control steps of `control_dt`.
    pub fn new(control_dt: f32) -> Self {
        let sample_dt = SAMPLE_STEPS as f32 * control_dt;
        let keep = (CIRCLING_S / sample_dt).ceil() as usize + 1;
        Trace {
            sample_dt,
            samples: VecDeque::with_capacity(keep),
            steps: 0,
            contacts: 0,
        }
    }

    fn capacity(&self) -> usize {
        (CIRCLING_S / self.sample_dt).ceil() as usize + 1
    }

    /// Records one control step: the pose `(x, y, yaw)` after it, the forward speed and yaw
    /// rate, and whether the body touched an obstacle during it.
    pub fn record(&mut self, (x, y, yaw): (f32, f32, f32), v: f32, w: f32, contact: bool) {
        self.steps += 1;
        self.contacts += contact as u32;
        if !self.steps.is_multiple_of(SAMPLE_STEPS) {
            return;
        }
        let yaw = match self.samples.back() {
            Some(last) => last.yaw + wrap_angle(yaw - last.yaw),
            None => yaw,
        };
        if self.samples.len() == self.capacity() {
            self.samples.pop_front();
        }
        self.samples.push_back(Sample {
            x,
            y,
            yaw,
            v,
            w,
            contact: self.contacts as f32 / SAMPLE_STEPS as f32,
        });
        self.contacts = 0;
    }

    /// The samples of the last `seconds` (all there are, when the trial was shorter).
    fn last(&self, seconds: f32) -> impl Iterator<Item = &Sample> + Clone {
        let n = ((seconds / self.sample_dt).round() as usize + 1).min(self.samples.len());
        self.samples.range(self.samples.len() - n..)
    }

    /// Net displacement and path driven over the last `seconds`, m.
    fn motion(&self, seconds: f32) -> (f32, f32) {
        let s: Vec<&Sample> = self.last(seconds).collect();
        let (Some(a), Some(b)) = (s.first(), s.last()) else {
            return (0.0, 0.0);
        };
        let path = s
            .windows(2)
            .map(|p| (p[1].x - p[0].x).hypot(p[1].y - p[0].y))
            .sum();
        ((b.x - a.x).hypot(b.y - a.y), path)
    }

    /// Net heading change over the last `seconds`, rad.
    fn turned(&self, seconds: f32) -> f32 {
        let mut s = self.last(seconds);
        match (s.next(), s.last()) {
            (Some(a), Some(b)) => b.yaw - a.yaw,
            _ => 0.0,
        }
    }

    /// The share of control steps with a contact over the last `seconds`.
    fn contact_share(&self, seconds: f32) -> f32 {
        let s: Vec<f32> = self.last(seconds).skip(1).map(|s| s.contact).collect();
        if s.is_empty() {
            0.0
        } else {
            s.iter().sum::<f32>() / s.len() as f32
        }
    }

    /// The most sign changes, of the forward velocity or of the yaw rate, over the last
    /// `seconds`.
    fn reversals(&self, seconds: f32) -> usize {
        let v = sign_changes(self.last(seconds).map(|s| s.v), V_MOVING);
        let w = sign_changes(self.last(seconds).map(|s| s.w), W_TURNING);
        v.max(w)
    }
}

/// Sign changes of `values`, counting only values beyond ±`dead` (a hysteresis).
fn sign_changes(values: impl Iterator<Item = f32>, dead: f32) -> usize {
    let mut last = 0.0f32;
    let mut changes = 0;
    for s in values.filter(|x| x.abs() > dead).map(f32::signum) {
        changes += (last != 0.0 && s != last) as usize;
        last = s;
    }
    changes
}

/// The class of a trial that ended as `ending`, with `trace` its last seconds.
pub fn classify(ending: Ending, trace: &Trace) -> TrialClass {
    if ending.out_of_bounds {
        return TrialClass::OutOfBounds;
    }
    if ending.fell {
        return TrialClass::Fell;
    }
    if ending.success {
        return if ending.rested {
            TrialClass::SuccessRested
        } else {
            TrialClass::SuccessUnrested
        };
    }
    if ending.reached {
        return TrialClass::ArrivedLeft;
    }
    if trace.contact_share(CONTACT_S) >= CONTACT_SHARE {
        return TrialClass::CollisionStopped;
    }
    let (net, path) = trace.motion(CIRCLING_S);
    if path >= CIRCLING_PATH_M
        && net <= CIRCLING_RATIO * path
        && trace.turned(CIRCLING_S).abs() >= TAU
    {
        return TrialClass::Circling;
    }
    if trace.motion(STUCK_S).0 < STUCK_DISPLACEMENT_M {
        return if trace.reversals(STUCK_S) >= REVERSALS {
            TrialClass::Oscillating
        } else {
            TrialClass::Stuck
        };
    }
    TrialClass::Wandering
}

#[cfg(test)]
mod tests {
    use super::*;

    const DT: f32 = 0.02;
    const TIMED_OUT: Ending = Ending {
        out_of_bounds: false,
        fell: false,
        success: false,
        rested: false,
        reached: false,
    };

    /// A trace of 30 s whose step `k` (time `s = k·DT`) gives pose, v, ω and contact.
    fn trace_steps(f: impl Fn(u32) -> ((f32, f32, f32), f32, f32, bool)) -> Trace {
        let mut t = Trace::new(DT);
        for k in 1..=1500 {
            let (pose, v, w, c) = f(k);
            t.record(pose, v, w, c);
        }
        t
    }

    fn trace(f: impl Fn(f32) -> ((f32, f32, f32), f32, f32, bool)) -> Trace {
        trace_steps(|k| f(k as f32 * DT))
    }

    #[test]
    fn endings_come_before_the_trace() {
        let still = trace(|_| ((5.0, 5.0, 0.0), 0.0, 0.0, true));
        let c = |e| classify(e, &still);
        let oob = Ending {
            out_of_bounds: true,
            ..TIMED_OUT
        };
        assert_eq!(c(oob), TrialClass::OutOfBounds);
        let fell = Ending {
            fell: true,
            reached: true,
            ..TIMED_OUT
        };
        assert_eq!(c(fell), TrialClass::Fell);
        let rested = Ending {
            success: true,
            rested: true,
            reached: true,
            ..TIMED_OUT
        };
        assert_eq!(c(rested), TrialClass::SuccessRested);
        let unrested = Ending {
            rested: false,
            ..rested
        };
        assert_eq!(c(unrested), TrialClass::SuccessUnrested);
        let left = Ending {
            reached: true,
            ..TIMED_OUT
        };
        assert_eq!(c(left), TrialClass::ArrivedLeft);
        // Pressed against an obstacle the whole time.
        assert_eq!(c(TIMED_OUT), TrialClass::CollisionStopped);
    }

    #[test]
    fn contact_for_under_half_the_last_seconds_is_not_a_collision_stop() {
        // Touching on 40 % of the steps, standing still otherwise: stuck.
        let t = trace_steps(|k| ((5.0, 5.0, 0.0), 0.0, 0.0, k % 5 < 2));
        assert_eq!(classify(TIMED_OUT, &t), TrialClass::Stuck);
        // The same, 60 %.
        let t = trace_steps(|k| ((5.0, 5.0, 0.0), 0.0, 0.0, k % 5 < 3));
        assert_eq!(classify(TIMED_OUT, &t), TrialClass::CollisionStopped);
    }

    #[test]
    fn a_circle_is_circling_and_a_spin_on_the_spot_is_stuck() {
        // Radius 0.4 m at 0.5 m/s: a turn every 5 s, net displacement below 0.8 m.
        let (r, v) = (0.4f32, 0.5f32);
        let w = v / r;
        let circle = trace(|s| {
            let a = w * s;
            (
                (5.0 + r * a.sin(), 5.0 - r * a.cos(), wrap_angle(a)),
                v,
                w,
                false,
            )
        });
        assert_eq!(classify(TIMED_OUT, &circle), TrialClass::Circling);
        let spin = trace(|s| ((5.0, 5.0, wrap_angle(2.0 * s)), 0.0, 2.0, false));
        assert_eq!(classify(TIMED_OUT, &spin), TrialClass::Stuck);
    }

    #[test]
    fn back_and_forth_is_oscillating_and_a_slow_drift_is_stuck() {
        // ±0.3 m/s, reversing every second, about x = 5.
        let shuttle = trace(|s| {
            let ahead = (s as u32).is_multiple_of(2);
            let x = if ahead {
                5.0 + 0.3 * s.fract()
            } else {
                5.3 - 0.3 * s.fract()
            };
            ((x, 5.0, 0.0), if ahead { 0.3 } else { -0.3 }, 0.0, false)
        });
        assert_eq!(classify(TIMED_OUT, &shuttle), TrialClass::Oscillating);
        // Turning left and right in place, every 0.5 s.
        let dither = trace(|s| {
            let w = if ((2.0 * s) as u32).is_multiple_of(2) {
                1.0
            } else {
                -1.0
            };
            ((5.0, 5.0, 0.3 * w), 0.0, w, false)
        });
        assert_eq!(classify(TIMED_OUT, &dither), TrialClass::Oscillating);
        // Noise inside the dead bands is no reversal: 0.05 m/s forward, ±0.1 rad/s.
        let creep = trace(|s| {
            let w = if ((2.0 * s) as u32).is_multiple_of(2) {
                0.1
            } else {
                -0.1
            };
            ((1.0 + 0.05 * s, 5.0, 0.0), 0.04, w, false)
        });
        assert_eq!(classify(TIMED_OUT, &creep), TrialClass::Stuck);
    }

    #[test]
    fn driving_on_at_the_time_out_is_wandering() {
        // 0.2 m/s straight: 1 m in the last 5 s.
        let t = trace(|s| ((0.5 + 0.2 * s, 5.0, 0.0), 0.2, 0.0, false));
        assert_eq!(classify(TIMED_OUT, &t), TrialClass::Wandering);
        // A wide slalom that gets somewhere is not circling.
        let t = trace(|s| {
            let yaw = 0.8 * (s).sin();
            (
                (0.3 * s, 5.0 + 0.3 * s.sin(), yaw),
                0.3,
                0.8 * s.cos(),
                false,
            )
        });
        assert_eq!(classify(TIMED_OUT, &t), TrialClass::Wandering);
    }

    #[test]
    fn the_trace_unwraps_the_heading_and_keeps_only_the_longest_window() {
        let t = trace(|s| ((5.0, 5.0, wrap_angle(1.0 * s)), 0.0, 1.0, false));
        assert!((t.turned(CIRCLING_S) - CIRCLING_S).abs() < 1e-3);
        assert_eq!(t.samples.len(), t.capacity());
        assert_eq!(
            sign_changes([0.1, 0.0, -0.1, 0.2, 0.03].into_iter(), 0.05),
            2
        );
    }
}
