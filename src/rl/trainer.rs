//! One PPO iteration on the wheeled envs (rsl_rl's `OnPolicyRunner.learn` body): collect
//! `steps_per_env` steps of every env with the current policy, compute GAE, update.

use super::ppo::{Ppo, UpdateStats};
use super::storage::Rollout;
use crate::config::WheelConfig;
use crate::env::{RaySource, VecEnv};
use crate::nn::{device, matrix, sample_component, train_device, values, ActorCritic, Normalizer};
use crate::obs::{ExpertLayout, WHEELED_ACTION};
use crate::policy::expert::{command, ExpertMeta, FORMAT};
use crate::task::Outcome;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::time::Instant;

/// What one iteration did.
#[derive(Clone, Copy, Debug, Default, Serialize)]
pub struct IterationStats {
    pub iteration: usize,
    /// Mean return of the episodes that ended in this iteration.
    pub mean_return: f32,
    /// Their share that ended within the goal tolerance.
    pub success: f32,
    /// Their mean goal reward as a share of its maximum.
    pub goal_share: f32,
    pub episodes: usize,
    /// Mean level of the envs' steps.
    pub level: f32,
    pub exploration: bool,
    pub update: UpdateStats,
    pub std_v: f32,
    pub std_w: f32,
    pub env_s: f64,
    pub learner_s: f64,
    /// Env steps since the run began.
    pub env_steps: u64,
}

/// The state a resumed run continues from, beside the checkpoint (`NAME.train.json`).
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct ResumeState {
    pub iteration: usize,
    pub learning_rate: f64,
    pub exploration: bool,
    pub env_steps: u64,
    pub wall_s: f64,
    /// Each env's curriculum level.
    pub levels: Vec<usize>,
    /// The position of the sampling stream, as a decimal string (a u128).
    pub rng_word_pos: String,
}

pub struct Trainer {
    pub cfg: WheelConfig,
    pub env: VecEnv,
    pub ppo: Ppo,
    pub normalizer: Normalizer,
    pub layout: ExpertLayout,
    rollout: Rollout,
    rng: ChaCha8Rng,
    last_actions: Vec<[f32; 2]>,
    returns: Vec<f32>,
    levels: Vec<usize>,
    pub exploration: bool,
    /// Goal shares of the episodes ended since the last exploration check, and their count.
    goal_window: (f32, usize),
    pub iteration: usize,
    pub env_steps: u64,
}

impl Trainer {
    /// A fresh run: envs, a randomly initialised actor-critic (seeded by `train.seed`).
    pub fn new(cfg: &WheelConfig) -> Self {
        let env = VecEnv::training(cfg, RaySource::Off);
        let layout = ExpertLayout::of(cfg);
        let dev = train_device();
        dev.seed(cfg.train.seed);
        let model = ActorCritic::new(layout.len, WHEELED_ACTION, &cfg.policy, &dev);
        let ppo = Ppo::new(model, cfg.ppo.clone(), dev);
        let n = env.num_envs();
        let mut rng = ChaCha8Rng::seed_from_u64(cfg.train.seed);
        rng.set_stream(u64::MAX);
        let levels = (0..n).map(|i| env.subfield(i).level).collect();
        Trainer {
            rollout: Rollout::new(cfg.ppo.steps_per_env, n, layout.len, WHEELED_ACTION),
            normalizer: Normalizer::new(layout.len),
            cfg: cfg.clone(),
            env,
            ppo,
            layout,
            rng,
            last_actions: vec![[0.0; 2]; n],
            returns: vec![0.0; n],
            levels,
            exploration: true,
            goal_window: (0.0, 0),
            iteration: 0,
            env_steps: 0,
        }
    }

    /// The expert rows of the current observations, before normalisation.
    fn expert_rows(&self, out: &mut [f32]) {
        let env = &self.env;
        let sensors = env.layout();
        let obs = env.obs();
        let l = &self.layout;
        out.par_chunks_mut(l.len).enumerate().for_each(|(i, row)| {
            let src = &obs[i * sensors.len..(i + 1) * sensors.len];
            l.fill(sensors, src, self.last_actions[i], env.body(i), row);
        });
    }

