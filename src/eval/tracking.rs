//! `xnav track`: how closely a locomotion policy follows forward velocity commands, on flat or
//! rough ground. Each episode a named body (as built: nominal gains, friction and mass, no
//! pushes) gets one forward command drawn uniformly from a speed range, stands up to it for
//! `settle_s`, and is measured for `measure_s`: the relative error of its mean forward speed,
//! and whether it fell (base or knee on the ground, or tilted past 60°) before the end.

use super::legs::protocol_ground;
use crate::config::{SizeClass, TerrainKind};
use crate::embodiment::{QuadrupedBody, JOINTS};
use crate::env::{Bodies, QuadrupedEnv};
use crate::error::Result;
use crate::policy::LocoPolicy;
use crate::terrain::HardGrid;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::Serialize;
use std::sync::Arc;

/// Subfield edge for tracking, m: room to walk 1 m/s for 6 s from the centre in any heading.
const FIELD: f32 = 20.0;

/// The size class of a body: under 30 kg is small (the paper's split).
pub fn size_class(body: &QuadrupedBody) -> SizeClass {
    if body.mass() < 30.0 {
        SizeClass::Small
    } else {
        SizeClass::Large
    }
}

/// What `track` runs.
#[derive(Clone, Debug)]
pub struct TrackingSpec {
    pub ground: TerrainKind,
    pub episodes: usize,
    /// Forward commands are drawn uniformly from this range, m/s.
    pub speeds: [f32; 2],
    pub settle_s: f32,
    pub measure_s: f32,
    pub seed: u64,
}

/// One robot's tracking on one ground.
#[derive(Clone, Debug, Serialize)]
pub struct Tracking {
    pub robot: String,
    pub ground: String,
    pub episodes: usize,
    pub speeds: [f32; 2],
    /// Mean over the episodes that did not fall of |v̄_x − c| / c.
    pub mean_speed_error: f32,
    /// Mean of v̄_x / c over the same episodes: below 1 the robot walks slower than commanded.
    pub mean_speed_ratio: f32,
    /// Mean |v̄_x − c|, m/s, and mean lateral speed |v̄_y|, m/s, over the same episodes.
    pub mean_abs_error: f32,
    pub mean_lateral: f32,
    pub falls: usize,
    pub fall_rate: f32,
}

/// Runs `spec.episodes` episodes of `body` in parallel under `policy`.
pub fn track(
    policy: &mut LocoPolicy,
    robot: &str,
    body: Arc<QuadrupedBody>,
    spec: &TrackingSpec,
) -> Result<Tracking> {
    let mut cfg = protocol_ground(&policy.meta.config.sim);
    cfg.env.num_envs = spec.episodes;
    cfg.env.seed = spec.seed;
    cfg.domain_rand.nominal();
    cfg.terrain.subfield_size = FIELD;
    // Rough ground: its easier half of levels (slopes up to about 0.27 rad); flat has one.
    cfg.terrain.initial_level_max = cfg.terrain.rows / 2 - 1;
    let grid = Arc::new(HardGrid::of_kind(
        &cfg.terrain,
        &cfg.hard_terrain,
        spec.ground,
    ));
    let mut env = QuadrupedEnv::new(&cfg, grid, Bodies::Named(body), false)?;
    let n = env.num_envs();
    let mut rng = ChaCha8Rng::seed_from_u64(spec.seed);
    rng.set_stream(u64::MAX);
    let commands: Vec<f32> = (0..n)
        .map(|_| rng.random_range(spec.speeds[0]..=spec.speeds[1]))
        .collect();
    for (i, &c) in commands.iter().enumerate() {
        env.set_command(i, [c, 0.0, 0.0]);
    }
    let dt = cfg.env.control_dt;
    let settle = (spec.settle_s / dt).round() as usize;
    let steps = settle + (spec.measure_s / dt).round() as usize;
    let mut actions = vec![0.0; JOINTS * n];
    let mut fell = vec![false; n];
    let mut ended = vec![false; n];
    let mut sum = vec![(0.0f32, 0.0f32); n];
    for step in 0..steps {
        policy.act(env.layout(), env.obs(), &mut actions);
        env.step(&actions);
        for i in 0..n {
            let info = env.infos()[i];
            if ended[i] {
                continue;
            }
            if info.reset {
                ended[i] = true;
                fell[i] = info.fell || info.blew_up;
                continue;
            }
            if step >= settle {
                let pose = env.sim(i).base_pose();
                let v = pose.rotation.inverse() * env.sim(i).base_velocity().0;
                sum[i].0 += v.x;
                sum[i].1 += v.y;
            }
        }
    }
    let measured = (steps - settle) as f32;
    let standing: Vec<usize> = (0..n).filter(|&i| !fell[i]).collect();
    let mean = |f: &dyn Fn(usize) -> f32| {
        standing.iter().map(|&i| f(i)).sum::<f32>() / standing.len().max(1) as f32
    };
    let vx = |i: usize| sum[i].0 / measured;
    let falls = fell.iter().filter(|&&f| f).count();
    Ok(Tracking {
        robot: robot.to_string(),
        ground: format!("{:?}", spec.ground).to_lowercase(),
        episodes: n,
        speeds: spec.speeds,
        mean_speed_error: mean(&|i| (vx(i) - commands[i]).abs() / commands[i]),
        mean_speed_ratio: mean(&|i| vx(i) / commands[i]),
        mean_abs_error: mean(&|i| (vx(i) - commands[i]).abs()),
        mean_lateral: mean(&|i| (sum[i].1 / measured).abs()),
        falls,
        fall_rate: falls as f32 / n as f32,
    })
}
