//! The expert's training sections of `configs/wheel.toml`: reward weights, curriculum, the
//! networks, PPO and the run. Defaults and their sources are cited in the shipped file.

use super::Check;
use serde::{Deserialize, Serialize};

/// r = r_task · exp(c_reg · r_reg) (paper §IV-A4); every weight multiplies one named term of
/// `task::reward`.
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RewardConfig {
    pub goal: f32,
    pub goal_window_s: f32,
    pub exploration: f32,
    pub exploration_until: f32,
    pub stall: f32,
    pub tracking: f32,
    pub collision: f32,
    pub smoothness: f32,
    pub c_reg: f32,
}

/// Promotion and demotion between levels (paper §IV-A5).
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct CurriculumConfig {
    pub sigma_close: f32,
    pub sigma_far: f32,
    /// The share of episodes whose level is drawn uniformly over the rows, as the held-out
    /// trials draw theirs, instead of moved by the rule (`task::curriculum::next_level`).
    /// Defaults to 0, the paper's curriculum alone, so that earlier files and checkpoints load.
    #[serde(default)]
    pub uniform_share: f32,
}

/// The networks' activation.
#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq, Eq, clap::ValueEnum)]
#[serde(rename_all = "lowercase")]
pub enum ActivationKind {
    Relu,
    Elu,
}

#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct NetConfig {
    pub actor_hidden: Vec<usize>,
    pub critic_hidden: Vec<usize>,
    pub activation: ActivationKind,
    pub init_std: f32,
    /// Normalised actions closer to zero than this command exactly zero (`policy::expert::
    /// command`). Defaults to 0 only so that checkpoints made before the key existed load.
    #[serde(default)]
    pub action_deadband: f32,
    /// The share of the top speed a backward command reaches (`policy::expert::command`).
    /// Defaults to 1 (as fast backward as forward) only so that checkpoints made before the
    /// key existed load.
    #[serde(default = "full_reverse")]
    pub reverse_share: f32,
}

fn full_reverse() -> f32 {
    1.0
}

#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct PpoConfig {
    pub steps_per_env: usize,
    pub epochs: usize,
    pub minibatches: usize,
    pub gamma: f32,
    pub lambda: f32,
    pub clip: f32,
    pub value_coef: f32,
    pub entropy_coef: f32,
    /// Weight of the bounds loss on the mean action (`rl::ppo::bounds_loss`). Defaults to 0
    /// only so that checkpoints made before the key existed load.
    #[serde(default)]
    pub bounds_coef: f32,
    /// Iterations at the start of a run in which only the critic learns (`rl::ppo::Ppo::
    /// update`): a warm start's critic valued another task's returns, and its advantages
    /// would move the actor it took over. Defaults to 0 so that earlier files and
    /// checkpoints load.
    #[serde(default)]
    pub critic_warmup: usize,
    pub learning_rate: f64,
    pub desired_kl: f64,
    pub lr_bounds: [f64; 2],
    pub max_grad_norm: f32,
}

#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct TrainConfig {
    pub iterations: usize,
    pub checkpoint_every: usize,
    pub seed: u64,
    /// A warm start (`--init`) keeps the policy's normaliser, frozen, on the inputs it read,
    /// and standardises only the new ones (`rl::runner::warm_trainer`); false: every input
    /// is standardised afresh over the run's envs. Defaults to false, as the shipped runs
    /// were warm-started.
    #[serde(default)]
    pub keep_normalizer: bool,
    /// A warm start's action σ, the same on every joint, in place of the policy's own: a
    /// fine-tune of a policy whose σ has fallen explores again, and the KL target of the
    /// adaptive learning rate (∝ Δμ² / σ² per joint) lets its mean move farther each step.
    /// Absent: the policy's σ (the shipped runs).
    #[serde(default)]
    pub warm_std: Option<f32>,
}

impl RewardConfig {
    pub fn check(&self, c: &mut Check) {
        for (key, w) in [
            ("reward.goal", self.goal),
            ("reward.exploration", self.exploration),
            ("reward.stall", self.stall),
            ("reward.tracking", self.tracking),
            ("reward.collision", self.collision),
            ("reward.smoothness", self.smoothness),
        ] {
            c.within(key, w, 0.0, 1000.0);
        }
        c.within("reward.goal_window_s", self.goal_window_s, 0.02, 60.0);
        c.within("reward.exploration_until", self.exploration_until, 0.0, 1.0);
        c.within("reward.c_reg", self.c_reg, 0.0, 1000.0);
    }
}

impl CurriculumConfig {
    pub fn check(&self, c: &mut Check) {
        c.within("curriculum.sigma_close", self.sigma_close, 0.05, 10.0);
        c.within("curriculum.sigma_far", self.sigma_far, 0.05, 50.0);
        c.within("curriculum.uniform_share", self.uniform_share, 0.0, 1.0);
        c.holds(
            "curriculum.sigma_far",
            self.sigma_far >= self.sigma_close,
            "must be at least curriculum.sigma_close",
        );
    }
}

impl NetConfig {
    pub fn check(&self, c: &mut Check) {
        for (key, sizes) in [
            ("policy.actor_hidden", &self.actor_hidden),
            ("policy.critic_hidden", &self.critic_hidden),
        ] {
            c.holds(
                key,
                !sizes.is_empty()
                    && sizes.len() <= 8
                    && sizes.iter().all(|&s| (1..=4096).contains(&s)),
                "expected 1 to 8 layer widths, each 1..=4096",
            );
        }
        c.within("policy.init_std", self.init_std, 0.01, 10.0);
        c.holds(
            "policy.action_deadband",
            (0.0..1.0).contains(&self.action_deadband),
            "expected 0 <= value < 1",
        );
        c.within("policy.reverse_share", self.reverse_share, 0.0, 1.0);
    }
}

impl PpoConfig {
    pub fn check(&self, c: &mut Check) {
        c.within("ppo.steps_per_env", self.steps_per_env, 1, 4096);
        c.within("ppo.epochs", self.epochs, 1, 100);
        c.within("ppo.minibatches", self.minibatches, 1, 1024);
        c.within("ppo.gamma", self.gamma, 0.0, 1.0);
        c.within("ppo.lambda", self.lambda, 0.0, 1.0);
        c.within("ppo.clip", self.clip, 0.01, 1.0);
        c.within("ppo.value_coef", self.value_coef, 0.0, 100.0);
        c.within("ppo.entropy_coef", self.entropy_coef, 0.0, 1.0);
        c.within("ppo.bounds_coef", self.bounds_coef, 0.0, 100.0);
        c.within("ppo.critic_warmup", self.critic_warmup, 0, 100_000);
        c.within("ppo.desired_kl", self.desired_kl, 0.0, 1.0);
        c.range("ppo.lr_bounds", self.lr_bounds, 1e-8, 1.0);
        c.within(
            "ppo.learning_rate",
            self.learning_rate,
            self.lr_bounds[0],
            self.lr_bounds[1],
        );
        c.within("ppo.max_grad_norm", self.max_grad_norm, 0.0, 1e6);
    }
}

impl TrainConfig {
    pub fn check(&self, c: &mut Check) {
        c.within("train.iterations", self.iterations, 1, 1_000_000);
        c.within(
            "train.checkpoint_every",
            self.checkpoint_every,
            1,
            1_000_000,
        );
        if let Some(std) = self.warm_std {
            c.within("train.warm_std", std, 0.01, 5.0);
        }
    }
}
