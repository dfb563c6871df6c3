//! The quadrupeds' evaluation (the paper's protocol for legs, §VI-A): 100 held-out layouts,
//! half obstacle fields on rough ground and half hard terrains (stairs up and down, blocks,
//! rough ground), a start on the central platform, a goal 1.5–6 m away with a path, success
//! within the goal tolerance at the end of 1500 control steps, and a fall (base or knee on
//! the ground, or the base tilted past 60°) ending the trial as a failure.
//!
//! A navigation policy here commands (v, ω), as on wheels; `LeggedTrials` walks each command
//! with the locomotion policy of the body's size class (v_x = v, v_y = 0, ω_z = ω), which is
//! the structure of the paper's modular baselines (a planner over a learned gait). A
//! quadruped navigation expert instead walks from the goal to joint targets itself, reading
//! its trial's navigation row (`LegPolicy::Experts`). Rays start
//! at each robot's camera; only placed obstacles block them and the planners' maps: stairs,
//! blocks and rough ground, which the size classes are trained to walk over, do not.

use super::geodesic::FreeMap;
use super::metrics::{TrialBody, TrialResult};
use super::plot::{Layouts, PathPlot};
use super::protocol::Protocol;
use super::report::Summary;
use super::run::{drive, progress_bar, Scene, TrialEnv, TrialSetup};
use crate::config::{QuadrupedConfig, SizeClass, TaskConfig, TerrainKind};
use crate::embodiment::{
    sample_quadruped, uniform, LegLayout, QuadrupedBody, WheeledBody, WheeledShape, JOINTS,
};
use crate::env::{QuadStart, QuadrupedEnv};
use crate::error::{Error, Result};
use crate::obs::SensorLayout;
use crate::policy::{Embodiment, LocoPolicy, Policy};
use crate::task::Outcome;
use crate::terrain::{layout_seed, HardGrid, Raster};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rapier3d::prelude::Vector;
use std::sync::Arc;
use std::time::Instant;

/// The accelerations DWA's window assumes for a walking body, m/s² and rad/s².
const WALK_ACC: (f32, f32) = (1.0, 2.0);

/// The quadruped a set of trials runs.
#[derive(Clone, Debug)]
pub enum LegRobot {
    Named(Arc<QuadrupedBody>),
    /// A fresh body of the size class per trial, from held-out seeds.
    Random(SizeClass),
}

/// The footprint and limits a (v, ω) planner plans a quadruped with: a box over its base and
/// its feet in the default pose, the locomotion policy's top forward speed and yaw rate.
pub fn planning_body(body: &QuadrupedBody, limits: (f32, f32)) -> WheeledBody {
    let (length, width) = body.footprint();
    WheeledBody::new(
        WheeledShape::Box,
        body.mass(),
        length,
        width,
        body.standing_height() + 0.5 * body.base_size.z,
        limits.0,
        limits.1,
        WALK_ACC.0,
        WALK_ACC.1,
    )
}

/// What a (v, ω) policy knows of a quadruped that `limits` bound: its planning footprint, rays
/// from its camera, and that a gait walks its commands.
pub fn walked_embodiment(body: &QuadrupedBody, limits: (f32, f32)) -> Embodiment {
    Embodiment {
        body: planning_body(body, limits),
        ray_origin: (body.camera.x, body.camera.y),
        walked: true,
    }
}

/// The (v, ω) a locomotion policy was trained to follow at most.
pub fn command_limits(loco: &LocoPolicy) -> (f32, f32) {
    let c = &loco.meta.config.command;
    (c.lin_vel_x[1], c.ang_vel_z[1])
}

/// The simulation trials run under: the locomotion policy's, on the protocol's ground
/// (`protocol_sim`), with nominal dynamics (friction 1, no added mass, gains as built, no
/// delay, no pushes) and episodes of `max_steps`.
pub fn trial_config(loco: &LocoPolicy, protocol: &Protocol) -> QuadrupedConfig {
    let mut c = protocol_sim(&loco.meta.config.sim);
    c.env.episode_s = protocol.max_steps as f32 * c.env.control_dt;
    c.env.seed = layout_seed(protocol.seed, usize::MAX, true);
    c.domain_rand.nominal();
    c
}

