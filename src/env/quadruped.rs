//! `QuadrupedEnv`: N quadruped environments stepped in parallel with rayon, each its own rapier
//! world on a hard-terrain subfield, writing its observation into one row-major buffer.
//!
//! Per episode an env draws a body (or keeps its named one), a subfield at its level (the
//! row scaled by the body's height where the curriculum has a `size_reference`; its own
//! column where the curriculum has `fixed_columns`, else a random one), the
//! domain randomisation (friction, added base mass, PD gain factor, action delay, push period)
//! and a gait frequency. A blown-up world (non-finite state, runaway velocity, a base through
//! the ground) ends only its own episode; the count is kept. A body falls when its base or a
//! knee touches the ground or its base tilts past 60°; that ends its episode too (a knee not
//! in a training task whose `[termination]` lets it be).
//!
//! Training envs (`QuadrupedEnv::training`) also run the locomotion task (`task::locomotion`):
//! a velocity command resampled every `command.resample_s`, the reward of each step, and the
//! terrain curriculum at each episode's end; they are the `TrainEnv` that PPO drives. With a
//! `[navigation]` table they run the navigation task instead (paper §IV-A): a goal with a
//! path and a reference speed per episode, the route hint and the route command
//! (`task::quad_nav`) in the observation, the navigation reward plus the locomotion reward of
//! the route command, and the promote/demote curriculum of §IV-A5.

use super::{TrainEnv, Transition};
use crate::config::{CommandConfig, LocoConfig, QuadNavConfig, QuadrupedConfig, QuadrupedRanges};
use crate::embodiment::{sample_quadruped, uniform, LegLayout, QuadrupedBody, JOINTS, LEGS};
use crate::error::{Error, Result};
use crate::eval::FreeMap;
use crate::obs::QuadLayout;
use crate::physics::{ground_colliders, Dynamics, QuadrupedSim};
use crate::sensors::{fast_rays, jitter, quadruped_proprio, HeightScan, QuadNoise};
use crate::task::curriculum;
use crate::task::locomotion::{
    heading_rate, next_level, reward, sample_command, sample_heading, terrain_column, terrain_row,
    CommandedPose, LocoState,
};
use crate::task::quad_nav::route_command;
use crate::task::reward::{rest_of_goal, StepState, Terms};
use crate::task::{Fall, RestWindow};
use crate::terrain::{HardGrid, Raster, RouteField, RouteHint};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rapier3d::prelude::{Collider, Pose, Rotation, Vector};
use rayon::prelude::*;
use std::sync::Arc;

/// The largest action delay a configuration may ask for, in control steps.
const MAX_DELAY: usize = 10;
/// Gait-clock offsets of FL, FR, RL, RR: a trot (Walk These Ways).
const TROT: [f32; 4] = [0.0, 0.5, 0.5, 0.0];
/// A base tilted further than this from upright (cos of 60°) has fallen.
const FALLEN_UP_Z: f32 = 0.5;
/// A foot whose sphere is within this of the ground under it is in contact, m.
pub const CONTACT_SLACK: f32 = 0.01;

/// The bodies the envs draw.
#[derive(Clone, Debug)]
pub enum Bodies {
    /// A fresh body per episode from the size class's ranges, the layouts taken in turn by
    /// env index.
    Sampled(Box<QuadrupedRanges>, Vec<LegLayout>),
    /// One body for every env.
    Named(Arc<QuadrupedBody>),
}

/// Where one evaluation trial starts: its body, its subfield, the base's `(x, y, yaw)` there,
/// the random stream its env draws from, and the goal and reference speed a navigation task's
/// trial takes instead of drawing them.
#[derive(Clone, Debug)]
pub struct QuadStart {
    pub body: Arc<QuadrupedBody>,
    pub field: usize,
    pub pose: (f32, f32, f32),
    pub stream: u64,
    pub goal: (f32, f32),
    pub v_ref: f32,
}

/// How one env's last control step ended.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct QuadStepInfo {
    /// The episode ended (time-out, fall, off the field or blow-up) and a new one began.
    pub reset: bool,
    /// What felled the body, if it fell (a blown-up world is `blew_up`, not a fall).
    pub fall: Option<Fall>,
    pub blew_up: bool,
    /// Training: the step's reward; at an episode's end the task's success (locomotion: it did
    /// not fall; navigation: it ended within the goal tolerance) and its score as a share of
    /// the maximum (the mean linear tracking kernel; the goal reward's share).
    pub reward: f32,
    pub success: bool,
    pub share: f32,
    /// The episode ended by its time limit or by walking off its subfield.
    pub time_out: bool,
    /// It walked off its subfield.
    pub out_of_bounds: bool,
    /// A foot or a knee is inside an obstacle, below its top.
    pub collided: bool,
    /// The level of the subfield the step was taken on.
    pub level: usize,
}

impl QuadStepInfo {
    pub fn fell(&self) -> bool {
        self.fall.is_some()
    }

    /// What ends an evaluation's trial or episode as a fall: the body's fall, or a blown-up
    /// world as `Fall::BlownUp`.
    pub fn counted_fall(&self) -> Option<Fall> {
        if self.blew_up {
            Some(Fall::BlownUp)
        } else {
            self.fall
        }
    }
}

