//! Observation layouts, defined once with named offsets.
//!
//! The unified ray format (paper §IV-B1) is fixed: 128 bearings evenly spaced over a 90°
//! field of view, ray `i` at bearing `−45° + 90°·(i + ½)/128` (counter-clockwise from the base's
//! x axis, so ray 0 looks right), each the horizontal distance to the nearest obstacle clamped
//! to 0.2–8 m.

mod quadruped;
mod spec;
mod unified;

pub use quadruped::{QuadLayout, COMMAND, QUAD_NAV};
pub use spec::{ExpertSpec, RowLayout};
pub use unified::{
    UnifiedLayout, UnifiedSource, JOINT_TARGETS, QUADRUPED_PART, UNIFIED_ACTION, UNIFIED_PROPRIO,
    WHEELED_PART,
};

use crate::embodiment::WheeledBody;
use std::f32::consts::FRAC_PI_2;
use std::ops::Range;

/// Rays in the unified format.
pub const RAYS: usize = 128;
/// Their horizontal field of view, rad.
pub const RAY_FOV: f32 = FRAC_PI_2;
/// Their clamp, m.
pub const RAY_MIN: f32 = 0.2;
pub const RAY_MAX: f32 = 8.0;
/// Wheeled proprioception: (v, ω) in the base frame.
pub const WHEELED_PROPRIO: usize = 2;

/// Bearing of unified ray `i`, rad.
pub fn ray_bearing(i: usize) -> f32 {
    -0.5 * RAY_FOV + RAY_FOV * (i as f32 + 0.5) / RAYS as f32
}

/// Unit directions `(cos, sin)` of the unified rays' bearings, computed once.
pub fn ray_directions() -> &'static [(f32, f32); RAYS] {
    static DIRS: std::sync::LazyLock<[(f32, f32); RAYS]> = std::sync::LazyLock::new(|| {
        std::array::from_fn(|i| {
            let (s, c) = ray_bearing(i).sin_cos();
            (c, s)
        })
    });
    &DIRS
}

/// The unified ray whose bin holds `bearing`, if it lies in the field of view.
pub fn ray_bin(bearing: f32) -> Option<usize> {
    let u = (bearing + 0.5 * RAY_FOV) / RAY_FOV * RAYS as f32;
    (u >= 0.0 && u < RAYS as f32).then_some(u as usize)
}

/// What the vectorised environment writes per env and control step, one row of `len` floats:
/// proprioception, the goal in the base frame, the reference speed, the remaining time
/// λ_t = 1 − t/T, the 128 unified rays, the privileged height scan and the privileged route
/// hint (`ROUTE_HINT` numbers: the remaining geodesic path length, m, and the unit direction
/// of the shortest path in the base frame, from `terrain::RouteField`).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SensorLayout {
    pub proprio: Range<usize>,
    pub goal: Range<usize>,
    pub v_ref: usize,
    pub time_left: usize,
    pub rays: Range<usize>,
    pub height_scan: Range<usize>,
    pub route: Range<usize>,
    pub len: usize,
}

/// The route hint: remaining geodesic length and the route's direction in the base frame.
pub const ROUTE_HINT: usize = 3;

impl SensorLayout {
    /// The wheeled layout with a height scan of `scan_points` points.
    pub fn wheeled(scan_points: usize) -> Self {
        let proprio = 0..WHEELED_PROPRIO;
        let goal = proprio.end..proprio.end + 2;
        let v_ref = goal.end;
        let time_left = v_ref + 1;
        let rays = time_left + 1..time_left + 1 + RAYS;
        let height_scan = rays.end..rays.end + scan_points;
        let route = height_scan.end..height_scan.end + ROUTE_HINT;
        let len = route.end;
        SensorLayout {
            proprio,
            goal,
            v_ref,
            time_left,
            rays,
            height_scan,
            route,
            len,
        }
    }
}

/// The wheeled action: `(v, ω)` as shares of the body's limits, each in [−1, 1].
pub const WHEELED_ACTION: usize = 2;
/// Embodiment features: mass and the 3-D size of the base.
pub const EMBODIMENT: usize = 4;
/// The body's limits: top speed, top yaw rate and the two accelerations.
pub const LIMITS: usize = 4;

/// The expert's observation (paper §IV-A1):
/// o_t = [a_{t−1}, o_prio, v_ref, l_g (base frame), λ_t, o_embod (mass, length, width, height),
/// o_scan (height scan)], and where the configuration asks for them the privileged route hint
/// and the body's limits (neither in the paper; absent from checkpoints made before they
/// existed).
#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct ExpertLayout {
    pub last_action: Range<usize>,
    pub proprio: Range<usize>,
    pub v_ref: usize,
    pub goal: Range<usize>,
    pub time_left: usize,
    pub embodiment: Range<usize>,
    pub height_scan: Range<usize>,
    #[serde(default)]
    pub route: Option<Range<usize>>,
    #[serde(default)]
    pub limits: Option<Range<usize>>,
    pub len: usize,
}

