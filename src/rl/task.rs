//! `TrainTask`: a configuration PPO can train an expert on. It says what the expert reads and
//! does (`ExpertSpec`), builds the training envs, and holds the sections every run reads.

use crate::config::{LocoConfig, PpoConfig, TrainConfig};
use crate::env::{QuadrupedEnv, TrainEnv};
use crate::error::Result;
use crate::obs::ExpertSpec;

pub trait TrainTask: ExpertSpec {
    type Env: TrainEnv;
    /// Training envs: rewards, the curriculum, a fresh body per episode.
    fn training_env(&self) -> Result<Self::Env>;
    fn ppo(&self) -> &PpoConfig;
    fn run(&self) -> &TrainConfig;
    /// Overrides the envs' count and the seed of the envs and of the run (CLI flags).
    fn override_run(&mut self, num_envs: Option<usize>, seed: Option<u64>);
}

impl TrainTask for LocoConfig {
    type Env = QuadrupedEnv;

    fn training_env(&self) -> Result<QuadrupedEnv> {
        QuadrupedEnv::training(self)
    }

    fn ppo(&self) -> &PpoConfig {
        &self.ppo
    }

    fn run(&self) -> &TrainConfig {
        &self.train
    }

    fn override_run(&mut self, num_envs: Option<usize>, seed: Option<u64>) {
        if let Some(n) = num_envs {
            self.sim.env.num_envs = n;
        }
        if let Some(s) = seed {
            self.sim.env.seed = s;
            self.train.seed = s;
        }
    }
}