/// What every env reads and none writes.
struct Context {
    cfg: QuadrupedConfig,
    grid: Arc<HardGrid>,
    ground: Vec<Vec<Collider>>,
    scan: HeightScan,
    layout: QuadLayout,
    bodies: Bodies,
    rays: bool,
    noise: QuadNoise,
    /// Training: the locomotion task's commands, reward and curriculum.
    task: Option<LocoConfig>,
    /// Envs start a new episode when one ends (training, benchmarks), or stop (trials).
    auto_reset: bool,
    /// A knee on the ground is a fall: always in trials, in training as `[termination]` says.
    knee_ends: bool,
}

struct Slot {
    rng: ChaCha8Rng,
    index: usize,
    /// An evaluation trial's start, which every draw keeps.
    fixed: Option<QuadStart>,
    /// A trial that ended: no longer stepped.
    finished: bool,
    sim: QuadrupedSim,
    body: Arc<QuadrupedBody>,
    field: usize,
    level: usize,
    steps: u32,
    phase: f32,
    frequency: f32,
    next_push: f32,
    delay: usize,
    /// This episode's body parameters, with its randomised mass and gains.
    features: [f32; 12],
    /// Joint targets of the last `MAX_DELAY + 1` steps, newest first.
    targets: [[f32; JOINTS]; MAX_DELAY + 1],
    action: [f32; JOINTS],
    /// The velocity command (v_x, v_y, ω_z), base frame.
    command: [f32; 3],
    /// The world heading of a heading command (`command.heading`), which sets ω_z each step.
    heading: Option<f32>,
    /// Where the episode began (x, y), and where its commands asked the body to be.
    start: (f32, f32),
    commanded: CommandedPose,
    /// Per foot: time in the air, s, and contact in the last step.
    air_time: [f32; LEGS],
    contact: [bool; LEGS],
    qd_last: [f32; JOINTS],
    /// Sum of the linear tracking kernel over the episode's steps.
    tracking_sum: f32,
    /// Navigation: this episode's goal, route and settling window.
    nav: NavEpisode,
}

/// One navigation episode of a slot. It runs to its time limit: resting at the goal does not
/// end it early (as it does for wheels), because the locomotion reward that standing still
/// earns would then be lost, and the policy would learn not to rest. With
/// `navigation.regoal` the rest pays what ending would, and a new goal follows.
#[derive(Default)]
struct NavEpisode {
    goal: (f32, f32),
    v_ref: f32,
    route: RouteField,
    /// The base's planar poses since the goal was set, to tell a rest at it.
    rest: Option<RestWindow>,
    /// The last hint and where it was read (a step's reward and the observation after it
    /// read it at the same point).
    hint: Option<((f32, f32), RouteHint)>,
    /// The goal reward of the episode so far, as a share of its weight (of one goal's
    /// maximum; with `regoal` the goals' sum).
    goal_share: f32,
}

impl NavEpisode {
    /// The route hint at `p`, read once per point.
    fn hint(&mut self, raster: &Raster, p: (f32, f32)) -> RouteHint {
        match self.hint {
            Some((at, h)) if at == p => h,
            _ => {
                let h = self.route.hint(raster, p);
                self.hint = Some((p, h));
                h
            }
        }
    }
}

/// N quadruped envs.
pub struct QuadrupedEnv {
    ctx: Context,
    slots: Vec<Slot>,
    obs: Vec<f32>,
    infos: Vec<QuadStepInfo>,
    blowups: usize,
    /// Training: the clipped actions and the transitions PPO reads.
    clipped: Vec<f32>,
    transitions: Vec<Transition>,
}

impl QuadrupedEnv {
    /// `cfg.env.num_envs` envs on `grid`, spread over the levels up to
    /// `terrain.initial_level_max`; `rays` turns the fast rays on.
    pub fn new(
        cfg: &QuadrupedConfig,
        grid: Arc<HardGrid>,
        bodies: Bodies,
        rays: bool,
    ) -> Result<Self> {
        Self::build(cfg, grid, bodies, rays, None, None)
    }

    /// One env per trial, each its body at its start, run once: an env whose trial ended
    /// (time-out, fall, off the field) stops, its row keeping its last observation. With a
    /// navigation `task` (an expert's configuration) the rows carry its inputs toward each
    /// trial's goal.
    pub fn trials(
        cfg: &QuadrupedConfig,
        grid: Arc<HardGrid>,
        starts: &[QuadStart],
        rays: bool,
        task: Option<&LocoConfig>,
    ) -> Result<Self> {
        let mut cfg = cfg.clone();
        cfg.env.num_envs = starts.len();
        let body = starts
            .first()
            .map(|s| s.body.clone())
            .ok_or_else(|| Error::config("--trials", "no trial to run"))?;
        Self::build(
            &cfg,
            grid,
            Bodies::Named(body),
            rays,
            task.cloned(),
            Some(starts),
        )
    }