/// `sim` on the evaluation's ground and physics: the terrain and hard terrain of the shipped
/// `configs/quadruped.toml`, and its physics (its dt, substep mode, solver iterations and
/// calf colliders; the policy keeps its control step), whatever the policy under test trained
/// on, so that every policy meets the same layouts in the same simulator.
pub fn protocol_sim(sim: &QuadrupedConfig) -> QuadrupedConfig {
    let shipped = QuadrupedConfig::shipped();
    let mut c = QuadrupedConfig {
        terrain: shipped.terrain,
        hard_terrain: shipped.hard_terrain,
        ..sim.clone()
    };
    let e = &mut c.env;
    e.physics_substeps = ((e.control_dt / shipped.env.physics_dt()).round() as usize).max(1);
    e.substep_mode = shipped.env.substep_mode;
    e.solver_iterations = shipped.env.solver_iterations;
    e.internal_pgs_iterations = shipped.env.internal_pgs_iterations;
    e.calf_contacts = shipped.env.calf_contacts;
    e.articulation = shipped.env.articulation;
    c
}

/// Quadruped trials behind the (v, ω) interface of `TrialEnv`: the envs with their rays, the
/// policy that walks (the locomotion policy that walks the commands, or a navigation expert
/// that walks to the goal and ignores them), and the navigation rows (`SensorLayout` with no
/// height scan) that a (v, ω) policy reads.
pub struct LeggedTrials<'a> {
    env: QuadrupedEnv,
    /// The policies that walk, and the envs each walks.
    walkers: Vec<&'a mut LocoPolicy>,
    groups: Vec<Vec<usize>>,
    /// Whether the walker follows the commands (the modular baseline).
    commanded: bool,
    layout: SensorLayout,
    rows: Vec<f32>,
    goals: Vec<(f32, f32)>,
    v_refs: Vec<f32>,
    steps: u32,
    max_steps: u32,
    limits: (f32, f32),
    status: Vec<(Outcome, bool)>,
    joints: Vec<f32>,
    /// One walker's rows and their joint targets.
    picked: Vec<f32>,
    picked_joints: Vec<f32>,
}

impl<'a> LeggedTrials<'a> {
    /// Trials of `env` toward `goals` at `v_refs`, env i walked by `walkers[picks[i]]` (which
    /// follow the commands if `commanded`; the first bounds them).
    pub fn new(
        env: QuadrupedEnv,
        walkers: Vec<&'a mut LocoPolicy>,
        picks: Vec<usize>,
        commanded: bool,
        goals: Vec<(f32, f32)>,
        v_refs: Vec<f32>,
        max_steps: u32,
    ) -> Self {
        let n = env.num_envs();
        let layout = SensorLayout::wheeled(0);
        let limits = command_limits(walkers[0]);
        let groups = (0..walkers.len())
            .map(|w| (0..n).filter(|&i| picks[i] == w).collect())
            .collect();
        let mut t = LeggedTrials {
            rows: vec![0.0; n * layout.len],
            layout,
            env,
            walkers,
            groups,
            commanded,
            goals,
            v_refs,
            steps: 0,
            max_steps,
            limits,
            status: vec![(Outcome::Running, false); n],
            joints: vec![0.0; n * JOINTS],
            picked: Vec::new(),
            picked_joints: Vec::new(),
        };
        t.write_rows();
        t
    }

    /// Each walker's joint targets for the envs it walks; a walker of every env reads the rows
    /// in place.
    fn walk(&mut self) {
        let layout = self.env.layout();
        let obs = self.env.obs();
        for (walker, envs) in self.walkers.iter_mut().zip(&self.groups) {
            if envs.len() == self.env.num_envs() {
                walker.act(layout, obs, &mut self.joints);
                continue;
            }
            self.picked.clear();
            for &i in envs {
                self.picked
                    .extend_from_slice(&obs[i * layout.len..(i + 1) * layout.len]);
            }
            self.picked_joints.resize(envs.len() * JOINTS, 0.0);
            walker.act(layout, &self.picked, &mut self.picked_joints);
            for (&i, joints) in envs.iter().zip(self.picked_joints.chunks_exact(JOINTS)) {
                self.joints[i * JOINTS..(i + 1) * JOINTS].copy_from_slice(joints);
            }
        }
    }

