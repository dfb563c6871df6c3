//! Rigid-body physics: one rapier world per environment, holding one body and the obstacles of
//! the subfield it drives on.

mod drive;
mod ground;
mod quadruped;
mod world;

pub use drive::{DiffDrive, DriveState, Wrench, G};
pub use ground::ground_colliders;
pub use quadruped::{Dynamics, JointState, QuadrupedSim};
pub use world::WheeledSim;