    /// One iteration: a rollout, then the PPO update.
    pub fn iteration(&mut self) -> IterationStats {
        let t0 = Instant::now();
        let infer = self.ppo.inference();
        let dev = device();
        let (n, d, a) = (self.env.num_envs(), self.layout.len, WHEELED_ACTION);
        let log_std: Vec<f32> = self.ppo.model.std().iter().map(|s| s.ln()).collect();
        self.rollout.log_std.clone_from(&log_std);
        let gamma = self.cfg.ppo.gamma;
        let mut rows = vec![0.0f32; n * d];
        let mut commands = vec![0.0f32; 2 * n];
        let (mut ended, mut successes, mut return_sum, mut goal_sum) = (0usize, 0usize, 0.0, 0.0);
        let mut level_sum = 0usize;
        for t in 0..self.cfg.ppo.steps_per_env {
            self.expert_rows(&mut rows);
            self.normalizer.update(&rows);
            self.normalizer.apply(&mut rows);
            let obs = matrix(rows.clone(), n, d, &dev);
            let means = values(infer.policy(obs.clone()).mean);
            let vals = values(infer.value(obs));
            let r = &mut self.rollout;
            let base = t * n;
            r.obs[base * d..(base + n) * d].copy_from_slice(&rows);
            for i in 0..n {
                let mut lp = 0.0;
                for k in 0..a {
                    let (act, term) = sample_component(means[i * a + k], log_std[k], &mut self.rng);
                    r.actions[(base + i) * a + k] = act;
                    r.means[(base + i) * a + k] = means[i * a + k];
                    lp += term;
                }
                r.log_probs[base + i] = lp;
                r.values[base + i] = vals[i];
                let act = &r.actions[(base + i) * a..(base + i + 1) * a];
                let clipped = [act[0].clamp(-1.0, 1.0), act[1].clamp(-1.0, 1.0)];
                let body = self.env.body(i);
                let limits = (body.max_lin_vel, body.max_ang_vel);
                let (v, w) = command(clipped, limits, &self.cfg.policy);
                commands[2 * i] = v;
                commands[2 * i + 1] = w;
                self.last_actions[i] = clipped;
            }
            self.env.step(&commands);
            for (i, info) in self.env.infos().iter().enumerate() {
                let mut reward = info.reward;
                self.returns[i] += reward;
                level_sum += info.level;
                self.levels[i] = info.level;
                let done = info.outcome != Outcome::Running;
                if info.outcome == Outcome::TimeOut {
                    reward += gamma * r.values[base + i];
                }
                r.rewards[base + i] = reward;
                r.dones[base + i] = done;
                if done {
                    ended += 1;
                    successes += info.success as usize;
                    return_sum += self.returns[i];
                    goal_sum += info.goal_share;
                    self.returns[i] = 0.0;
                    self.last_actions[i] = [0.0; 2];
                }
            }
        }
        self.expert_rows(&mut rows);
        self.normalizer.apply(&mut rows);
        let last_values = values(infer.value(matrix(rows, n, d, &dev)));
        self.rollout
            .compute_returns(&last_values, gamma, self.cfg.ppo.lambda);
        let env_s = t0.elapsed().as_secs_f64();

        let t1 = Instant::now();
        let update = self.ppo.update(&self.rollout, &mut self.rng);
        let learner_s = t1.elapsed().as_secs_f64();

        let steps = self.cfg.ppo.steps_per_env;
        self.env_steps += (steps * n) as u64;
        self.iteration += 1;
        let per = |x: f32| {
            if ended > 0 {
                x / ended as f32
            } else {
                f32::NAN
            }
        };
        let goal_share = per(goal_sum);
        self.update_exploration(goal_sum, ended);
        let std_now = self.ppo.model.std();
        IterationStats {
            iteration: self.iteration,
            mean_return: per(return_sum),
            success: per(successes as f32),
            goal_share,
            episodes: ended,
            level: level_sum as f32 / (steps * n) as f32,
            exploration: self.exploration,
            update,
            std_v: std_now[0],
            std_w: std_now[1],
            env_s,
            learner_s,
            env_steps: self.env_steps,
        }
    }

    /// Switches the exploration bias off once the mean goal share of the last `num_envs`
    /// episodes reaches `reward.exploration_until`, counting only episodes that began after the
    /// first, shortened ones (about one episode length into the run).
    fn update_exploration(&mut self, goal_sum: f32, ended: usize) {
        let warm = self.env_steps >= (self.env.num_envs() as u64) * self.cfg.episode_steps() as u64;
        if !self.exploration || !warm {
            return;
        }
        self.goal_window.0 += goal_sum;
        self.goal_window.1 += ended;
        if self.goal_window.1 >= self.env.num_envs() {
            let share = self.goal_window.0 / self.goal_window.1 as f32;
            if share >= self.cfg.reward.exploration_until {
                self.exploration = false;
                self.env.set_exploration(false);
            }
            self.goal_window = (0.0, 0);
        }
    }

    /// The checkpoint's metadata for the current weights.
    pub fn meta(&self, commit: String, metrics: serde_json::Value) -> ExpertMeta {
        ExpertMeta {
            format: FORMAT.into(),
            config: self.cfg.clone(),
            layout: self.layout.clone(),
            normalizer: self.normalizer.clone(),
            iteration: self.iteration,
            commit,
            metrics,
        }
    }

    pub fn resume_state(&self, wall_s: f64) -> ResumeState {
        ResumeState {
            iteration: self.iteration,
            learning_rate: self.ppo.learning_rate,
            exploration: self.exploration,
            env_steps: self.env_steps,
            wall_s,
            levels: self.levels.clone(),
            rng_word_pos: self.rng.get_word_pos().to_string(),
        }
    }

    /// Continues from a checkpoint: its weights, optimiser, normaliser, schedule, sampling
    /// stream and exploration switch; the envs start new episodes on their saved levels.
    pub fn restore(
        &mut self,
        model: ActorCritic,
        optim: burn::optim::ModuleOptimizer,
        meta: ExpertMeta,
        state: &ResumeState,
    ) {
        self.ppo.model = model;
        self.ppo.optim = optim;
        self.ppo.learning_rate = state.learning_rate;
        self.normalizer = meta.normalizer;
        self.iteration = state.iteration;
        self.env_steps = state.env_steps;
        self.exploration = state.exploration;
        self.env.set_exploration(state.exploration);
        if let Ok(pos) = state.rng_word_pos.parse::<u128>() {
            self.rng.set_word_pos(pos);
        }
        for (i, &level) in state.levels.iter().enumerate().take(self.env.num_envs()) {
            self.env.place_on_level(i, level);
            self.levels[i] = level;
        }
        self.last_actions.fill([0.0; 2]);
        self.returns.fill(0.0);
    }
}
