//! xnav: one navigation policy for many robot bodies (X-Nav, Wang et al., RA-L 2025), trained
//! and evaluated on a CPU. See `../shared/DESIGN.md` for the pipeline and the module map.

pub mod bench;
pub mod config;
pub mod distill;
pub mod draw;
pub mod embodiment;
pub mod env;
pub mod error;
pub mod eval;
pub mod export;
pub mod nn;
pub mod obs;
pub mod physics;
pub mod policy;
pub mod preview;
pub mod rl;
pub mod run;
pub mod runtime;
pub mod sensors;
pub mod task;
pub mod terrain;

pub use error::{Error, Result};
