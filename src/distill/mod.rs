//! Stage 2: multi-expert DAgger into Nav-ACT (`xnav distill`), and offline behaviour cloning
//! for the ablation.

mod buffer;
pub mod chunks;
mod dagger;
mod group;
mod learner;
mod legs;
mod runner;
mod wheeled;

pub use buffer::{Aggregate, Batch};
pub use dagger::{Dagger, DistillState, DistillStats, Mode};
pub use group::{Group, Unified};
pub use learner::{chunk_loss, Learner};
pub use legs::LegGroup;
pub use runner::{distill, DistillOptions, DistillSummary, CURVE};
pub use wheeled::WheeledGroup;
