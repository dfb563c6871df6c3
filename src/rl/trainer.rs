//! One PPO iteration on any task's training envs (rsl_rl's `OnPolicyRunner.learn` body):
//! collect `steps_per_env` steps of every env with the current policy, compute GAE, update.

use super::ppo::{Ppo, UpdateStats};
use super::storage::Rollout;
use super::task::TrainTask;
use crate::env::TrainEnv;
use crate::error::Result;
use crate::nn::{device, matrix, sample_component, train_device, values, ActorCritic, Normalizer};
use crate::policy::expert::ExpertMeta;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};
use std::time::Instant;

/// What one iteration did.
#[derive(Clone, Copy, Debug, Default, Serialize)]
pub struct IterationStats {
    pub iteration: usize,
    /// Mean return of the episodes that ended in this iteration.
    pub mean_return: f32,
    /// Their share that succeeded (`Transition::success`).
    pub success: f32,
    /// Their mean task score as a share of its maximum (`Transition::share`).
    pub goal_share: f32,
    pub episodes: usize,
    /// Mean level of the envs' steps.
    pub level: f32,
    pub exploration: bool,
    pub update: UpdateStats,
    /// The policy's standard deviation, mean over the action's dimensions.
    pub action_std: f32,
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
    /// The policy the run was warm-started from and its iteration (`Trainer::warm_start`),
    /// so that a resumed leg's provenance still names it.
    #[serde(default)]
    pub warm_start: Option<(String, usize)>,
}

pub struct Trainer<C: TrainTask> {
    pub cfg: C,
    pub env: C::Env,
    pub ppo: Ppo,
    pub normalizer: Normalizer,
    pub layout: C::Layout,
    rollout: Rollout,
    rng: ChaCha8Rng,
    returns: Vec<f32>,
    levels: Vec<usize>,
    pub iteration: usize,
    pub env_steps: u64,
    /// The checkpoint a warm-started run took its weights from, and that checkpoint's iteration.
    pub warm_start: Option<(String, usize)>,
}

impl<C: TrainTask> Trainer<C> {
    /// A fresh run: envs, a randomly initialised actor-critic (seeded by `train.seed`).
    pub fn new(cfg: &C) -> Result<Self> {
        let env = cfg.training_env()?;
        let layout = cfg.layout();
        let d = C::row_len(&layout);
        let dev = train_device();
        dev.seed(cfg.run().seed);
        let model = ActorCritic::new(d, C::ACTIONS, cfg.net(), &dev);
        let ppo = Ppo::new(model, cfg.ppo().clone(), dev);
        let n = env.num_envs();
        let mut rng = ChaCha8Rng::seed_from_u64(cfg.run().seed);
        rng.set_stream(u64::MAX);
        let levels = env.transitions().iter().map(|t| t.level).collect();
        Ok(Trainer {
            rollout: Rollout::new(cfg.ppo().steps_per_env, n, d, C::ACTIONS),
            normalizer: Normalizer::new(d),
            cfg: cfg.clone(),
            env,
            ppo,
            layout,
            rng,
            returns: vec![0.0; n],
            levels,
            iteration: 0,
            env_steps: 0,
            warm_start: None,
        })
    }

