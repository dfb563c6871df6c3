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
    /// The keys the command line overrides: the envs' count, their seed, and the run's.
    fn run_keys(&mut self) -> (&mut usize, &mut u64, &mut TrainConfig);

    /// Overrides the envs' count and the seed of the envs and of the run (CLI flags).
    fn override_run(&mut self, num_envs: Option<usize>, seed: Option<u64>) {
        let (n, env_seed, train) = self.run_keys();
        if let Some(k) = num_envs {
            *n = k;
        }
        if let Some(s) = seed {
            *env_seed = s;
            train.seed = s;
        }
    }
}

impl TrainTask for LocoConfig {
    type Env = QuadrupedEnv;

    fn training_env(&self) -> Result<QuadrupedEnv> {
        QuadrupedEnv::training(self, false)
    }

    fn ppo(&self) -> &PpoConfig {
        &self.ppo
    }

    fn run(&self) -> &TrainConfig {
        &self.train
    }

    fn run_keys(&mut self) -> (&mut usize, &mut u64, &mut TrainConfig) {
        let e = &mut self.sim.env;
        (&mut e.num_envs, &mut e.seed, &mut self.train)
    }
}