    /// Training envs of the task `cfg`: random bodies of the size class on the configured
    /// hard terrains, the first episodes starting part-way through their time (as legged_gym
    /// randomises `episode_length_buf`) so that the envs do not all reset together; `rays`
    /// turns the fast rays on (for a student, which sees them; an expert does not).
    pub fn training(cfg: &LocoConfig, rays: bool) -> Result<Self> {
        let sim = &cfg.sim;
        let grid = Arc::new(HardGrid::generate(&sim.terrain, &sim.hard_terrain));
        let bodies = Bodies::Sampled(Box::new(sim.ranges().clone()), sim.bodies.layouts.clone());
        let mut env = Self::build(sim, grid, bodies, rays, Some(cfg.clone()), None)?;
        let ctx = &env.ctx;
        env.slots
            .par_iter_mut()
            .zip(env.obs.par_chunks_mut(ctx.layout.len))
            .for_each(|(slot, row)| {
                slot.start_part_way(ctx);
                slot.observe(ctx, row);
            });
        Ok(env)
    }

    /// The envs of `cfg`, or with `trials` one per trial start, run once and ending on the
    /// protocol's falls.
    fn build(
        cfg: &QuadrupedConfig,
        grid: Arc<HardGrid>,
        bodies: Bodies,
        rays: bool,
        task: Option<LocoConfig>,
        trials: Option<&[QuadStart]>,
    ) -> Result<Self> {
        if let Bodies::Sampled(ranges, layouts) = &bodies {
            // A class whose ranges never stand is a configuration error, found before any env.
            for &layout in layouts {
                let mut rng = ChaCha8Rng::seed_from_u64(cfg.env.seed);
                sample_quadruped(ranges, layout, &mut rng).map_err(|message| Error::Robot {
                    source_name: format!("the {:?} quadruped ranges", cfg.bodies.class),
                    message: format!("{layout:?} layout: {message}"),
                })?;
            }
        }
        let s = &cfg.sensors;
        let scan = HeightScan::new(&s.height_scan);
        let mut ctx = Context {
            cfg: cfg.clone(),
            ground: grid.fields.iter().map(ground_colliders).collect(),
            grid,
            layout: QuadLayout::new(
                scan.len(),
                task.as_ref().is_some_and(|t| t.navigation.is_some()),
                rays,
            ),
            scan,
            bodies,
            rays,
            noise: QuadNoise {
                lin_vel: s.lin_vel_noise,
                gravity: s.gravity_noise,
                joint_pos: s.joint_pos_noise,
                joint_vel: s.joint_vel_noise,
            },
            knee_ends: task.as_ref().is_none_or(|t| t.termination.knee),
            task,
            auto_reset: true,
        };
        let n = cfg.env.num_envs;
        let slots: Vec<Slot> = match trials {
            Some(starts) => {
                ctx.auto_reset = false;
                // A trial ends on the protocol's falls, whatever its policy's training file ended.
                ctx.knee_ends = true;
                let ctx = &ctx;
                starts
                    .par_iter()
                    .map(|start| Slot::new(ctx, start.stream as usize, 0, Some(start.clone())))
                    .collect()
            }
            None => {
                let levels = (cfg.terrain.initial_level_max + 1).min(ctx.grid.rows);
                (0..n)
                    .into_par_iter()
                    .map(|i| Slot::new(&ctx, i, i % levels, None))
                    .collect()
            }
        };
        let mut env = QuadrupedEnv {
            obs: vec![0.0; n * ctx.layout.len],
            infos: vec![QuadStepInfo::default(); n],
            clipped: vec![0.0; n * JOINTS],
            transitions: slots
                .iter()
                .map(|s| Transition {
                    level: s.level,
                    ..Transition::default()
                })
                .collect(),
            ctx,
            slots,
            blowups: 0,
        };
        let ctx = &env.ctx;
        env.slots
            .par_iter_mut()
            .zip(env.obs.par_chunks_mut(ctx.layout.len))
            .for_each(|(slot, row)| slot.observe(ctx, row));
        Ok(env)
    }

    /// One control step of every env; `actions` holds 12 per env, each joint's target being
    /// its default angle plus the body's action scale times the action.
    pub fn step(&mut self, actions: &[f32]) {
        assert_eq!(
            actions.len(),
            JOINTS * self.slots.len(),
            "12 actions per env"
        );
        let ctx = &self.ctx;
        self.slots
            .par_iter_mut()
            .zip(self.obs.par_chunks_mut(ctx.layout.len))
            .zip(self.infos.par_iter_mut())
            .zip(actions.par_chunks(JOINTS))
            .for_each(|(((slot, row), info), a)| {
                if slot.finished {
                    *info = QuadStepInfo::default();
                    return;
                }
                *info = slot.step(ctx, a);
                slot.observe(ctx, row);
            });
        self.blowups += self.infos.iter().filter(|i| i.blew_up).count();
        if self.ctx.task.is_some() {
            for (t, i) in self.transitions.iter_mut().zip(&self.infos) {
                *t = Transition {
                    reward: i.reward,
                    done: i.reset,
                    time_out: i.time_out,
                    success: i.success,
                    share: i.share,
                    level: i.level,
                };
            }
        }
    }

    /// Stops stepping env `i` (a trial that ended).
    pub fn finish(&mut self, i: usize) {
        self.slots[i].finished = true;
    }

    /// Sets env `i`'s velocity command (v_x, v_y, ω_z) in its base frame, m/s and rad/s, and
    /// rewrites its observation row with it; a training env replaces it at its next resample.
    pub fn set_command(&mut self, i: usize, command: [f32; 3]) {
        let n = self.ctx.layout.len;
        self.slots[i].command = command;
        self.slots[i].heading = None;
        let at = self.ctx.layout.command.start;
        self.obs[i * n + at..i * n + at + 3].copy_from_slice(&command);
    }