impl ExpertLayout {
    /// The layout an expert trained with `cfg` reads.
    pub fn of(cfg: &crate::config::WheelConfig) -> Self {
        Self::wheeled(
            crate::sensors::HeightScan::new(&cfg.sensors.height_scan).len(),
            cfg.sensors.route_hint,
            cfg.sensors.body_limits,
        )
    }

    /// The wheeled expert's layout with a height scan of `scan_points` points, the route hint
    /// after it if `route`, and the body's limits after that if `limits`.
    pub fn wheeled(scan_points: usize, route: bool, limits: bool) -> Self {
        let last_action = 0..WHEELED_ACTION;
        let proprio = last_action.end..last_action.end + WHEELED_PROPRIO;
        let v_ref = proprio.end;
        let goal = v_ref + 1..v_ref + 3;
        let time_left = goal.end;
        let embodiment = time_left + 1..time_left + 1 + EMBODIMENT;
        let height_scan = embodiment.end..embodiment.end + scan_points;
        let route = route.then(|| height_scan.end..height_scan.end + ROUTE_HINT);
        let end = route.as_ref().map_or(height_scan.end, |r| r.end);
        let limits = limits.then(|| end..end + LIMITS);
        let len = limits.as_ref().map_or(end, |r| r.end);
        ExpertLayout {
            last_action,
            proprio,
            v_ref,
            goal,
            time_left,
            embodiment,
            height_scan,
            route,
            limits,
            len,
        }
    }

    /// Writes one expert row from a sensor row, the policy's last action and the body.
    pub fn fill(
        &self,
        sensors: &SensorLayout,
        row: &[f32],
        last_action: [f32; 2],
        body: &WheeledBody,
        out: &mut [f32],
    ) {
        out[self.last_action.clone()].copy_from_slice(&last_action);
        out[self.proprio.clone()].copy_from_slice(&row[sensors.proprio.clone()]);
        out[self.v_ref] = row[sensors.v_ref];
        out[self.goal.clone()].copy_from_slice(&row[sensors.goal.clone()]);
        out[self.time_left] = row[sensors.time_left];
        out[self.embodiment.clone()].copy_from_slice(&body.features());
        out[self.height_scan.clone()].copy_from_slice(&row[sensors.height_scan.clone()]);
        if let Some(route) = &self.route {
            out[route.clone()].copy_from_slice(&row[sensors.route.clone()]);
        }
        if let Some(limits) = &self.limits {
            out[limits.clone()].copy_from_slice(&body.limits());
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wheeled_layout_sizes_and_offsets() {
        let l = SensorLayout::wheeled(17 * 11);
        assert_eq!(l.proprio, 0..2);
        assert_eq!(l.goal, 2..4);
        assert_eq!((l.v_ref, l.time_left), (4, 5));
        assert_eq!(l.rays, 6..134);
        assert_eq!(l.height_scan, 134..321);
        assert_eq!(l.route, 321..324);
        assert_eq!(l.len, 324);
    }

    #[test]
    fn expert_layout_takes_each_field_from_its_place() {
        let l = ExpertLayout::wheeled(3, true, true);
        assert_eq!(l.len, 2 + 2 + 1 + 2 + 1 + 4 + 3 + 3 + 4);
        let s = SensorLayout::wheeled(3);
        let row: Vec<f32> = (0..s.len).map(|i| i as f32).collect();
        let body = WheeledBody::new(
            crate::embodiment::WheeledShape::Box,
            10.0,
            0.4,
            0.3,
            0.2,
            1.5,
            3.0,
            2.0,
            6.0,
        );
        let mut out = vec![0.0; l.len];
        l.fill(&s, &row, [0.5, -0.5], &body, &mut out);
        assert_eq!(&out[l.last_action.clone()], &[0.5, -0.5]);
        assert_eq!(&out[l.proprio.clone()], &[0.0, 1.0]);
        assert_eq!(out[l.v_ref], 4.0);
        assert_eq!(&out[l.goal.clone()], &[2.0, 3.0]);
        assert_eq!(out[l.time_left], 5.0);
        assert_eq!(&out[l.embodiment.clone()], &[10.0, 0.4, 0.3, 0.2]);
        assert_eq!(&out[l.height_scan.clone()], &[134.0, 135.0, 136.0]);
        assert_eq!(&out[l.route.clone().unwrap()], &[137.0, 138.0, 139.0]);
        assert_eq!(&out[l.limits.clone().unwrap()], &[1.5, 3.0, 2.0, 6.0]);
        assert_eq!(ExpertLayout::wheeled(3, false, true).len, l.len - 3);
        assert_eq!(ExpertLayout::wheeled(3, true, false).len, l.len - 4);
    }

    #[test]
    fn bearings_and_bins_agree() {
        for i in 0..RAYS {
            assert_eq!(ray_bin(ray_bearing(i)), Some(i));
        }
        assert!((ray_bearing(0) + ray_bearing(RAYS - 1)).abs() < 1e-6);
        assert_eq!(ray_bin(0.8), None);
    }
}
