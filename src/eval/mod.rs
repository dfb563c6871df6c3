//! `xnav eval`: the paper's protocol (§VI-A), success rate and SPL with geodesic shortest paths,
//! for named robots, random bodies of the training distribution, or a user's URDF, against any
//! `Policy` (the oracle among them), and the class of every trial's ending.

pub mod failure;
mod geodesic;
pub mod legs;
mod metrics;
mod oracle;
mod plot;
mod protocol;
mod report;
pub mod run;
pub mod tracking;

pub use failure::TrialClass;
pub use geodesic::FreeMap;
pub use legs::{evaluate_legs, LegPolicy, LegRobot};
pub use metrics::{spl, success_rate, TrialBody, TrialResult};
pub use oracle::Oracle;
pub use plot::{Layouts, PathPlot};
pub use protocol::{CameraChoice, Protocol, RobotChoice, LAYOUTS, MAX_STEPS};
pub use report::{kind_table, level_table, table, KindFigures, Summary};
pub use tracking::{size_class, track, Tracking, TrackingSpec};

use crate::config::WheelConfig;
use crate::env::RaySource;
use crate::error::Result;
use crate::policy::Policy;
use std::sync::Arc;
use std::time::Instant;

/// Evaluates `policy` on each of `robots` (name, choice) under `protocol`; adds each robot's
/// first trials' paths to `plot` when given.
pub fn evaluate(
    cfg: &WheelConfig,
    protocol: &Protocol,
    robots: &[(String, RobotChoice)],
    policy: &mut dyn Policy,
    rays: RaySource,
    mut plot: Option<&mut PathPlot>,
) -> Result<Vec<Summary>> {
    let sim = protocol.sim_config(cfg);
    let grid = Arc::new(protocol.layouts(&sim));
    let mut summaries = Vec::new();
    for (name, robot) in robots {
        let t0 = Instant::now();
        let (trials, infeasible) = protocol.trials(&sim, &grid, robot);
        let bar = run::progress_bar(trials.len());
        bar.set_prefix(name.clone());
        let (results, robot_paths) = run::run(&sim, grid.clone(), &trials, rays, policy, &bar);
        bar.finish_and_clear();
        summaries.push(Summary::new(
            &policy.name(),
            name,
            &results,
            infeasible,
            t0.elapsed().as_secs_f64(),
        ));
        if let Some(plot) = plot.as_deref_mut() {
            plot.add(
                Layouts::Wheeled(grid.clone()),
                &policy.name(),
                name,
                robot_paths,
            );
        }
    }
    Ok(summaries)
}
