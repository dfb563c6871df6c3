//! Running one robot's trials with a policy: all trials side by side in one `VecEnv`, each
//! stepped until its time runs out, it leaves its layout, or it has settled at the goal.

use super::failure::{classify, Ending, Trace};
use super::geodesic::FreeMap;
use super::metrics::TrialResult;
use crate::config::WheelConfig;
use crate::env::{RaySource, Trial, VecEnv};
use crate::policy::{Embodiment, Policy, Truth};
use crate::task::{at_rest, Outcome, SETTLE_STEPS};
use crate::terrain::TerrainGrid;
use indicatif::{ProgressBar, ProgressStyle};
use std::sync::Arc;

/// Trials whose paths are kept for the plot: each robot's first this many.
pub const PLOTTED: usize = 3;

/// A recorded path, for the plot: where the base went (every 5th step and the last), where
/// each contact began, and how the trial ended.
#[derive(Clone, Debug)]
pub struct Path {
    pub trial: usize,
    pub points: Vec<(f32, f32)>,
    pub collisions: Vec<(f32, f32)>,
    pub goal: (f32, f32),
    pub result: TrialResult,
}

/// Runs `trials` on `grid` with `policy`.
pub fn run(
    cfg: &WheelConfig,
    grid: Arc<TerrainGrid>,
    trials: &[Trial],
    rays: RaySource,
    policy: &mut dyn Policy,
    progress: &ProgressBar,
) -> (Vec<TrialResult>, Vec<Path>) {
    let n = trials.len();
    let mut env = VecEnv::trials(cfg, grid.clone(), trials, rays);
    let robots: Vec<Embodiment> = (0..n)
        .map(|i| Embodiment {
            body: trials[i].body.clone(),
            ray_origin: (trials[i].camera.mount.x, trials[i].camera.mount.y),
        })
        .collect();
    policy.reset(&robots, cfg.env.control_dt);
    let tolerance = cfg.task.goal_tolerance;
    let mut results: Vec<TrialResult> = (0..n)
        .map(|i| {
            let t = &trials[i];
            let field = &grid.subfields[t.subfield];
            let geodesic = FreeMap::new(&field.raster, t.body.radius())
                .shortest_path(t.episode.start, t.episode.goal)
                .expect("the protocol draws only goals with a path");
            TrialResult {
                trial: t.stream as usize,
                layout: t.subfield,
                level: field.level,
                geodesic,
                ..TrialResult::default()
            }
        })
        .collect();
    let mut paths: Vec<Path> = (0..n.min(PLOTTED))
        .map(|i| Path {
            trial: i,
            points: vec![trials[i].episode.start],
            collisions: Vec::new(),
            goal: trials[i].episode.goal,
            result: TrialResult::default(),
        })
        .collect();
    let mut settled = vec![0u32; n];
    let mut live = vec![true; n];
    let mut last = (0..n).map(|i| env.pose(i)).collect::<Vec<_>>();
    let mut touching = vec![false; n];
    let mut traces = vec![Trace::new(cfg.env.control_dt); n];
    let mut actions = vec![0.0f32; 2 * n];
    let subfields: Vec<usize> = trials.iter().map(|t| t.subfield).collect();
    let goals: Vec<(f32, f32)> = trials.iter().map(|t| t.episode.goal).collect();
    while live.iter().any(|&l| l) {
        if policy.reads_truth() {
            policy.see(&Truth {
                terrain: &grid,
                subfields: &subfields,
                goals: &goals,
                poses: &last,
            });
        }
        policy.act(env.layout(), env.obs(), &live, &mut actions);
        env.step(&actions);
        for i in 0..n {
            if !live[i] {
                continue;
            }
            let info = env.infos()[i];
            let pose = env.pose(i);
            let r = &mut results[i];
            r.steps += 1;
            r.path_length += (pose.0 - last[i].0).hypot(pose.1 - last[i].1);
            last[i] = pose;
            let path = paths.iter_mut().find(|p| p.trial == i);
            if info.collided {
                r.collision_steps += 1;
                r.collisions += !touching[i] as u32;
            }
            let began = info.collided && !touching[i];
            touching[i] = info.collided;
            let distance = env.episode(i).distance_to_goal((pose.0, pose.1));
            if distance <= tolerance && r.time_to_goal.is_none() {
                r.time_to_goal = Some(r.steps as f32 * cfg.env.control_dt);
            }
            let (v, _, w) = env.velocity(i);
            traces[i].record(pose, v, w, info.collided);
            settled[i] = if at_rest(distance, v, w, tolerance) {
                settled[i] + 1
            } else {
                0
            };
            if let Some(p) = path {
                if r.steps.is_multiple_of(5) {
                    p.points.push((pose.0, pose.1));
                }
                if began {
                    p.collisions.push((pose.0, pose.1));
                }
            }
            let ended = info.outcome != Outcome::Running || settled[i] >= SETTLE_STEPS;
            if ended {
                r.out_of_bounds = info.outcome == Outcome::OutOfBounds;
                r.final_distance = distance;
                r.success = !r.out_of_bounds && distance <= tolerance;
                r.rested = settled[i] >= SETTLE_STEPS;
                r.class = classify(
                    Ending {
                        out_of_bounds: r.out_of_bounds,
                        success: r.success,
                        rested: r.rested,
                        reached: r.time_to_goal.is_some(),
                    },
                    &traces[i],
                );
                if !env.is_finished(i) {
                    env.finish(i);
                }
                live[i] = false;
                progress.inc(1);
                if let Some(p) = paths.iter_mut().find(|p| p.trial == i) {
                    p.points.push((pose.0, pose.1));
                    p.result = r.clone();
                }
            }
        }
    }
    (results, paths)
}

/// A progress bar over `n` trials.
pub fn progress_bar(n: usize) -> ProgressBar {
    let bar = ProgressBar::new(n as u64);
    bar.set_style(
        ProgressStyle::with_template(
            "{prefix:>14} [{bar:30}] {pos}/{len} trials, {elapsed} elapsed, ETA {eta}",
        )
        .expect("a valid template")
        .progress_chars("=> "),
    );
    bar
}
