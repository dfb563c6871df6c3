//! One environment of a `VecEnv`: its body's world, random stream, episode and sensors.

use super::{RaySource, StepInfo};
use crate::config::WheelConfig;
use crate::embodiment::{uniform, WheeledBody};
use crate::obs::SensorLayout;
use crate::physics::WheeledSim;
use crate::sensors::{
    fast_rays, wheeled_proprio, CameraMount, CameraSpec, DepthCamera, DepthToRays, HeightScan,
};
use crate::task::{Episode, Outcome};
use crate::terrain::TerrainGrid;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::sync::Arc;

/// The largest action delay a configuration may ask for, in control steps.
const MAX_DELAY: usize = 10;

/// What every env reads and none writes.
pub struct Context {
    pub cfg: WheelConfig,
    pub terrain: Arc<TerrainGrid>,
    pub scan: HeightScan,
    pub layout: SensorLayout,
    pub rays: RaySource,
    pub max_steps: u32,
    /// Envs start a new episode when one ends (training), or stop (evaluation trials).
    pub auto_reset: bool,
}

/// The depth camera with its projection and its image buffer.
struct Camera {
    camera: DepthCamera,
    unify: DepthToRays,
    depth: Vec<f32>,
}

pub struct Slot {
    rng: ChaCha8Rng,
    pub sim: WheeledSim,
    pub subfield: usize,
    pub episode: Episode,
    /// Set when a trial's episode has ended (without auto-reset): the env no longer steps.
    pub finished: bool,
    mount: CameraMount,
    camera: Option<Camera>,
    /// Commands of the last `MAX_DELAY + 1` steps, newest first, and this episode's delay.
    commands: [(f32, f32); MAX_DELAY + 1],
    delay: usize,
}

impl Slot {
    /// An env on `subfield` with `body` and its camera, drawing from random stream `stream`.
    pub fn new(
        ctx: &Context,
        stream: u64,
        subfield: usize,
        body: &WheeledBody,
        camera: &CameraSpec,
    ) -> Self {
        let mut rng = ChaCha8Rng::seed_from_u64(ctx.cfg.env.seed);
        rng.set_stream(stream);
        Self::with_rng(ctx, rng, subfield, body, camera)
    }

    /// A random body of the training distribution, drawn from stream `stream`.
    pub fn sampled(ctx: &Context, stream: u64, subfield: usize) -> Self {
        let cfg = &ctx.cfg;
        let mut rng = ChaCha8Rng::seed_from_u64(cfg.env.seed);
        rng.set_stream(stream);
        let body = WheeledBody::sample(&cfg.embodiment, &mut rng);
        let camera = CameraSpec::from_config(&cfg.sensors.camera, body.length, body.height);
        Self::with_rng(ctx, rng, subfield, &body, &camera)
    }

    fn with_rng(
        ctx: &Context,
        rng: ChaCha8Rng,
        subfield: usize,
        body: &WheeledBody,
        camera: &CameraSpec,
    ) -> Self {
        let mut sim = WheeledSim::configured(body, &ctx.cfg.env);
        sim.set_obstacles(&ctx.terrain.subfields[subfield].obstacles);
        let camera_state = (ctx.rays == RaySource::Camera).then(|| {
            let camera = DepthCamera::new(*camera);
            Camera {
                unify: DepthToRays::new(&camera, ctx.cfg.sensors.ground_threshold),
                depth: vec![0.0; camera.spec.width * camera.spec.height],
                camera,
            }
        });
        Slot {
            rng,
            sim,
            subfield,
            episode: Episode {
                start: (0.0, 0.0),
                goal: (0.0, 0.0),
                v_ref: 0.0,
                step: 0,
            },
            finished: false,
            mount: camera.mount,
            camera: camera_state,
            commands: [(0.0, 0.0); MAX_DELAY + 1],
            delay: 0,
        }
    }