    /// The navigation rows from the envs' state: (v, ω), the goal in the base frame, the
    /// reference speed, the time left and the rays (zero where the envs cast none).
    fn write_rows(&mut self) {
        let (l, q) = (&self.layout, self.env.layout());
        let obs = self.env.obs();
        for i in 0..self.env.num_envs() {
            let (x, y, yaw) = self.pose(i);
            let (v, _, w) = self.velocity(i);
            let row = &mut self.rows[i * l.len..(i + 1) * l.len];
            row[l.proprio.start] = v;
            row[l.proprio.start + 1] = w;
            let (dx, dy) = (self.goals[i].0 - x, self.goals[i].1 - y);
            let (s, c) = yaw.sin_cos();
            row[l.goal.start] = c * dx + s * dy;
            row[l.goal.start + 1] = -s * dx + c * dy;
            row[l.v_ref] = self.v_refs[i];
            row[l.time_left] = 1.0 - self.steps as f32 / self.max_steps as f32;
            if !q.rays.is_empty() {
                let rays = &obs[i * q.len..(i + 1) * q.len][q.rays.clone()];
                row[l.rays.clone()].copy_from_slice(rays);
            }
        }
    }
}

impl TrialEnv for LeggedTrials<'_> {
    fn layout(&self) -> &SensorLayout {
        &self.layout
    }

    fn obs(&self) -> &[f32] {
        &self.rows
    }

    fn step(&mut self, commands: &[f32]) {
        let (max_v, max_w) = self.limits;
        for (i, c) in commands
            .chunks_exact(2)
            .enumerate()
            .filter(|_| self.commanded)
        {
            let v = c[0].clamp(-max_v, max_v);
            self.env.set_command(i, [v, 0.0, c[1].clamp(-max_w, max_w)]);
        }
        self.walk();
        self.env.step(&self.joints);
        self.steps += 1;
        for (s, info) in self.status.iter_mut().zip(self.env.infos()) {
            let outcome = if let Some(fall) = info.counted_fall() {
                Outcome::Fell(fall)
            } else if info.out_of_bounds {
                Outcome::OutOfBounds
            } else if info.time_out {
                Outcome::TimeOut
            } else {
                Outcome::Running
            };
            *s = (outcome, info.collided);
        }
        self.write_rows();
    }

    fn status(&self, i: usize) -> (Outcome, bool) {
        self.status[i]
    }

    fn pose(&self, i: usize) -> (f32, f32, f32) {
        let p = self.env.sim(i).base_pose();
        let forward = p.rotation * Vector::X;
        (p.translation.x, p.translation.y, forward.y.atan2(forward.x))
    }

    fn velocity(&self, i: usize) -> (f32, f32, f32) {
        let sim = self.env.sim(i);
        let p = sim.base_pose();
        let (v, w) = sim.base_velocity();
        let b = p.rotation.inverse() * v;
        (b.x, b.y, w.z)
    }

    fn finish(&mut self, i: usize) {
        self.env.finish(i);
    }

    fn rests_by_displacement(&self) -> bool {
        true
    }
}

/// One robot's trials: starts with their goals and reference speeds, the goals' geodesics;
/// and the count of trials left out for want of a goal with a path.
struct Drawn {
    starts: Vec<QuadStart>,
    setups: Vec<TrialSetup>,
    infeasible: usize,
}

