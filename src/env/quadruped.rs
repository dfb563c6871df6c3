//! `QuadrupedEnv`: N quadruped environments stepped in parallel with rayon, each its own rapier
//! world on a hard-terrain subfield, writing its observation into one row-major buffer.
//!
//! Per episode an env draws a body (or keeps its named one), a subfield at its level, the
//! domain randomisation (friction, added base mass, PD gain factor, action delay, push period)
//! and a gait frequency. A blown-up world (non-finite state, runaway velocity, a base through
//! the ground) ends only its own episode; the count is kept.

use crate::config::{QuadrupedConfig, QuadrupedRanges};
use crate::embodiment::{sample_quadruped, uniform, LegLayout, QuadrupedBody, JOINTS};
use crate::error::{Error, Result};
use crate::obs::RAYS;
use crate::physics::{ground_colliders, Dynamics, QuadrupedSim};
use crate::sensors::{fast_rays, jitter, quadruped_proprio, HeightScan, QuadNoise};
use crate::terrain::HardGrid;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rapier3d::prelude::{Collider, Pose, Rotation, Vector};
use rayon::prelude::*;
use std::ops::Range;
use std::sync::Arc;

/// The largest action delay a configuration may ask for, in control steps.
const MAX_DELAY: usize = 10;
/// Gait-clock offsets of FL, FR, RL, RR: a trot (Walk These Ways).
const TROT: [f32; 4] = [0.0, 0.5, 0.5, 0.0];
/// A base tilted further than this from upright (cos of 60°) has fallen.
const FALLEN_UP_Z: f32 = 0.5;

/// Where each part of a quadruped observation row sits.
#[derive(Clone, Debug, PartialEq)]
pub struct QuadLayout {
    /// The 30-D proprioception.
    pub proprio: Range<usize>,
    /// sin 2π(φ + offset) per foot: the gait clock t_gait.
    pub gait: Range<usize>,
    /// `QuadrupedBody::features` with the episode's mass and gains: the privileged body
    /// parameters.
    pub body: Range<usize>,
    /// The last action.
    pub action: Range<usize>,
    /// Base height over each scan point, less the standing height, m.
    pub height_scan: Range<usize>,
    /// The 128 unified rays from the front camera, level, along the base's heading (zeros
    /// when rays are off).
    pub rays: Range<usize>,
    pub len: usize,
}

impl QuadLayout {
    pub fn new(scan_points: usize) -> Self {
        let mut at = 0;
        let mut take = |n: usize| {
            let r = at..at + n;
            at += n;
            r
        };
        let proprio = take(30);
        let gait = take(4);
        let body = take(12);
        let action = take(JOINTS);
        let height_scan = take(scan_points);
        let rays = take(RAYS);
        QuadLayout {
            proprio,
            gait,
            body,
            action,
            height_scan,
            rays,
            len: at,
        }
    }
}

/// The bodies the envs draw.
#[derive(Clone, Debug)]
pub enum Bodies {
    /// A fresh body per episode from the size class's ranges, the layouts taken in turn by
    /// env index.
    Sampled(QuadrupedRanges, Vec<LegLayout>),
    /// One body for every env.
    Named(Arc<QuadrupedBody>),
}

/// How one env's last control step ended.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct QuadStepInfo {
    /// The episode ended (time-out, fall, off the field or blow-up) and a new one began.
    pub reset: bool,
    pub fell: bool,
    pub blew_up: bool,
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
}

struct Slot {
    rng: ChaCha8Rng,
    index: usize,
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
}

