//! What `xnav eval` reports: a summary per (policy, robot), the Table-I layout on stdout, and
//! the JSON document.

use super::metrics::{mean, spl, success_rate, TrialResult};
use serde::Serialize;
use std::collections::BTreeMap;

/// One policy on one robot.
#[derive(Clone, Debug, Serialize)]
pub struct Summary {
    pub policy: String,
    pub robot: String,
    pub trials: usize,
    /// Success rate and SPL, fractions in [0, 1].
    pub sr: f64,
    pub spl: f64,
    /// Success rate per curriculum level.
    pub sr_per_level: BTreeMap<usize, f64>,
    /// Share of trials with at least one contact, and contacts per trial.
    pub collision_rate: f64,
    pub collisions_per_trial: f64,
    /// Mean over successful trials of the time to first reach the goal, s.
    pub time_to_goal_s: Option<f64>,
    /// Mean path driven and mean geodesic shortest path, m.
    pub path_length_m: f64,
    pub geodesic_m: f64,
    pub out_of_bounds: usize,
    /// Trials left out because no start and goal with a path for this robot were found.
    pub infeasible: usize,
    pub wall_s: f64,
}

impl Summary {
    pub fn new(
        policy: &str,
        robot: &str,
        results: &[TrialResult],
        infeasible: usize,
        wall_s: f64,
    ) -> Self {
        let mut levels: BTreeMap<usize, Vec<TrialResult>> = BTreeMap::new();
        for r in results {
            levels.entry(r.level).or_default().push(r.clone());
        }
        let successes: Vec<f64> = results
            .iter()
            .filter_map(|r| r.time_to_goal.filter(|_| r.success))
            .map(f64::from)
            .collect();
        Summary {
            policy: policy.to_string(),
            robot: robot.to_string(),
            trials: results.len(),
            sr: success_rate(results),
            spl: spl(results),
            sr_per_level: levels.iter().map(|(l, r)| (*l, success_rate(r))).collect(),
            collision_rate: mean(results.iter().map(|r| (r.collisions > 0) as u8 as f64)),
            collisions_per_trial: mean(results.iter().map(|r| r.collisions as f64)),
            time_to_goal_s: (!successes.is_empty()).then(|| mean(successes.into_iter())),
            path_length_m: mean(results.iter().map(|r| r.path_length as f64)),
            geodesic_m: mean(results.iter().map(|r| r.geodesic as f64)),
            out_of_bounds: results.iter().filter(|r| r.out_of_bounds).count(),
            infeasible,
            wall_s,
        }
    }
}

/// The paper's Table I: a row per policy, SR (%) and SPL per robot.
pub fn table(results: &[Summary]) -> String {
    let mut robots: Vec<&str> = Vec::new();
    let mut policies: Vec<&str> = Vec::new();
    for r in results {
        if !robots.contains(&r.robot.as_str()) {
            robots.push(&r.robot);
        }
        if !policies.contains(&r.policy.as_str()) {
            policies.push(&r.policy);
        }
    }
    let mut out = format!("{:<12}", "policy");
    for robot in &robots {
        out += &format!(" | {:^15}", robot);
    }
    out += &format!("\n{:<12}", "");
    for _ in &robots {
        out += &format!(" | {:>6} {:>8}", "SR %", "SPL");
    }
    out += "\n";
    for policy in &policies {
        out += &format!("{:<12}", policy);
        for robot in &robots {
            match results
                .iter()
                .find(|r| r.policy == *policy && r.robot == *robot)
            {
                Some(r) => out += &format!(" | {:>6.1} {:>8.3}", 100.0 * r.sr, r.spl),
                None => out += &format!(" | {:>15}", "-"),
            }
        }
        out += "\n";
    }
    out
}
