//! Running one robot's trials with a policy: all trials side by side in one env, each stepped
//! until its time runs out, it leaves its layout, it falls, or it has settled at the goal.
//! `drive` is that loop for any body behind `TrialEnv`: the wheeled `VecEnv`, or quadrupeds
//! whose (v, ω) commands a locomotion policy walks (`legs::LeggedTrials`).

use super::failure::{classify, Ending, Trace};
use super::geodesic::FreeMap;
use super::metrics::TrialResult;
use crate::config::WheelConfig;
use crate::env::{RaySource, Trial, VecEnv};
use crate::obs::SensorLayout;
use crate::policy::{DepthImage, Embodiment, Policy, Truth};
use crate::task::{at_rest, Outcome, RestWindow, SETTLE_STEPS};
use crate::terrain::{Raster, TerrainGrid};
use indicatif::{ProgressBar, ProgressStyle};
use std::sync::Arc;

/// N trial envs that take one command (v, ω) per env and write rows of `layout()`.
pub trait TrialEnv {
    fn layout(&self) -> &SensorLayout;
    fn obs(&self) -> &[f32];
    fn step(&mut self, commands: &[f32]);
    /// How env `i`'s last step left its trial, and whether its body touched an obstacle.
    fn status(&self, i: usize) -> (Outcome, bool);
    /// Env `i`'s pose `(x, y, yaw)` in its subfield and base-frame velocity `(v_x, v_y, ω)`.
    fn pose(&self, i: usize) -> (f32, f32, f32);
    fn velocity(&self, i: usize) -> (f32, f32, f32);
    /// Ends env `i`'s trial (it is no longer stepped).
    fn finish(&mut self, i: usize);
    /// Env `i`'s depth image of its last observation, where its camera renders one.
    fn depth_image(&self, _i: usize) -> Option<DepthImage<'_>> {
        None
    }
    /// Whether a trial's rest at the goal is judged by the base's displacement over the
    /// 1 s window (`task::rested_over`) instead of its instantaneous velocity: a legged base
    /// sways with every step while the robot stands, so its velocity is never below the
    /// thresholds of `task::at_rest`.
    fn rests_by_displacement(&self) -> bool {
        false
    }
}

impl TrialEnv for VecEnv {
    fn layout(&self) -> &SensorLayout {
        VecEnv::layout(self)
    }

    fn obs(&self) -> &[f32] {
        VecEnv::obs(self)
    }

    fn step(&mut self, commands: &[f32]) {
        VecEnv::step(self, commands)
    }

    fn status(&self, i: usize) -> (Outcome, bool) {
        let info = self.infos()[i];
        (info.outcome, info.collided)
    }

    fn pose(&self, i: usize) -> (f32, f32, f32) {
        VecEnv::pose(self, i)
    }

    fn velocity(&self, i: usize) -> (f32, f32, f32) {
        VecEnv::velocity(self, i)
    }

    fn finish(&mut self, i: usize) {
        if !self.is_finished(i) {
            VecEnv::finish(self, i)
        }
    }

    fn depth_image(&self, i: usize) -> Option<DepthImage<'_>> {
        VecEnv::depth_image(self, i)
    }
}

/// One trial as `drive` runs it: where it starts and ends, and its result so far (trial,
/// layout, level and geodesic filled in).
#[derive(Clone, Debug)]
pub struct TrialSetup {
    pub start: (f32, f32),
    pub goal: (f32, f32),
    pub result: TrialResult,
}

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

/// Runs the wheeled `trials` on `grid` with `policy`.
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
            walked: false,
        })
        .collect();
    let setups: Vec<TrialSetup> = trials
        .iter()
        .map(|t| {
            let field = &grid.subfields[t.subfield];
            let geodesic = FreeMap::new(&field.raster, t.body.radius())
                .shortest_path(t.episode.start, t.episode.goal)
                .expect("the protocol draws only goals with a path");
            TrialSetup {
                start: t.episode.start,
                goal: t.episode.goal,
                result: TrialResult {
                    trial: t.stream as usize,
                    layout: t.subfield,
                    level: field.level,
                    v_ref: t.episode.v_ref,
                    geodesic,
                    ..TrialResult::default()
                },
            }
        })
        .collect();
    let rasters: Vec<&Raster> = trials
        .iter()
        .map(|t| &grid.subfields[t.subfield].raster)
        .collect();
    let scene = Scene {
        setups: &setups,
        robots: &robots,
        control_dt: cfg.env.control_dt,
        tolerance: cfg.task.goal_tolerance,
        truth: Some(&rasters),
    };
    drive(&mut env, &scene, policy, progress)
}

