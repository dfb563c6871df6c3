//! What `xnav eval` reports: a summary per (policy, robot), the Table-I layout on stdout, the
//! table of trial classes per level, and the JSON document.

use super::failure::TrialClass;
use super::metrics::{mean, median, spl, success_rate, TrialResult};
use crate::task::Fall;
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
    /// SPL per curriculum level.
    pub spl_per_level: BTreeMap<usize, f64>,
    /// The share of trials in each class (`failure`), over all trials and per level; every
    /// class is listed, 0 where no trial fell in it.
    pub classes: BTreeMap<TrialClass, f64>,
    pub classes_per_level: BTreeMap<usize, BTreeMap<TrialClass, f64>>,
    /// Share of trials with at least one contact, and contacts per trial.
    pub collision_rate: f64,
    pub collisions_per_trial: f64,
    /// Mean over successful trials of the time to first reach the goal, s.
    pub time_to_goal_s: Option<f64>,
    /// Mean path driven and mean geodesic shortest path, m.
    pub path_length_m: f64,
    pub geodesic_m: f64,
    pub out_of_bounds: usize,
    /// The share of trials that ended in a fall (quadrupeds; 0 for wheels), and the median
    /// time into the trial at which they fell, s.
    pub fall_rate: f64,
    pub time_to_fall_s: Option<f64>,
    /// The share of trials felled by each cause (`task::Fall`); they sum to `fall_rate`.
    pub falls_by_cause: BTreeMap<Fall, f64>,
    /// The share of trials that fell after having come within the goal tolerance (a fall
    /// while stopping or standing at the goal).
    pub fell_after_arrival: f64,
    /// Trials left out because no start and goal with a path for this robot were found.
    pub infeasible: usize,
    pub wall_s: f64,
    /// Per terrain kind of the layouts (the quadrupeds' trials; empty on wheels).
    #[serde(skip_serializing_if = "BTreeMap::is_empty")]
    pub per_kind: BTreeMap<&'static str, KindFigures>,
    /// Every trial's outcome, in trial order.
    pub trial_results: Vec<TrialResult>,
}

/// SR, SPL and fall rate over one terrain kind's trials.
#[derive(Clone, Debug, Serialize)]
pub struct KindFigures {
    pub trials: usize,
    pub sr: f64,
    pub spl: f64,
    pub fall_rate: f64,
    pub falls_by_cause: BTreeMap<Fall, f64>,
    /// The share of the trials that fell after first reaching the goal tolerance.
    pub fell_after_arrival: f64,
}

impl KindFigures {
    fn new(results: &[TrialResult]) -> Self {
        KindFigures {
            trials: results.len(),
            sr: success_rate(results),
            spl: spl(results),
            fall_rate: fall_rate(results),
            falls_by_cause: falls_by_cause(results),
            fell_after_arrival: fell_after_arrival(results),
        }
    }
}

/// The share of `results` that fell after first coming within the goal tolerance.
fn fell_after_arrival(results: &[TrialResult]) -> f64 {
    mean(
        results
            .iter()
            .map(|r| (r.fell() && r.time_to_goal.is_some()) as u8 as f64),
    )
}

fn fall_rate(results: &[TrialResult]) -> f64 {
    mean(results.iter().map(|r| r.fell() as u8 as f64))
}

/// The share of `results` felled by each cause, every cause listed.
fn falls_by_cause(results: &[TrialResult]) -> BTreeMap<Fall, f64> {
    let n = results.len().max(1) as f64;
    Fall::tally(results.iter().map(|r| r.fall))
        .into_iter()
        .map(|(c, k)| (c, k as f64 / n))
        .collect()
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
        let mut kinds: BTreeMap<&'static str, Vec<TrialResult>> = BTreeMap::new();
        for r in results {
            levels.entry(r.level).or_default().push(r.clone());
            if let Some(kind) = r.kind {
                kinds.entry(kind.name()).or_default().push(r.clone());
            }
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
            spl_per_level: levels.iter().map(|(l, r)| (*l, spl(r))).collect(),
            classes: class_shares(results),
            classes_per_level: levels.iter().map(|(l, r)| (*l, class_shares(r))).collect(),
            collision_rate: mean(results.iter().map(|r| (r.collisions > 0) as u8 as f64)),
            collisions_per_trial: mean(results.iter().map(|r| r.collisions as f64)),
            time_to_goal_s: (!successes.is_empty()).then(|| mean(successes.into_iter())),
            path_length_m: mean(results.iter().map(|r| r.path_length as f64)),
            geodesic_m: mean(results.iter().map(|r| r.geodesic as f64)),
            out_of_bounds: results.iter().filter(|r| r.out_of_bounds).count(),
            fall_rate: fall_rate(results),
            falls_by_cause: falls_by_cause(results),
            time_to_fall_s: median(results.iter().filter_map(|r| r.time_to_fall)),
            fell_after_arrival: fell_after_arrival(results),
            infeasible,
            wall_s,
            per_kind: kinds
                .iter()
                .map(|(k, r)| (*k, KindFigures::new(r)))
                .collect(),
            trial_results: results.to_vec(),
        }
    }
}