    /// Adds `dv` to env `i`'s base velocity now (a push; a large one blows the world up).
    pub fn push(&mut self, i: usize, dv: Vector) {
        self.slots[i].sim.push(dv);
    }

    pub fn num_envs(&self) -> usize {
        self.slots.len()
    }

    pub fn layout(&self) -> &QuadLayout {
        &self.ctx.layout
    }

    /// The observation rows, `num_envs × layout.len`.
    pub fn obs(&self) -> &[f32] {
        &self.obs
    }

    pub fn infos(&self) -> &[QuadStepInfo] {
        &self.infos
    }

    /// Worlds that blew up and were reset since the envs were built.
    pub fn blowups(&self) -> usize {
        self.blowups
    }

    /// Env `i`'s physics.
    pub fn sim(&self, i: usize) -> &QuadrupedSim {
        &self.slots[i].sim
    }

    /// The subfield env `i` stands on.
    pub fn field(&self, i: usize) -> usize {
        self.slots[i].field
    }

    /// The curriculum level of the subfield env `i` stands on.
    pub fn level(&self, i: usize) -> usize {
        self.slots[i].level
    }

    /// Env `i`'s foot spheres' heights over the ground beneath them, m (FL, FR, RL, RR); a
    /// foot within `CONTACT_SLACK` is in contact.
    pub fn foot_clearance(&self, i: usize) -> [f32; LEGS] {
        let s = &self.slots[i];
        s.foot_clearance(&self.ctx.grid.fields[s.field].raster, 0.0)
    }

    /// Env `i`'s base height over the ground beneath its centre, m (the base-height reward's h).
    pub fn base_height(&self, i: usize) -> f32 {
        let s = &self.slots[i];
        s.base_height(&self.ctx.grid.fields[s.field].raster)
    }

    pub fn grid(&self) -> &HardGrid {
        &self.ctx.grid
    }

    /// The height scan's points.
    pub fn height_scan(&self) -> &HeightScan {
        &self.ctx.scan
    }
}

impl Slot {
    fn new(ctx: &Context, index: usize, level: usize, fixed: Option<QuadStart>) -> Self {
        let mut rng = ChaCha8Rng::seed_from_u64(ctx.cfg.env.seed);
        rng.set_stream(index as u64);
        let (body, field, sim, features) = Self::draw(ctx, &mut rng, index, level, fixed.as_ref());
        let mut slot = Slot {
            features,
            rng,
            index,
            fixed,
            finished: false,
            sim,
            body,
            field,
            level,
            steps: 0,
            phase: 0.0,
            frequency: 0.0,
            next_push: 0.0,
            delay: 0,
            targets: [[0.0; JOINTS]; MAX_DELAY + 1],
            action: [0.0; JOINTS],
            command: [0.0; 3],
            heading: None,
            start: (0.0, 0.0),
            commanded: CommandedPose::default(),
            air_time: [0.0; LEGS],
            contact: [true; LEGS],
            qd_last: [0.0; JOINTS],
            tracking_sum: 0.0,
            nav: NavEpisode::default(),
        };
        slot.begin(ctx);
        slot
    }

    /// A body, a subfield at `level`, and its world with the episode's dynamics, the body at
    /// rest in its default pose over the subfield's centre.
    fn draw(
        ctx: &Context,
        rng: &mut ChaCha8Rng,
        index: usize,
        level: usize,
        fixed: Option<&QuadStart>,
    ) -> (Arc<QuadrupedBody>, usize, QuadrupedSim, [f32; 12]) {
        let body = match (&ctx.bodies, fixed) {
            (_, Some(start)) => start.body.clone(),
            (Bodies::Named(b), None) => b.clone(),
            // `QuadrupedEnv::new` drew a standing body from these ranges, so a run of failed
            // draws ends.
            (Bodies::Sampled(ranges, layouts), None) => Arc::new(loop {
                if let Ok(b) = sample_quadruped(ranges, layouts[index % layouts.len()], rng) {
                    break b;
                }
            }),
        };
        let grid = &ctx.grid;
        let field = match fixed {
            Some(start) => start.field,
            None => {
                let (row, col) = match &ctx.task {
                    Some(t) => (
                        terrain_row(&t.curriculum, level, grid.rows, body.standing_height()),
                        terrain_column(
                            &t.curriculum,
                            (index, ctx.cfg.env.num_envs),
                            grid.cols,
                            rng,
                        ),
                    ),
                    None => (level, rng.random_range(0..grid.cols)),
                };
                row * grid.cols + col
            }
        };
        let d = &ctx.cfg.domain_rand;
        let dynamics = Dynamics {
            friction: uniform(rng, d.friction),
            added_mass: uniform(rng, d.added_mass) * body.base.mass,
            gain_factor: uniform(rng, d.gain_factor),
        };
        let f = &grid.fields[field];
        let c = 0.5 * f.raster.size();
        let (x, y, yaw) = match fixed {
            Some(start) => start.pose,
            None => (c, c, rng.random_range(0.0..std::f32::consts::TAU)),
        };
        let z = f.raster.height_at(x, y) + body.standing_height() + 0.02;
        let pose = Pose::from_parts(Vector::new(x, y, z), Rotation::from_rotation_z(yaw));
        let sim = QuadrupedSim::new(
            body.clone(),
            &ctx.ground[field],
            &ctx.cfg.env,
            dynamics,
            pose,
            &body.default_pose,
        );
        let features = body.features(dynamics.added_mass, dynamics.gain_factor);
        (body, field, sim, features)
    }

