//! `xnav bench sim`: env-steps per second of the vectorised environments (wheeled, or
//! quadrupeds on flat or rough ground); `xnav bench learner`:
//! samples per second of one PPO epoch at the configured network sizes. Each reports the
//! settings that produced it as one JSON object.

use crate::config::{
    ActivationKind, QuadrupedConfig, SizeClass, SubstepMode, TerrainKind, WheelConfig,
};
use crate::embodiment::JOINTS;
use crate::env::{Bodies, QuadLayout, QuadrupedEnv, RaySource, VecEnv};
use crate::error::Result;
use crate::nn::{train_device, ActorCritic};
use crate::obs::SensorLayout;
use crate::obs::{ExpertLayout, WHEELED_ACTION};
use crate::rl::ppo::Ppo;
use crate::rl::storage::Rollout;
use crate::terrain::HardGrid;
use rand::{Rng, SeedableRng};
use serde::Serialize;
use std::sync::Arc;
use std::time::Instant;

/// What a simulation benchmark measured.
#[derive(Debug, Serialize)]
pub struct SimBench {
    pub bench: &'static str,
    pub robot: &'static str,
    pub terrain: &'static str,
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
    /// Quadrupeds: episodes that ended in a fall, and worlds that blew up and were reset,
    /// during the timed steps.
    pub falls: Option<usize>,
    pub blowups: Option<usize>,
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
        robot: "random-wheeled",
        terrain: "obstacles",
        envs: n,
        steps,
        threads: rayon::current_num_threads(),
        rays: rays.name(),
        control_dt: cfg.env.control_dt,
        physics_substeps: cfg.env.physics_substeps,
        substep_mode: cfg.env.substep_mode,
        height_scan_points: env.layout().height_scan.len(),
        build_s,
        wall_s,
        env_steps: n * steps,
        env_steps_per_s: (n * steps) as f64 / wall_s,
        falls: None,
        blowups: None,
        peak_rss_mib: peak_rss_mib(),
    }
}

/// Actions that trot in place from each env's gait clock: thigh and calf swing ±0.6 action
/// units in the clock's phase, so feet lift, land and slip as in training.
pub fn trot_actions(layout: &QuadLayout, obs: &[f32], actions: &mut [f32]) {
    for (row, a) in obs.chunks(layout.len).zip(actions.chunks_mut(JOINTS)) {
        for (leg, &s) in row[layout.gait.clone()].iter().enumerate() {
            a[3 * leg] = 0.0;
            a[3 * leg + 1] = 0.6 * s;
            a[3 * leg + 2] = -0.6 * s;
        }
    }
}

/// Builds `cfg.env.num_envs` quadruped envs of the configured size class on subfields of
/// `kind` (one per level) and times `steps` control steps of all of them, trotting, with the
/// fast rays.
pub fn quadruped_sim(cfg: &QuadrupedConfig, kind: TerrainKind, steps: usize) -> Result<SimBench> {
    let t0 = Instant::now();
    let grid = Arc::new(HardGrid::of_kind(&cfg.terrain, &cfg.hard_terrain, kind));
    let bodies = Bodies::Sampled(Box::new(cfg.ranges().clone()), cfg.bodies.layouts.clone());
    let mut env = QuadrupedEnv::new(cfg, grid, bodies, true)?;
    let build_s = t0.elapsed().as_secs_f64();
    let n = env.num_envs();
    let mut actions = vec![0.0f32; JOINTS * n];
    let before = env.blowups();
    let mut falls = 0;
    let t1 = Instant::now();
    for _ in 0..steps {
        trot_actions(env.layout(), env.obs(), &mut actions);
        env.step(&actions);
        falls += env.infos().iter().filter(|i| i.fell()).count();
    }
    let wall_s = t1.elapsed().as_secs_f64();
    Ok(SimBench {
        bench: "sim",
        robot: match cfg.bodies.class {
            SizeClass::Small => "random-quadruped-small",
            SizeClass::Large => "random-quadruped-large",
        },
        terrain: match kind {
            TerrainKind::Flat => "flat",
            TerrainKind::Rough => "rough",
            TerrainKind::Obstacles => "obstacles",
            TerrainKind::StairsUp => "stairs_up",
            TerrainKind::StairsDown => "stairs_down",
            TerrainKind::Blocks => "blocks",
            TerrainKind::RoughObstacles => "rough_obstacles",
        },
        envs: n,
        steps,
        threads: rayon::current_num_threads(),
        rays: "fast",
        control_dt: cfg.env.control_dt,
        physics_substeps: cfg.env.physics_substeps,
        substep_mode: cfg.env.substep_mode,
        height_scan_points: env.layout().height_scan.len(),
        build_s,
        wall_s,
        env_steps: n * steps,
        env_steps_per_s: (n * steps) as f64 / wall_s,
        falls: Some(falls),
        blowups: Some(env.blowups() - before),
        peak_rss_mib: peak_rss_mib(),
    })
}