/// N quadruped envs.
pub struct QuadrupedEnv {
    ctx: Context,
    slots: Vec<Slot>,
    obs: Vec<f32>,
    infos: Vec<QuadStepInfo>,
    blowups: usize,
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
        let ctx = Context {
            cfg: cfg.clone(),
            ground: grid.fields.iter().map(ground_colliders).collect(),
            grid,
            layout: QuadLayout::new(scan.len()),
            scan,
            bodies,
            rays,
            noise: QuadNoise {
                lin_vel: s.lin_vel_noise,
                gravity: s.gravity_noise,
                joint_pos: s.joint_pos_noise,
                joint_vel: s.joint_vel_noise,
            },
        };
        let n = cfg.env.num_envs;
        let levels = (cfg.terrain.initial_level_max + 1).min(ctx.grid.rows);
        let slots: Vec<Slot> = (0..n)
            .into_par_iter()
            .map(|i| Slot::new(&ctx, i, i % levels))
            .collect();
        let mut env = QuadrupedEnv {
            obs: vec![0.0; n * ctx.layout.len],
            infos: vec![QuadStepInfo::default(); n],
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
                *info = slot.step(ctx, a);
                slot.observe(ctx, row);
            });
        self.blowups += self.infos.iter().filter(|i| i.blew_up).count();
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

    pub fn grid(&self) -> &HardGrid {
        &self.ctx.grid
    }

    /// The height scan's points.
    pub fn height_scan(&self) -> &HeightScan {
        &self.ctx.scan
    }
}

impl Slot {
    fn new(ctx: &Context, index: usize, level: usize) -> Self {
        let mut rng = ChaCha8Rng::seed_from_u64(ctx.cfg.env.seed);
        rng.set_stream(index as u64);
        let (body, field, sim, features) = Self::draw(ctx, &mut rng, index, level);
        let mut slot = Slot {
            features,
            rng,
            index,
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
    ) -> (Arc<QuadrupedBody>, usize, QuadrupedSim, [f32; 12]) {
        let body = match &ctx.bodies {
            Bodies::Named(b) => b.clone(),
            // `QuadrupedEnv::new` drew a standing body from these ranges, so a run of failed
            // draws ends.
            Bodies::Sampled(ranges, layouts) => Arc::new(loop {
                if let Ok(b) = sample_quadruped(ranges, layouts[index % layouts.len()], rng) {
                    break b;
                }
            }),
        };
        let grid = &ctx.grid;
        let field = level * grid.cols + rng.random_range(0..grid.cols);
        let d = &ctx.cfg.domain_rand;
        let dynamics = Dynamics {
            friction: uniform(rng, d.friction),
            added_mass: uniform(rng, d.added_mass) * body.base.mass,
            gain_factor: uniform(rng, d.gain_factor),
        };
        let f = &grid.fields[field];
        let c = 0.5 * f.raster.size();
        let yaw = rng.random_range(0.0..std::f32::consts::TAU);
        let z = f.start_height() + body.standing_height() + 0.02;
        let pose = Pose::from_parts(Vector::new(c, c, z), Rotation::from_rotation_z(yaw));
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
    }

    /// A new episode with a fresh draw, on this env's level.
    fn reset(&mut self, ctx: &Context) {
        let (body, field, sim, features) = Self::draw(ctx, &mut self.rng, self.index, self.level);
        self.sim = sim;
        self.features = features;
        self.body = body;
        self.field = field;
        self.begin(ctx);
    }

    fn step(&mut self, ctx: &Context, action: &[f32]) -> QuadStepInfo {
        let dt = ctx.cfg.env.control_dt;
        let b = &self.body;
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
        let p = self.sim.base_pose().translation;
        let ground = field.raster.height_at(p.x, p.y);
        let blew_up = self.sim.blown_up(ground);
        let up = (self.sim.base_pose().rotation * Vector::Z).z;
        let fell = !blew_up && up < FALLEN_UP_Z;
        let margin = 0.5;
        let off = !(margin..field.raster.size() - margin).contains(&p.x)
            || !(margin..field.raster.size() - margin).contains(&p.y);
        let timeout = self.steps as usize >= ctx.cfg.episode_steps();
        let reset = blew_up || fell || off || timeout;
        if reset {
            self.reset(ctx);
        }
        QuadStepInfo {
            reset,
            fell,
            blew_up,
        }
    }

    fn observe(&mut self, ctx: &Context, row: &mut [f32]) {
        let l = &ctx.layout;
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
        for (k, o) in row[l.gait.clone()].iter_mut().enumerate() {
            *o = (std::f32::consts::TAU * (self.phase + TROT[k])).sin();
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
        let rays = &mut row[l.rays.clone()];
        if ctx.rays {
            let eye = pose * b.camera;
            fast_rays(&field.raster, (eye.x, eye.y, yaw), rays);
        } else {
            rays.fill(0.0);
        }
    }
}