    /// Draws this episode's gait, pushes and delay.
    fn begin(&mut self, ctx: &Context) {
        let s = &ctx.cfg;
        self.steps = 0;
        self.phase = self.rng.random();
        self.frequency = uniform(&mut self.rng, s.sensors.gait_frequency);
        self.next_push = uniform(&mut self.rng, s.domain_rand.push_interval_s);
        let [lo, hi] = s.domain_rand.action_delay_steps;
        self.delay = self.rng.random_range(lo..=hi.min(MAX_DELAY));
        self.targets = [self.body.default_pose; MAX_DELAY + 1];
        self.action = [0.0; JOINTS];
        let (x, y, yaw) = self.planar_pose();
        self.start = (x, y);
        self.commanded = CommandedPose { x, y, yaw };
        self.air_time = [0.0; LEGS];
        self.contact = [true; LEGS];
        self.qd_last = [0.0; JOINTS];
        self.tracking_sum = 0.0;
        if let Some(task) = &ctx.task {
            self.draw_command(&task.command);
            if let Some(nav) = &task.navigation {
                self.nav.goal_share = 0.0;
                self.begin_navigation(ctx, nav, self.start);
            }
        }
    }

    /// A goal `navigation.task.goal_distance` from `from` with a path for the body's
    /// footprint (as the evaluation draws them) and a reference speed, or a trial's own; and
    /// the route to the goal.
    fn begin_navigation(&mut self, ctx: &Context, nav: &QuadNavConfig, from: (f32, f32)) {
        let raster = &ctx.grid.fields[self.field].raster;
        let (length, width) = self.body.footprint();
        let radius = 0.5 * length.hypot(width);
        let (goal, v_ref) = match &self.fixed {
            Some(trial) => (trial.goal, trial.v_ref),
            None => {
                let free =
                    FreeMap::new(raster, radius).off_edges(ctx.cfg.terrain.clearance + radius);
                let mut goal = from;
                for _ in 0..64 {
                    let d = uniform(&mut self.rng, nav.task.goal_distance);
                    let a = self.rng.random_range(0.0..std::f32::consts::TAU);
                    goal = (from.0 + d * a.cos(), from.1 + d * a.sin());
                    if free.shortest_path(from, goal).is_some() {
                        break;
                    }
                }
                (goal, uniform(&mut self.rng, nav.task.ref_speed))
            }
        };
        let pose = self.planar_pose();
        let n = &mut self.nav;
        n.goal = goal;
        n.v_ref = v_ref;
        n.route.build(raster, 0.5 * width, radius, goal);
        n.hint = None;
        n.rest = Some(RestWindow::new(pose));
    }

    /// The base's `(x, y, yaw)`.
    fn planar_pose(&self) -> (f32, f32, f32) {
        let p = self.sim.base_pose();
        let forward = p.rotation * Vector::X;
        (p.translation.x, p.translation.y, forward.y.atan2(forward.x))
    }

    /// Moves the episode's clock to a random step of its first half.
    fn start_part_way(&mut self, ctx: &Context) {
        let half = (ctx.cfg.episode_steps() / 2).max(1) as u32;
        self.steps = self.rng.random_range(0..half);
    }

    /// A new episode with a fresh draw, on this env's level.
    fn reset(&mut self, ctx: &Context) {
        let (body, field, sim, features) = Self::draw(
            ctx,
            &mut self.rng,
            self.index,
            self.level,
            self.fixed.as_ref(),
        );
        self.sim = sim;
        self.features = features;
        self.body = body;
        self.field = field;
        self.begin(ctx);
    }

    fn step(&mut self, ctx: &Context, action: &[f32]) -> QuadStepInfo {
        let dt = ctx.cfg.env.control_dt;
        let b = &self.body;
        let action_last = self.action;
        self.action.copy_from_slice(action);
        let mut target = [0.0; JOINTS];
        for (j, t) in target.iter_mut().enumerate() {
            *t = b.default_pose[j] + b.action_scale * action[j];
        }
        self.targets.rotate_right(1);
        self.targets[0] = target;
        let t = self.steps as f32 * dt;
        if t >= self.next_push {
            let v = ctx.cfg.domain_rand.push_velocity;
            let dv = Vector::new(
                self.rng.random_range(-v..=v),
                self.rng.random_range(-v..=v),
                0.0,
            );
            self.sim.push(dv);
            self.next_push += uniform(&mut self.rng, ctx.cfg.domain_rand.push_interval_s);
        }
        self.sim.step(&self.targets[self.delay]);
        self.steps += 1;
        self.phase = (self.phase + self.frequency * dt).fract();

        let field = &ctx.grid.fields[self.field];
        let raster = &field.raster;
        let p = self.sim.base_pose().translation;
        let blew_up = self.sim.blown_up(raster.height_at(p.x, p.y));
        let up = (self.sim.base_pose().rotation * Vector::Z).z;
        let knees = self.knee_clearance(raster);
        let fall = if blew_up {
            None
        } else if up < FALLEN_UP_Z {
            Some(Fall::Tilted)
        } else if self.base_touches(raster) {
            Some(Fall::Base)
        } else if ctx.knee_ends && knees.iter().any(|&c| c < 0.0) {
            Some(Fall::Knee)
        } else {
            None
        };
        let fell = fall.is_some();
        let margin = 0.5;
        let off = !(margin..raster.size() - margin).contains(&p.x)
            || !(margin..raster.size() - margin).contains(&p.y);
        let timeout = self.steps as usize >= ctx.cfg.episode_steps();
        let mut info = QuadStepInfo {
            reset: blew_up || fell || off || timeout,
            fall,
            blew_up,
            time_out: !(blew_up || fell) && (off || timeout),
            out_of_bounds: !(blew_up || fell) && off,
            collided: self.in_obstacle(raster),
            level: self.level,
            ..QuadStepInfo::default()
        };
        if let Some(task) = &ctx.task {
            match &task.navigation {
                Some(nav) => self.navigate(ctx, task, nav, action_last, knees, &mut info),
                None => self.track(ctx, task, action_last, knees, &mut info),
            }
        }
        if info.reset {
            if ctx.auto_reset {
                self.reset(ctx);
            } else {
                self.finished = true;
            }
        }
        info
    }

