//! Stage 1: PPO experts with privileged observations. `storage` holds a rollout and its GAE,
//! `ppo` the update, `trainer` one iteration on the envs, `runner` the whole run.

pub mod ppo;
pub mod runner;
pub mod storage;
pub mod trainer;

pub use runner::{train, RunOptions, RunSummary, CURVE};
pub use trainer::Trainer;
