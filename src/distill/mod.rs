//! Stage 2: multi-expert DAgger into Nav-ACT (`xnav distill`), and offline behaviour cloning
//! for the ablation.

mod buffer;
pub mod chunks;
mod dagger;
mod learner;
mod runner;

pub use buffer::{Aggregate, Batch};
pub use dagger::{Dagger, DistillState, DistillStats, Mode};
pub use learner::{chunk_loss, Learner};
pub use runner::{distill, DistillOptions, DistillSummary, CURVE};