    /// The locomotion task's step: its reward, and at an episode's end its score and the
    /// terrain curriculum by distance walked; else the command's resampling.
    fn track(
        &mut self,
        ctx: &Context,
        task: &LocoConfig,
        action_last: [f32; JOINTS],
        knees: [f32; LEGS],
        info: &mut QuadStepInfo,
    ) {
        let raster = &ctx.grid.fields[self.field].raster;
        if !info.blew_up {
            let (r, lin) = self.reward(ctx, task, raster, action_last, knees, info.fell());
            info.reward = r;
            self.tracking_sum += lin;
        }
        if info.reset {
            info.success = !(info.fell() || info.blew_up);
            info.share = self.tracking_sum / self.steps.max(1) as f32;
            let p = self.sim.base_pose().translation;
            let walked = (p.x - self.start.0).hypot(p.y - self.start.1);
            self.level = next_level(
                &task.curriculum,
                (self.level, ctx.grid.rows),
                walked,
                self.commanded.distance_from(self.start),
                0.5 * raster.size(),
                &mut self.rng,
            );
        } else {
            let every = (task.command.resample_s / ctx.cfg.env.control_dt)
                .round()
                .max(1.0) as u32;
            if self.steps.is_multiple_of(every) {
                self.draw_command(&task.command);
            }
            self.steer(&task.command);
        }
    }

    /// Draws a velocity command of the task and, where the file has a heading range, its
    /// heading, and steers toward it.
    fn draw_command(&mut self, cfg: &CommandConfig) {
        self.command = sample_command(cfg, &mut self.rng);
        self.heading = sample_heading(cfg, self.command, &mut self.rng);
        self.steer(cfg);
    }

    /// Under a heading command, the yaw-rate command toward its heading from the body's
    /// heading now (legged_gym recomputes it after every physics step, before the reward and
    /// the observation, as here: the next step's reward tracks the rate the policy was shown).
    fn steer(&mut self, cfg: &CommandConfig) {
        if let Some(h) = self.heading {
            let (_, _, yaw) = self.planar_pose();
            self.command[2] = heading_rate(h, yaw, cfg.ang_vel_z);
        }
    }

    /// The navigation task's step: the reward is the navigation reward r_task · exp(c_reg ·
    /// r_reg) of `task::reward` plus `locomotion` × the locomotion reward of the route command
    /// the policy was given; walking off the subfield is a failure, not a time-out; with
    /// `navigation.regoal`, a rest at the goal pays the rest of its goal reward and draws the
    /// next goal; at an episode's end the level moves by §IV-A5's rule (a fall demotes).
    fn navigate(
        &mut self,
        ctx: &Context,
        task: &LocoConfig,
        nav: &QuadNavConfig,
        action_last: [f32; JOINTS],
        knees: [f32; LEGS],
        info: &mut QuadStepInfo,
    ) {
        let raster = &ctx.grid.fields[self.field].raster;
        let dt = ctx.cfg.env.control_dt;
        let tolerance = nav.task.goal_tolerance;
        let (x, y, yaw) = self.planar_pose();
        let distance = (self.nav.goal.0 - x).hypot(self.nav.goal.1 - y);
        let hint = self.nav.hint(raster, (x, y));
        let timeout = info.time_out && !info.out_of_bounds;
        info.time_out = timeout;
        // The rest window is kept only where a rest can draw the next goal: training.
        let rests = nav.regoal
            && self.fixed.is_none()
            && self
                .nav
                .rest
                .as_mut()
                .is_some_and(|w| w.push((x, y, yaw), dt));
        let regoal = rests && !info.reset && distance <= tolerance;
        if !info.blew_up {
            let (v, w) = self.sim.base_velocity();
            let steps_left = ctx.cfg.episode_steps().saturating_sub(self.steps as usize);
            let state = StepState {
                distance,
                route_distance: hint.remaining,
                velocity: (v.x, v.y),
                yaw_rate: w.z,
                heading: (yaw.cos(), yaw.sin()),
                to_goal: hint.direction,
                v_ref: self.nav.v_ref,
                time_left_s: steps_left as f32 * dt,
                collided: info.collided,
                tolerance,
                ..StepState::default()
            };
            let mut terms = Terms::of(&state, &nav.reward);
            if regoal {
                terms.settled = rest_of_goal(&state, nav.reward.goal_window_s);
            }
            self.nav.goal_share += terms.goal * dt + terms.settled;
            let (walk, _) = self.reward(ctx, task, raster, action_last, knees, info.fell());
            info.reward = terms.reward(&nav.reward, true, dt) + nav.locomotion * walk;
        }
        if regoal {
            self.begin_navigation(ctx, nav, (x, y));
        }
        if info.reset {
            info.success = timeout && distance <= tolerance;
            info.share = self.nav.goal_share;
            self.level = curriculum::next_level(
                &nav.curriculum,
                self.level,
                ctx.grid.rows,
                distance,
                info.out_of_bounds || info.fell() || info.blew_up,
                &mut self.rng,
            );
        }
    }

