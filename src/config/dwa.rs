//! `configs/dwa.toml`: the weights and sampling of the DWA baseline.

use super::{Check, Validate};
use serde::{Deserialize, Serialize};

#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct DwaConfig {
    pub period_s: f32,
    pub sim_time_s: f32,
    pub sim_dt_s: f32,
    pub v_samples: usize,
    pub w_samples: usize,
    pub heading_weight: f32,
    pub clearance_weight: f32,
    pub velocity_weight: f32,
    pub progress_weight: f32,
    pub clearance_cap_m: f32,
    pub safety_margin_m: f32,
    pub goal_stop_m: f32,
    pub map_cell_m: f32,
    pub map_range_m: f32,
    pub route_period_s: f32,
    pub route_window_m: f32,
    pub lookahead_m: f32,
}

impl DwaConfig {
    /// The shipped `configs/dwa.toml`.
    pub fn shipped() -> Self {
        super::parse(
            include_str!("../../configs/dwa.toml"),
            std::path::Path::new("configs/dwa.toml"),
        )
        .expect("the shipped configs/dwa.toml is valid")
    }
}

impl Validate for DwaConfig {
    fn validate(&self, c: &mut Check) {
        c.within("period_s", self.period_s, 0.02, 1.0);
        c.within("sim_time_s", self.sim_time_s, 0.2, 5.0);
        c.within("sim_dt_s", self.sim_dt_s, 0.01, 0.5);
        c.within("v_samples", self.v_samples, 2, 64);
        c.within("w_samples", self.w_samples, 2, 128);
        for (k, v) in [
            ("heading_weight", self.heading_weight),
            ("clearance_weight", self.clearance_weight),
            ("velocity_weight", self.velocity_weight),
            ("progress_weight", self.progress_weight),
        ] {
            c.within(k, v, 0.0, f32::MAX);
        }
        c.within("clearance_cap_m", self.clearance_cap_m, 0.1, 10.0);
        c.within("safety_margin_m", self.safety_margin_m, 0.0, 1.0);
        c.within("goal_stop_m", self.goal_stop_m, 0.0, 2.0);
        c.within("map_cell_m", self.map_cell_m, 0.02, 0.5);
        c.within("map_range_m", self.map_range_m, 0.5, 10.0);
        c.within("route_period_s", self.route_period_s, 0.02, 10.0);
        c.within("route_window_m", self.route_window_m, 1.0, 15.0);
        c.within("lookahead_m", self.lookahead_m, 0.1, 5.0);
    }
}