/// What `drive` needs besides the envs: the trials, the robots as the policy sees them, the
/// control step, the goal tolerance, and for a policy that reads it the true map (each
/// trial's obstacle raster).
pub struct Scene<'a> {
    pub setups: &'a [TrialSetup],
    pub robots: &'a [Embodiment],
    pub control_dt: f32,
    pub tolerance: f32,
    pub truth: Option<&'a [&'a Raster]>,
}

/// Steps every trial of `env` with `policy` until each has ended: by time-out, leaving its
/// layout, a fall, or resting at the goal for `SETTLE_STEPS` (below `task::at_rest`'s speeds
/// at every step, or, where the env `rests_by_displacement`, within the tolerance at every
/// step and displaced by less than those speeds allow over the window).
pub fn drive(
    env: &mut impl TrialEnv,
    scene: &Scene,
    policy: &mut dyn Policy,
    progress: &ProgressBar,
) -> (Vec<TrialResult>, Vec<Path>) {
    let setups = scene.setups;
    let n = setups.len();
    policy.reset(scene.robots, scene.control_dt);
    let tolerance = scene.tolerance;
    let mut results: Vec<TrialResult> = setups.iter().map(|s| s.result.clone()).collect();
    let mut paths: Vec<Path> = (0..n.min(PLOTTED))
        .map(|i| Path {
            trial: i,
            points: vec![setups[i].start],
            collisions: Vec::new(),
            goal: setups[i].goal,
            result: TrialResult::default(),
        })
        .collect();
    let mut settled = vec![0u32; n];
    let by_displacement = env.rests_by_displacement();
    let mut last = (0..n).map(|i| env.pose(i)).collect::<Vec<_>>();
    let mut windows: Vec<RestWindow> = last.iter().map(|&pose| RestWindow::new(pose)).collect();
    let mut live = vec![true; n];
    let mut touching = vec![false; n];
    let mut traces = vec![Trace::new(scene.control_dt); n];
    let mut actions = vec![0.0f32; 2 * n];
    let goals: Vec<(f32, f32)> = setups.iter().map(|s| s.goal).collect();
    while live.iter().any(|&l| l) {
        if let (true, Some(rasters)) = (policy.reads_truth(), scene.truth) {
            policy.see(&Truth {
                rasters,
                goals: &goals,
                poses: &last,
            });
        }
        if policy.reads_images() {
            let images: Vec<_> = (0..n).map(|i| env.depth_image(i)).collect();
            policy.see_images(&images);
        }
        policy.act(env.layout(), env.obs(), &live, &mut actions);
        env.step(&actions);
        for i in 0..n {
            if !live[i] {
                continue;
            }
            let (outcome, collided) = env.status(i);
            let pose = env.pose(i);
            let r = &mut results[i];
            r.steps += 1;
            r.path_length += (pose.0 - last[i].0).hypot(pose.1 - last[i].1);
            last[i] = pose;
            let path = paths.iter_mut().find(|p| p.trial == i);
            if collided {
                r.collision_steps += 1;
                r.collisions += !touching[i] as u32;
            }
            let began = collided && !touching[i];
            touching[i] = collided;
            let goal = setups[i].goal;
            let distance = (goal.0 - pose.0).hypot(goal.1 - pose.1);
            if distance <= tolerance && r.time_to_goal.is_none() {
                r.time_to_goal = Some(r.steps as f32 * scene.control_dt);
            }
            let (v, _, w) = env.velocity(i);
            traces[i].record(pose, v, w, collided);
            let displaced_little = windows[i].push(pose, scene.control_dt);
            let still = by_displacement || at_rest(distance, v, w, tolerance);
            settled[i] = if still && distance <= tolerance {
                settled[i] + 1
            } else {
                0
            };
            let rested = settled[i] >= SETTLE_STEPS && (!by_displacement || displaced_little);
            if let Some(p) = path {
                if r.steps.is_multiple_of(5) {
                    p.points.push((pose.0, pose.1));
                }
                if began {
                    p.collisions.push((pose.0, pose.1));
                }
            }
            let ended = outcome != Outcome::Running || rested;
            if ended {
                r.out_of_bounds = outcome == Outcome::OutOfBounds;
                r.fall = match outcome {
                    Outcome::Fell(fall) => Some(fall),
                    _ => None,
                };
                r.time_to_fall = r.fell().then_some(r.steps as f32 * scene.control_dt);
                r.final_distance = distance;
                r.success = !r.out_of_bounds && !r.fell() && distance <= tolerance;
                r.rested = rested;
                r.class = classify(
                    Ending {
                        out_of_bounds: r.out_of_bounds,
                        fell: r.fell(),
                        success: r.success,
                        rested: r.rested,
                        reached: r.time_to_goal.is_some(),
                    },
                    &traces[i],
                );
                env.finish(i);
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

#[cfg(test)]
mod tests {
    use super::*;

    /// A body parked on its goal whose base sways: ±0.2 m/s and ±0.2 rad/s, alternating each
    /// step, a centimetre either way, as a legged base does while the feet stand.
    struct Swaying {
        layout: SensorLayout,
        obs: Vec<f32>,
        steps: u32,
        by_displacement: bool,
    }

    impl Swaying {
        /// +1 on even steps, −1 on odd ones.
        fn sign(&self) -> f32 {
            1.0 - 2.0 * (self.steps % 2) as f32
        }
    }

    impl TrialEnv for Swaying {
        fn layout(&self) -> &SensorLayout {
            &self.layout
        }
        fn obs(&self) -> &[f32] {
            &self.obs
        }
        fn step(&mut self, _commands: &[f32]) {
            self.steps += 1;
        }
        fn status(&self, _i: usize) -> (Outcome, bool) {
            let outcome = match self.steps >= 1500 {
                true => Outcome::TimeOut,
                false => Outcome::Running,
            };
            (outcome, false)
        }
        fn pose(&self, _i: usize) -> (f32, f32, f32) {
            let side = self.sign() * 0.002;
            (1.0 + side, 1.0, side)
        }
        fn velocity(&self, _i: usize) -> (f32, f32, f32) {
            let sign = self.sign();
            (0.2 * sign, 0.0, 0.2 * sign)
        }
        fn finish(&mut self, _i: usize) {}
        fn rests_by_displacement(&self) -> bool {
            self.by_displacement
        }
    }

    struct Still;

    impl Policy for Still {
        fn name(&self) -> String {
            "still".into()
        }
        fn reset(&mut self, _robots: &[Embodiment], _control_dt: f32) {}
        fn act(&mut self, _: &SensorLayout, _: &[f32], _: &[bool], actions: &mut [f32]) {
            actions.fill(0.0);
        }
    }

    fn run(by_displacement: bool) -> TrialResult {
        let layout = SensorLayout::wheeled(0);
        let mut env = Swaying {
            obs: vec![0.0; layout.len],
            layout,
            steps: 0,
            by_displacement,
        };
        let setups = [TrialSetup {
            start: (1.0, 1.0),
            goal: (1.1, 1.0),
            result: TrialResult::default(),
        }];
        let scene = Scene {
            setups: &setups,
            robots: &[],
            control_dt: 0.02,
            tolerance: 0.5,
            truth: None,
        };
        let (results, _) = drive(&mut env, &scene, &mut Still, &ProgressBar::hidden());
        results[0].clone()
    }

    #[test]
    fn a_swaying_base_on_its_goal_rests_by_displacement_after_one_second() {
        let legs = run(true);
        assert!(legs.success && legs.rested);
        assert_eq!(legs.steps, SETTLE_STEPS);
        let wheels = run(false);
        assert!(wheels.success && !wheels.rested);
        assert_eq!(wheels.steps, 1500);
    }
}