    /// Whether a foot or a knee is inside an obstacle cell, below its top.
    fn in_obstacle(&self, raster: &Raster) -> bool {
        (0..LEGS)
            .flat_map(|leg| [self.sim.foot_position(leg), self.sim.knee_position(leg)])
            .any(|p| {
                raster
                    .cell_of(p.x, p.y)
                    .is_some_and(|c| raster.dist[c] == 0 && p.z < raster.height[c])
            })
    }

    /// Each foot sphere's height over the highest ground within `reach` of it (at 0, the
    /// ground beneath it), m (FL, FR, RL, RR).
    fn foot_clearance(&self, raster: &Raster, reach: f32) -> [f32; LEGS] {
        std::array::from_fn(|leg| {
            let f = self.sim.foot_position(leg);
            f.z - raster.highest_within(f.x, f.y, reach) - self.body.foot_radius
        })
    }

    /// The base's height over the ground beneath its centre, m.
    fn base_height(&self, raster: &Raster) -> f32 {
        let t = self.sim.base_pose().translation;
        t.z - raster.height_at(t.x, t.y)
    }

    /// Each knee's height over the ground beneath it less the foot radius, m: below zero the
    /// knee is on the ground (FL, FR, RL, RR).
    fn knee_clearance(&self, raster: &Raster) -> [f32; LEGS] {
        std::array::from_fn(|leg| {
            let k = self.sim.knee_position(leg);
            k.z - raster.height_at(k.x, k.y) - self.body.foot_radius
        })
    }

    /// Whether a corner of the base's box is at or below the ground under it.
    fn base_touches(&self, raster: &Raster) -> bool {
        self.sim
            .base_corners()
            .iter()
            .any(|c| c.z <= raster.height_at(c.x, c.y))
    }

    /// The locomotion reward of the step just taken, and its linear tracking kernel; updates
    /// the feet's air times and contacts (legged_gym's `_reward_feet_air_time` bookkeeping).
    fn reward(
        &mut self,
        ctx: &Context,
        task: &LocoConfig,
        raster: &Raster,
        action_last: [f32; JOINTS],
        knees: [f32; LEGS],
        fell: bool,
    ) -> (f32, f32) {
        let dt = ctx.cfg.env.control_dt;
        let b = &self.body;
        let pose = self.sim.base_pose();
        let inv = pose.rotation.inverse();
        let (v, w) = self.sim.base_velocity();
        let js = self.sim.joint_state();
        let foot_clearance = self.foot_clearance(raster, 0.0);
        let contact = foot_clearance.map(|c| c < CONTACT_SLACK);
        let reach = task.reward.feet_clearance.as_ref().map_or(0.0, |f| f.reach);
        let swing_clearance = if reach > 0.0 {
            self.foot_clearance(raster, reach)
        } else {
            foot_clearance
        };
        let clock: [f32; LEGS] = std::array::from_fn(|leg| self.clock(leg));
        let mut first_contact = [false; LEGS];
        let air_time = self.air_time;
        for leg in 0..LEGS {
            let filtered = contact[leg] || self.contact[leg];
            first_contact[leg] = self.air_time[leg] > 0.0 && filtered;
            self.air_time[leg] = if filtered {
                0.0
            } else {
                self.air_time[leg] + dt
            };
        }
        self.contact = contact;
        let state = LocoState {
            command: self.command,
            lin_vel: (inv * v).to_array(),
            ang_vel: (inv * w).to_array(),
            gravity: (inv * Vector::new(0.0, 0.0, -1.0)).to_array(),
            base_height: self.base_height(raster),
            height_target: b.standing_height(),
            torques: *self.sim.torques(),
            q: js.q,
            qd: js.qd,
            qd_last: self.qd_last,
            limits: b.limits,
            action: self.action,
            action_last,
            knee_clearance: knees,
            contact,
            first_contact,
            air_time: air_time.map(|a| a + dt),
            stance: clock.map(|c| c <= 0.0),
            swing_s: 0.5 / self.frequency,
            foot_clearance,
            swing: clock.map(|c| c.max(0.0)),
            swing_clearance,
            fell,
            dt,
        };
        self.qd_last = js.qd;
        self.commanded.advance(self.command, dt);
        reward(&task.reward, task.command.zero_below, &state)
    }

