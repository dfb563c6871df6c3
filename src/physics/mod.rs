//! Rigid-body physics: one rapier world per environment, holding one body and the obstacles of
//! the subfield it drives on.

mod drive;
mod world;

pub use drive::{DiffDrive, DriveState, Wrench, G};
pub use world::WheeledSim;
