//! `xnav bench sim`: env-steps per second of the vectorised environment, with the settings that
//! produced them, as one JSON object.

use crate::config::{SubstepMode, WheelConfig};
use crate::env::{RaySource, VecEnv};
use crate::obs::SensorLayout;
use serde::Serialize;
use std::time::Instant;

/// What a simulation benchmark measured.
#[derive(Debug, Serialize)]
pub struct SimBench {
    pub bench: &'static str,
    pub envs: usize,
    pub steps: usize,
    pub threads: usize,
    pub rays: &'static str,
    pub control_dt: f32,
    pub physics_substeps: usize,
    pub substep_mode: SubstepMode,
    pub height_scan_points: usize,
    pub build_s: f64,
    pub wall_s: f64,
    pub env_steps: usize,
    pub env_steps_per_s: f64,
    /// Peak resident memory of the process, MiB (Linux `VmHWM`).
    pub peak_rss_mib: Option<f64>,
}

/// Commands that drive every env toward its goal at its reference speed, so the benchmark
/// moves, turns, collides and resets as training does.
pub fn goal_seeking_actions(layout: &SensorLayout, obs: &[f32], actions: &mut [f32]) {
    for (row, a) in obs.chunks(layout.len).zip(actions.chunks_mut(2)) {
        let (gx, gy) = (row[layout.goal.start], row[layout.goal.start + 1]);
        a[0] = row[layout.v_ref];
        a[1] = 2.0 * gy.atan2(gx);
    }
}

/// Builds `cfg.env.num_envs` envs and times `steps` control steps of all of them.
pub fn sim(cfg: &WheelConfig, steps: usize, rays: RaySource) -> SimBench {
    let t0 = Instant::now();
    let mut env = VecEnv::new(cfg, rays);
    let build_s = t0.elapsed().as_secs_f64();
    let n = env.num_envs();
    let mut actions = vec![0.0f32; 2 * n];
    let t1 = Instant::now();
    for _ in 0..steps {
        goal_seeking_actions(env.layout(), env.obs(), &mut actions);
        env.step(&actions);
    }
    let wall_s = t1.elapsed().as_secs_f64();
    SimBench {
        bench: "sim",
        envs: n,
        steps,
        threads: rayon::current_num_threads(),
        rays: match rays {
            RaySource::Fast => "fast",
            RaySource::Camera => "camera",
        },
        control_dt: cfg.env.control_dt,
        physics_substeps: cfg.env.physics_substeps,
        substep_mode: cfg.env.substep_mode,
        height_scan_points: env.layout().height_scan.len(),
        build_s,
        wall_s,
        env_steps: n * steps,
        env_steps_per_s: (n * steps) as f64 / wall_s,
        peak_rss_mib: peak_rss_mib(),
    }
}

fn peak_rss_mib() -> Option<f64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kib: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib / 1024.0)
}