/// The share of `results` in each class.
fn class_shares(results: &[TrialResult]) -> BTreeMap<TrialClass, f64> {
    TrialClass::ALL
        .iter()
        .map(|&c| (c, mean(results.iter().map(|r| (r.class == c) as u8 as f64))))
        .collect()
}

/// One summary per level: a row per level and one for all, with SR (%), SPL and the share of
/// the row's trials in each class (%).
pub fn level_table(s: &Summary) -> String {
    let width = |c: TrialClass| c.name().len().max(6);
    let mut out = format!(
        "{} on {}, per level (classes in % of trials)\n",
        s.policy, s.robot
    );
    out += &format!("{:<6} {:>6} {:>6}", "level", "SR %", "SPL");
    for c in TrialClass::ALL {
        out += &format!(" {:>w$}", c.name(), w = width(c));
    }
    out += "\n";
    let rows = s
        .classes_per_level
        .iter()
        .map(|(l, shares)| (l.to_string(), s.sr_per_level[l], s.spl_per_level[l], shares))
        .chain([("all".to_string(), s.sr, s.spl, &s.classes)]);
    for (label, sr, spl, shares) in rows {
        out += &format!("{label:<6} {:>6.1} {spl:>6.3}", 100.0 * sr);
        for c in TrialClass::ALL {
            out += &format!(" {:>w$.1}", 100.0 * shares[&c], w = width(c));
        }
        out += "\n";
    }
    out
}

/// A row per terrain kind of the layouts and one for all: trials, SR (%), SPL, falls (%), the
/// falls after reaching the goal, and falls by cause (% of the row's trials); empty where the
/// trials carry no kind (wheels).
pub fn kind_table(s: &Summary) -> String {
    if s.per_kind.is_empty() {
        return String::new();
    }
    let mut out = format!("{} on {}, per terrain kind\n", s.policy, s.robot);
    out += &format!(
        "{:<16} {:>6} {:>6} {:>6} {:>7} {:>8}",
        "kind", "trials", "SR %", "SPL", "falls %", "at goal"
    );
    for c in Fall::ALL {
        out += &format!(" {:>8}", c.name());
    }
    out += "\n";
    let rows = s.per_kind.iter().map(|(kind, k)| (*kind, k));
    let all = KindFigures::new(&s.trial_results);
    for (kind, k) in rows.chain([("all", &all)]) {
        out += &format!(
            "{kind:<16} {:>6} {:>6.1} {:>6.3} {:>7.1} {:>8.1}",
            k.trials,
            100.0 * k.sr,
            k.spl,
            100.0 * k.fall_rate,
            100.0 * k.fell_after_arrival
        );
        for c in Fall::ALL {
            out += &format!(" {:>8.1}", 100.0 * k.falls_by_cause[&c]);
        }
        out += "\n";
    }
    out
}

/// The paper's Table I: a row per policy, SR (%) and SPL per robot, and the fall rate (%)
/// where a robot fell.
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
    let falls = results.iter().any(|r| r.fall_rate > 0.0);
    let width = if falls { 23 } else { 15 };
    let mut out = format!("{:<12}", "policy");
    for robot in &robots {
        out += &format!(" | {:^width$}", robot);
    }
    out += &format!("\n{:<12}", "");
    for _ in &robots {
        out += &format!(" | {:>6} {:>8}", "SR %", "SPL");
        if falls {
            out += &format!(" {:>7}", "fall %");
        }
    }
    out += "\n";
    for policy in &policies {
        out += &format!("{:<12}", policy);
        for robot in &robots {
            match results
                .iter()
                .find(|r| r.policy == *policy && r.robot == *robot)
            {
                Some(r) => {
                    out += &format!(" | {:>6.1} {:>8.3}", 100.0 * r.sr, r.spl);
                    if falls {
                        out += &format!(" {:>7.1}", 100.0 * r.fall_rate);
                    }
                }
                None => out += &format!(" | {:>width$}", "-"),
            }
        }
        out += "\n";
    }
    out
}