/// Trial `t` runs on layout `t mod layouts` from stream `t` of the held-out seed: a start on
/// the central platform, a random heading, a goal at a distance from `task.goal_distance`
/// whose geodesic (on the obstacles, inflated by the planning footprint) exists.
fn draw_trials(
    protocol: &Protocol,
    task: &TaskConfig,
    sim: &QuadrupedConfig,
    grid: &HardGrid,
    robot: &LegRobot,
    limits: (f32, f32),
) -> Drawn {
    let mut d = Drawn {
        starts: Vec::new(),
        setups: Vec::new(),
        infeasible: 0,
    };
    for t in 0..protocol.trials {
        let mut rng = ChaCha8Rng::seed_from_u64(layout_seed(protocol.seed, 0, true));
        rng.set_stream(t as u64);
        let body = match robot {
            LegRobot::Named(b) => b.clone(),
            LegRobot::Random(class) => {
                let ranges = match class {
                    SizeClass::Small => &sim.small,
                    SizeClass::Large => &sim.large,
                };
                // Drawn, not alternated by the trial's parity: the layouts' kinds alternate
                // too (obstacle field, hard terrain), and every FEBK body met hard terrain.
                let layout = [LegLayout::Fe, LegLayout::Febk][rng.random_range(0..2)];
                Arc::new(loop {
                    if let Ok(b) = sample_quadruped(ranges, layout, &mut rng) {
                        break b;
                    }
                })
            }
        };
        let layout = t % grid.fields.len();
        let field = &grid.fields[layout];
        let size = field.raster.size();
        let radius = planning_body(&body, limits).radius();
        let free = FreeMap::new(&field.raster, radius).off_edges(sim.terrain.clearance + radius);
        let c = 0.5 * size;
        let r = 0.5 * sim.hard_terrain.platform * rng.random::<f32>().sqrt();
        let a = rng.random_range(0.0..std::f32::consts::TAU);
        let start = (c + r * a.cos(), c + r * a.sin());
        let drawn = (0..64).find_map(|_| {
            let dist = uniform(&mut rng, task.goal_distance);
            let b = rng.random_range(0.0..std::f32::consts::TAU);
            let goal = (start.0 + dist * b.cos(), start.1 + dist * b.sin());
            free.shortest_path(start, goal).map(|l| (goal, l))
        });
        let Some((goal, geodesic)) = drawn else {
            d.infeasible += 1;
            continue;
        };
        let yaw = rng.random_range(-std::f32::consts::PI..std::f32::consts::PI);
        let v_ref = uniform(&mut rng, task.ref_speed).min(limits.0);
        let figures = TrialBody {
            legs: body.layout,
            mass: body.mass(),
            standing_height: body.standing_height(),
        };
        d.starts.push(QuadStart {
            body,
            field: layout,
            pose: (start.0, start.1, yaw),
            stream: t as u64,
            goal,
            v_ref,
        });
        d.setups.push(TrialSetup {
            start,
            goal,
            result: TrialResult {
                trial: t,
                layout,
                level: field.level,
                kind: Some(field.kind),
                body: Some(figures),
                v_ref,
                geodesic,
                ..TrialResult::default()
            },
        });
    }
    d
}

/// What walks a quadruped's trials.
pub enum LegPolicy<'a> {
    /// A (v, ω) policy whose commands the locomotion policy of the robot's size class walks
    /// (the modular baseline).
    Modular(&'a mut dyn Policy),
    /// Navigation experts, one per size class, walking from the goal to joint targets; reported
    /// under this name.
    Experts(String),
}

/// The (v, ω) policy that `drive` steps while a navigation expert walks: it commands nothing,
/// since the expert reads its trial's goal from its own row.
struct Walked(String);

impl Policy for Walked {
    fn name(&self) -> String {
        self.0.clone()
    }

    fn reads_rays(&self) -> bool {
        false
    }

    fn reset(&mut self, _robots: &[Embodiment], _control_dt: f32) {}

    fn act(&mut self, _layout: &SensorLayout, _obs: &[f32], _live: &[bool], actions: &mut [f32]) {
        actions.fill(0.0);
    }
}

