//! Stage 1: PPO experts with privileged observations. `storage` holds a rollout and its GAE,
//! `ppo` the update, `trainer` one iteration on any task's envs (`task`; the wheeled one in `wheeled`), `runner`
//! the whole run.

pub mod ppo;
pub mod runner;
pub mod storage;
pub mod task;
pub mod trainer;
mod wheeled;

pub use runner::{train, RunOptions, RunSummary, CURVE};
pub use task::TrainTask;
pub use trainer::Trainer;
pub use wheeled::WheelTraining;