    /// Writes the navigation inputs (`obs::QUAD_NAV`: the goal in the base frame, v_ref, λ_t,
    /// the route hint) into `out`, and sets the command to the route command there. The
    /// route's direction fades to zero over the last goal tolerance of the route, × min(1,
    /// remaining / tolerance): a unit vector there swings round as the base sways over the
    /// goal, and an expert reading it fell while standing (README, "The route's direction at
    /// the goal").
    fn observe_navigation(&mut self, ctx: &Context, nav: &QuadNavConfig, out: &mut [f32]) {
        let raster = &ctx.grid.fields[self.field].raster;
        let (x, y, yaw) = self.planar_pose();
        let hint = self.nav.hint(raster, (x, y));
        let (s, c) = yaw.sin_cos();
        let base = |(dx, dy): (f32, f32)| (c * dx + s * dy, -s * dx + c * dy);
        let goal = base((self.nav.goal.0 - x, self.nav.goal.1 - y));
        let fade = (hint.remaining / nav.task.goal_tolerance).min(1.0);
        let direction = base((fade * hint.direction.0, fade * hint.direction.1));
        let time_left = 1.0 - self.steps as f32 / ctx.cfg.episode_steps() as f32;
        out.copy_from_slice(&[
            goal.0,
            goal.1,
            self.nav.v_ref,
            time_left,
            hint.remaining,
            direction.0,
            direction.1,
        ]);
        let command = &ctx.task.as_ref().expect("navigation is a task").command;
        self.command = route_command(
            hint.remaining,
            direction,
            self.nav.v_ref,
            nav.task.goal_tolerance,
            command.ang_vel_z[1],
            command.zero_below,
        );
    }

    /// Foot `leg`'s gait clock, sin 2π(φ + offset): swing while positive, stance while not.
    fn clock(&self, leg: usize) -> f32 {
        (std::f32::consts::TAU * (self.phase + TROT[leg])).sin()
    }

    fn observe(&mut self, ctx: &Context, row: &mut [f32]) {
        let l = &ctx.layout;
        if let Some(nav) = ctx.task.as_ref().and_then(|t| t.navigation.as_ref()) {
            self.observe_navigation(ctx, nav, &mut row[l.nav.clone()]);
        }
        let b = &self.body;
        let pose = self.sim.base_pose();
        let inv = pose.rotation.inverse();
        let (v, _) = self.sim.base_velocity();
        let lin = inv * v;
        let g = inv * Vector::new(0.0, 0.0, -1.0);
        let js = self.sim.joint_state();
        let mut offset = [0.0; JOINTS];
        for (o, (q, d)) in offset.iter_mut().zip(js.q.iter().zip(&b.default_pose)) {
            *o = q - d;
        }
        quadruped_proprio(
            [lin.to_array(), g.to_array()],
            &offset,
            &js.qd,
            &ctx.noise,
            &mut self.rng,
            &mut row[l.proprio.clone()],
        );
        row[l.command.clone()].copy_from_slice(&self.command);
        for (k, o) in row[l.gait.clone()].iter_mut().enumerate() {
            *o = self.clock(k);
        }
        row[l.body.clone()].copy_from_slice(&self.features);
        row[l.action.clone()].copy_from_slice(&self.action);

        let field = &ctx.grid.fields[self.field];
        let t = pose.translation;
        let forward = pose.rotation * Vector::X;
        let yaw = forward.y.atan2(forward.x);
        let scan = &mut row[l.height_scan.clone()];
        ctx.scan.measure(&field.raster, (t.x, t.y, yaw), scan);
        let noise = ctx.cfg.sensors.height_scan_noise;
        let standing = b.standing_height();
        for h in scan.iter_mut() {
            let over = t.z - *h - standing;
            *h = (over + jitter(&mut self.rng, noise)).clamp(-1.0, 1.0);
        }
        if ctx.rays {
            let eye = pose * b.camera;
            fast_rays(&field.raster, (eye.x, eye.y, yaw), &mut row[l.rays.clone()]);
        }
    }
}

impl TrainEnv for QuadrupedEnv {
    fn num_envs(&self) -> usize {
        self.slots.len()
    }

    fn observe(&self, rows: &mut [f32]) {
        rows.copy_from_slice(&self.obs);
    }

    /// Clips the actions to ± `command.action_clip` and steps.
    fn step(&mut self, actions: &[f32]) {
        let clip = self
            .ctx
            .task
            .as_ref()
            .map_or(1.0, |t| t.command.action_clip);
        let mut clipped = std::mem::take(&mut self.clipped);
        for (c, a) in clipped.iter_mut().zip(actions) {
            *c = a.clamp(-clip, clip);
        }
        QuadrupedEnv::step(self, &clipped);
        self.clipped = clipped;
    }

    fn transitions(&self) -> &[Transition] {
        &self.transitions
    }

    /// As a new training env would, the episode starts part-way through its time, so that
    /// a resumed run's envs do not all end their episodes together.
    fn place_on_level(&mut self, i: usize, level: usize) {
        let ctx = &self.ctx;
        let n = ctx.layout.len;
        let slot = &mut self.slots[i];
        slot.level = level.min(ctx.grid.rows - 1);
        slot.reset(ctx);
        slot.start_part_way(ctx);
        slot.observe(ctx, &mut self.obs[i * n..(i + 1) * n]);
    }
}