/// Evaluates `policy` on each quadruped of `robots` under `protocol` (goals, reference speeds
/// and tolerance from `task`), walked by the policy of the robot's size class from `walkers`:
/// locomotion policies for a modular `policy`, the navigation experts themselves for
/// `LegPolicy::Experts`. Each robot's first trials' paths go to `plot` when given.
pub fn evaluate_legs(
    task: &TaskConfig,
    protocol: &Protocol,
    robots: &[(String, LegRobot)],
    policy: LegPolicy,
    walkers: &mut [LocoPolicy],
    mut plot: Option<&mut PathPlot>,
) -> Result<Vec<Summary>> {
    let experts = matches!(policy, LegPolicy::Experts(_));
    let mut walked;
    let policy: &mut dyn Policy = match policy {
        LegPolicy::Modular(p) => p,
        LegPolicy::Experts(name) => {
            walked = Walked(name);
            &mut walked
        }
    };
    let mut summaries = Vec::new();
    for (name, robot) in robots {
        let t0 = Instant::now();
        let class = match robot {
            LegRobot::Named(b) => super::size_class(b),
            LegRobot::Random(c) => *c,
        };
        let own: Vec<&mut LocoPolicy> = walkers.iter_mut().filter(|l| l.class() == class).collect();
        let walker = own.first().ok_or_else(|| Error::Robot {
            source_name: format!("--robot {name}"),
            message: format!(
                "no {} of the {class:?} class was loaded",
                if experts {
                    "navigation expert"
                } else {
                    "locomotion policy"
                }
            ),
        })?;
        let sim = trial_config(walker, protocol);
        let grid = Arc::new(HardGrid::held_out_legs(
            &sim.terrain,
            &sim.hard_terrain,
            protocol.layouts,
            protocol.seed,
        ));
        let limits = command_limits(walker);
        let mut drawn = draw_trials(protocol, task, &sim, &grid, robot, limits);
        for s in &mut drawn.starts {
            s.body = walker.drives(&s.body);
        }
        let robots_seen: Vec<Embodiment> = drawn
            .starts
            .iter()
            .map(|s| walked_embodiment(&s.body, limits))
            .collect();
        let navigation = experts.then(|| walker.meta.config.clone());
        let rays = policy.reads_rays();
        let env =
            QuadrupedEnv::trials(&sim, grid.clone(), &drawn.starts, rays, navigation.as_ref())?;
        if let Some(other) = own.iter().find(|w| !w.reads(env.layout())) {
            return Err(Error::Robot {
                source_name: format!("--robot {name}"),
                message: format!(
                    "the {class:?} class's policies read different rows ({} and {} values)",
                    own[0].meta.layout.len, other.meta.layout.len
                ),
            });
        }
        let picks = drawn
            .starts
            .iter()
            .map(|s| pick(&own, grid.fields[s.field].kind))
            .collect();
        let goals = drawn.starts.iter().map(|s| s.goal).collect();
        let v_refs = drawn.starts.iter().map(|s| s.v_ref).collect();
        let mut trials = LeggedTrials::new(
            env,
            own,
            picks,
            navigation.is_none(),
            goals,
            v_refs,
            protocol.max_steps,
        );
        let bar = progress_bar(drawn.setups.len());
        bar.set_prefix(name.clone());
        let rasters: Vec<&Raster> = drawn
            .starts
            .iter()
            .map(|s| &grid.fields[s.field].raster)
            .collect();
        let scene = Scene {
            setups: &drawn.setups,
            robots: &robots_seen,
            control_dt: sim.env.control_dt,
            tolerance: task.goal_tolerance,
            truth: Some(&rasters),
        };
        let (results, paths) = drive(&mut trials, &scene, policy, &bar);
        bar.finish_and_clear();
        if let Some(plot) = plot.as_deref_mut() {
            plot.add(Layouts::Legged(grid.clone()), &policy.name(), name, paths);
        }
        summaries.push(Summary::new(
            &policy.name(),
            name,
            &results,
            drawn.infeasible,
            t0.elapsed().as_secs_f64(),
        ));
    }
    Ok(summaries)
}

/// Which of a size class's `walkers` walks a trial on `kind`: the one trained most on layouts
/// of its group (obstacle fields or hard terrains, `LocoPolicy::share_of`), the first on a tie.
fn pick(walkers: &[&mut LocoPolicy], kind: TerrainKind) -> usize {
    let mut best = 0;
    for (i, w) in walkers.iter().enumerate() {
        if w.share_of(kind) > walkers[best].share_of(kind) {
            best = i;
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::{Articulation, SubstepMode};

    /// A policy trained at a coarser physics step, or another control step, is evaluated at
    /// the shipped file's physics dt, substep mode and solver, at its own control step.
    #[test]
    fn every_policy_is_evaluated_at_the_shipped_physics() {
        let shipped = QuadrupedConfig::shipped();
        let mut trained = shipped.clone();
        trained.env.physics_substeps = 1;
        trained.env.substep_mode = SubstepMode::Solver;
        trained.env.solver_iterations = 3;
        trained.env.internal_pgs_iterations = 1;
        trained.env.calf_contacts = !shipped.env.calf_contacts;
        trained.env.articulation = Articulation::Impulse;
        trained.env.control_dt = 2.0 * shipped.env.control_dt;
        let sim = protocol_sim(&trained);
        assert_eq!(sim.env.control_dt, trained.env.control_dt);
        assert_eq!(sim.env.physics_substeps, 2 * shipped.env.physics_substeps);
        assert!((sim.env.physics_dt() - shipped.env.physics_dt()).abs() < 1e-7);
        assert_eq!(sim.env.substep_mode, shipped.env.substep_mode);
        assert_eq!(sim.env.solver_iterations, shipped.env.solver_iterations);
        assert_eq!(
            sim.env.internal_pgs_iterations,
            shipped.env.internal_pgs_iterations
        );
        assert_eq!(sim.env.calf_contacts, shipped.env.calf_contacts);
        assert_eq!(sim.env.articulation, shipped.env.articulation);
    }
}