/// What a learner benchmark measured.
#[derive(Debug, Serialize)]
pub struct LearnerBench {
    pub bench: &'static str,
    pub activation: ActivationKind,
    pub actor_hidden: Vec<usize>,
    pub critic_hidden: Vec<usize>,
    pub observation: usize,
    pub samples: usize,
    pub minibatches: usize,
    pub threads: usize,
    /// Wall time of each timed epoch, s.
    pub epoch_s: Vec<f64>,
    /// Samples through forward, backward and Adam per second, from the fastest epoch.
    pub samples_per_s: f64,
    pub peak_rss_mib: Option<f64>,
}

/// Times `epochs` single PPO epochs over a random rollout of the configured size
/// (`env.num_envs × ppo.steps_per_env` samples in `ppo.minibatches` minibatches).
pub fn learner(cfg: &WheelConfig, epochs: usize) -> LearnerBench {
    let layout = ExpertLayout::of(cfg);
    let dev = train_device();
    dev.seed(0);
    let model = ActorCritic::new(layout.len, WHEELED_ACTION, &cfg.policy, &dev);
    let mut ppo_cfg = cfg.ppo.clone();
    ppo_cfg.epochs = 1;
    let mut ppo = Ppo::new(model, ppo_cfg, dev);
    let (steps, envs) = (cfg.ppo.steps_per_env, cfg.env.num_envs);
    let mut rollout = Rollout::new(steps, envs, layout.len, WHEELED_ACTION);
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(0);
    for x in rollout.obs.iter_mut().chain(rollout.actions.iter_mut()) {
        *x = rng.random_range(-1.0..1.0);
    }
    for r in rollout.rewards.iter_mut() {
        *r = rng.random_range(-1.0..1.0);
    }
    rollout.log_probs.fill(-2.0);
    rollout.log_std = vec![0.0; WHEELED_ACTION];
    rollout.compute_returns(&vec![0.0; envs], cfg.ppo.gamma, cfg.ppo.lambda);
    ppo.update(&rollout, &mut rng, true);
    let epoch_s: Vec<f64> = (0..epochs)
        .map(|_| {
            let t = Instant::now();
            ppo.update(&rollout, &mut rng, true);
            t.elapsed().as_secs_f64()
        })
        .collect();
    let best = epoch_s.iter().copied().fold(f64::INFINITY, f64::min);
    LearnerBench {
        bench: "learner",
        activation: cfg.policy.activation,
        actor_hidden: cfg.policy.actor_hidden.clone(),
        critic_hidden: cfg.policy.critic_hidden.clone(),
        observation: layout.len,
        samples: rollout.len(),
        minibatches: cfg.ppo.minibatches,
        threads: rayon::current_num_threads(),
        epoch_s,
        samples_per_s: rollout.len() as f64 / best,
        peak_rss_mib: peak_rss_mib(),
    }
}

fn peak_rss_mib() -> Option<f64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kib: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib / 1024.0)
}
