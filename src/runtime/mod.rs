//! The shipped policy on a robot: `xnav run` serves a robot over a small TCP protocol
//! (`protocol`, specified in `docs/protocol.md`), one `session` per connection keeping the
//! policy's state exactly as `xnav eval` does; `xnav sim-robot` plays the robot with the
//! simulator (`client`), so that the closed loop can be checked against the in-process
//! evaluation.

pub mod client;
pub mod protocol;
pub mod server;
pub mod session;

pub use client::RemotePolicy;
pub use server::{bind, serve, Latency, ServeOptions, BUDGET_MS};
pub use session::{Session, SessionConfig};