    /// A new episode: randomised dynamics and delay, a start in the start zone with a random
    /// heading, a reachable goal and a reference speed.
    pub fn reset(&mut self, ctx: &Context) {
        let field = &ctx.terrain.subfields[self.subfield];
        let body = self.sim.body();
        let (radius, max_speed) = (body.radius(), body.max_lin_vel);
        let start = field.sample_start(radius, &mut self.rng);
        let yaw = self
            .rng
            .random_range(-std::f32::consts::PI..std::f32::consts::PI);
        let episode = Episode::sample(&ctx.cfg.task, field, start, max_speed, &mut self.rng);
        self.begin(ctx, episode, yaw);
    }

    /// Starts `episode` facing `yaw`, with this episode's randomised dynamics and delay.
    pub fn begin(&mut self, ctx: &Context, episode: Episode, yaw: f32) {
        let dr = &ctx.cfg.domain_rand;
        let mass = self.sim.body().mass * (1.0 + uniform(&mut self.rng, dr.added_mass));
        let friction = uniform(&mut self.rng, dr.friction);
        self.sim.set_dynamics(mass, friction);
        let [lo, hi] = dr.action_delay_steps;
        self.delay = self.rng.random_range(lo..=hi).min(MAX_DELAY);
        self.commands = [(0.0, 0.0); MAX_DELAY + 1];
        self.sim.place(episode.start.0, episode.start.1, yaw);
        self.episode = episode;
        self.finished = false;
    }

    /// One control step; when the episode ends, starts the next or finishes the trial.
    pub fn step(&mut self, ctx: &Context, cmd: (f32, f32)) -> StepInfo {
        if self.finished {
            return StepInfo::default();
        }
        self.commands.rotate_right(1);
        self.commands[0] = cmd;
        let collided = self.sim.step(self.commands[self.delay]);
        self.episode.step += 1;
        let (x, y, _) = self.sim.pose();
        let field = &ctx.terrain.subfields[self.subfield];
        let outcome = self.episode.outcome(field, (x, y), ctx.max_steps);
        let mut info = StepInfo {
            outcome,
            collided,
            ..StepInfo::default()
        };
        if outcome != Outcome::Running {
            info.final_distance = self.episode.distance_to_goal((x, y));
            info.success =
                outcome == Outcome::TimeOut && info.final_distance <= ctx.cfg.task.goal_tolerance;
            if ctx.auto_reset {
                self.reset(ctx);
            } else {
                self.finished = true;
            }
        }
        info
    }

    /// The camera's horizontal position and the heading, for a base at `pose`.
    pub fn ray_pose(&self, (x, y, yaw): (f32, f32, f32)) -> (f32, f32, f32) {
        let (s, c) = yaw.sin_cos();
        let m = &self.mount;
        (x + c * m.x - s * m.y, y + s * m.x + c * m.y, yaw)
    }

    /// Writes this env's observation row.
    pub fn observe(&mut self, ctx: &Context, row: &mut [f32]) {
        if self.finished {
            return;
        }
        let l = &ctx.layout;
        let s = &ctx.cfg.sensors;
        let pose = self.sim.pose();
        let (vx, _, wz) = self.sim.velocity();
        wheeled_proprio(
            vx,
            wz,
            (s.lin_vel_noise, s.ang_vel_noise),
            &mut self.rng,
            &mut row[l.proprio.clone()],
        );
        let g = self.episode.goal_in_base(pose);
        row[l.goal.start] = g.0;
        row[l.goal.start + 1] = g.1;
        row[l.v_ref] = self.episode.v_ref;
        row[l.time_left] = self.episode.time_left(ctx.max_steps);
        let raster = &ctx.terrain.subfields[self.subfield].raster;
        match &mut self.camera {
            None => fast_rays(raster, self.ray_pose(pose), &mut row[l.rays.clone()]),
            Some(cam) => {
                cam.camera.render(
                    self.sim.world(),
                    self.sim.base_handle(),
                    pose,
                    &mut cam.depth,
                );
                cam.unify.convert(&cam.depth, &mut row[l.rays.clone()]);
            }
        }
        ctx.scan
            .measure(raster, pose, &mut row[l.height_scan.clone()]);
    }
}