    /// One iteration: a rollout, then the PPO update.
    pub fn iteration(&mut self) -> IterationStats {
        let t0 = Instant::now();
        let infer = self.ppo.inference();
        let dev = device();
        let (n, d, a) = (self.env.num_envs(), C::row_len(&self.layout), C::ACTIONS);
        let log_std: Vec<f32> = self.ppo.model.std().iter().map(|s| s.ln()).collect();
        self.rollout.log_std.clone_from(&log_std);
        let steps = self.cfg.ppo().steps_per_env;
        let gamma = self.cfg.ppo().gamma;
        let mut rows = vec![0.0f32; n * d];
        let (mut ended, mut successes, mut return_sum, mut share_sum) = (0usize, 0usize, 0.0, 0.0);
        let mut level_sum = 0usize;
        for t in 0..steps {
            self.env.observe(&mut rows);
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
            }
            self.env.step(&r.actions[base * a..(base + n) * a]);
            for (i, tr) in self.env.transitions().iter().enumerate() {
                let mut reward = tr.reward;
                self.returns[i] += reward;
                level_sum += tr.level;
                self.levels[i] = tr.level;
                if tr.time_out {
                    reward += gamma * r.values[base + i];
                }
                r.rewards[base + i] = reward;
                r.dones[base + i] = tr.done;
                if tr.done {
                    ended += 1;
                    successes += tr.success as usize;
                    return_sum += self.returns[i];
                    share_sum += tr.share;
                    self.returns[i] = 0.0;
                }
            }
        }
        self.env.observe(&mut rows);
        self.normalizer.apply(&mut rows);
        let last_values = values(infer.value(matrix(rows, n, d, &dev)));
        self.rollout
            .compute_returns(&last_values, gamma, self.cfg.ppo().lambda);
        let env_s = t0.elapsed().as_secs_f64();

        let t1 = Instant::now();
        let actor = self.iteration >= self.cfg.ppo().critic_warmup;
        let update = self.ppo.update(&self.rollout, &mut self.rng, actor);
        let learner_s = t1.elapsed().as_secs_f64();

        self.env_steps += (steps * n) as u64;
        self.iteration += 1;
        let per = |x: f32| {
            if ended > 0 {
                x / ended as f32
            } else {
                f32::NAN
            }
        };
        self.env.end_rollout(ended, share_sum, self.env_steps);
        let std_now = self.ppo.model.std();
        IterationStats {
            iteration: self.iteration,
            mean_return: per(return_sum),
            success: per(successes as f32),
            goal_share: per(share_sum),
            episodes: ended,
            level: level_sum as f32 / (steps * n) as f32,
            exploration: self.env.exploration(),
            update,
            action_std: std_now.iter().sum::<f32>() / std_now.len() as f32,
            env_s,
            learner_s,
            env_steps: self.env_steps,
        }
    }

    /// The checkpoint's metadata for the current weights.
    pub fn meta(&self, commit: String, metrics: serde_json::Value) -> ExpertMeta<C> {
        ExpertMeta {
            format: C::FORMAT.into(),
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
            exploration: self.env.exploration(),
            env_steps: self.env_steps,
            wall_s,
            levels: self.levels.clone(),
            rng_word_pos: self.rng.get_word_pos().to_string(),
            warm_start: self.warm_start.clone(),
        }
    }

    /// Starts from another run's weights (actor, critic and action noise) at iteration 0: a
    /// fresh optimiser, schedule and curriculum, and a fresh normaliser, so that the inputs are
    /// standardised over this run's bodies (a large class's masses are not a small one's).
    pub fn warm_start(&mut self, model: ActorCritic, from: String, iteration: usize) {
        self.ppo.model = model;
        self.warm_start = Some((from, iteration));
    }

    /// Continues from a checkpoint: its weights, optimiser, normaliser, schedule, sampling
    /// stream and exploration switch; the envs start new episodes on their saved levels.
    pub fn restore(
        &mut self,
        model: ActorCritic,
        optim: burn::optim::ModuleOptimizer,
        meta: ExpertMeta<C>,
        state: &ResumeState,
    ) {
        self.ppo.model = model;
        self.ppo.optim = optim;
        self.ppo.learning_rate = state.learning_rate;
        self.normalizer = meta.normalizer;
        self.iteration = state.iteration;
        self.env_steps = state.env_steps;
        self.env.set_exploration(state.exploration);
        self.warm_start.clone_from(&state.warm_start);
        if let Ok(pos) = state.rng_word_pos.parse::<u128>() {
            self.rng.set_word_pos(pos);
        }
        for (i, &level) in state.levels.iter().enumerate().take(self.env.num_envs()) {
            self.env.place_on_level(i, level);
            self.levels[i] = level;
        }
        self.returns.fill(0.0);
    }
}
