//! `xnav track`: how closely a locomotion policy follows forward velocity commands, on flat
//! ground or on the easier half of a hard terrain's levels. Each episode a named body (as
//! built: nominal gains, friction and mass, no pushes) gets one forward command drawn
//! uniformly from a speed range, stands up to it for `settle_s`, and is measured for
//! `measure_s`: the relative error of its mean forward speed, and whether it fell (base or
//! knee on the ground, or tilted past 60°) before the end, what felled it, how high each
//! foot swung and how high the base walked.

use super::legs::protocol_sim;
use crate::config::{SizeClass, TerrainKind};
use crate::embodiment::{QuadrupedBody, JOINTS, LEGS};
use crate::env::{Bodies, QuadrupedEnv, CONTACT_SLACK};
use crate::error::Result;
use crate::policy::LocoPolicy;
use crate::task::Fall;
use crate::terrain::HardGrid;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::Serialize;
use std::collections::BTreeMap;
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
    /// Mean over the same episodes and the measured steps of the base's height over the
    /// ground beneath it ÷ the body's standing height: under 1 the gait walks crouched.
    pub mean_height_ratio: f32,
    pub falls: usize,
    pub fall_rate: f32,
    /// The falls by what felled the body (`task::Fall`), every cause listed.
    pub falls_by_cause: BTreeMap<Fall, usize>,
    /// Mean peak height of each foot's swings in the measured seconds (FL, FR, RL, RR), m:
    /// the highest the foot sphere rose over the ground beneath it between leaving contact
    /// and touching down again.
    pub swing_peak_m: [f32; LEGS],
}

/// Runs `spec.episodes` episodes of `body` in parallel under `policy`.
pub fn track(
    policy: &mut LocoPolicy,
    robot: &str,
    body: Arc<QuadrupedBody>,
    spec: &TrackingSpec,
) -> Result<Tracking> {
    let mut cfg = protocol_sim(&policy.meta.config.sim);
    cfg.env.num_envs = spec.episodes;
    cfg.env.seed = spec.seed;
    cfg.domain_rand.nominal();
    cfg.terrain.subfield_size = FIELD;
    // A hard terrain: its easier half of levels (rough ground's slopes up to about 0.27 rad);
    // flat has one.
    cfg.terrain.initial_level_max = cfg.terrain.rows / 2 - 1;
    let grid = Arc::new(HardGrid::of_kind(
        &cfg.terrain,
        &cfg.hard_terrain,
        spec.ground,
    ));
    let body = policy.drives(&body);
    let standing_height = body.standing_height();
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
    let mut fall: Vec<Option<Fall>> = vec![None; n];
    let mut ended = vec![false; n];
    let mut sum = vec![(0.0f32, 0.0f32); n];
    let mut height = vec![0.0f32; n];
    let mut peak = vec![[0.0f32; LEGS]; n];
    let mut swings = [(0.0f32, 0usize); LEGS];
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
                fall[i] = info.counted_fall();
                continue;
            }
            if step >= settle {
                for (leg, c) in env.foot_clearance(i).into_iter().enumerate() {
                    if c >= CONTACT_SLACK {
                        peak[i][leg] = peak[i][leg].max(c);
                    } else if peak[i][leg] > 0.0 {
                        swings[leg].0 += peak[i][leg];
                        swings[leg].1 += 1;
                        peak[i][leg] = 0.0;
                    }
                }
                let pose = env.sim(i).base_pose();
                let v = pose.rotation.inverse() * env.sim(i).base_velocity().0;
                sum[i].0 += v.x;
                sum[i].1 += v.y;
                height[i] += env.base_height(i);
            }
        }
    }
    let measured = (steps - settle) as f32;
    let standing: Vec<usize> = (0..n).filter(|&i| fall[i].is_none()).collect();
    let mean = |f: &dyn Fn(usize) -> f32| {
        standing.iter().map(|&i| f(i)).sum::<f32>() / standing.len().max(1) as f32
    };
    let vx = |i: usize| sum[i].0 / measured;
    let falls = fall.iter().filter(|f| f.is_some()).count();
    let falls_by_cause = Fall::tally(fall);
    Ok(Tracking {
        robot: robot.to_string(),
        ground: spec.ground.name().to_string(),
        episodes: n,
        speeds: spec.speeds,
        mean_speed_error: mean(&|i| (vx(i) - commands[i]).abs() / commands[i]),
        mean_speed_ratio: mean(&|i| vx(i) / commands[i]),
        mean_abs_error: mean(&|i| (vx(i) - commands[i]).abs()),
        mean_lateral: mean(&|i| (sum[i].1 / measured).abs()),
        mean_height_ratio: mean(&|i| height[i] / measured / standing_height),
        falls,
        fall_rate: falls as f32 / n as f32,
        falls_by_cause,
        swing_peak_m: swings.map(|(total, count)| total / count.max(1) as f32),
    })
}
