//! One environment of a `VecEnv`: its body's world, random stream, episode and sensors.

use super::{CameraDraw, RaySource, StepInfo};
use crate::config::WheelConfig;
use crate::embodiment::{uniform, WheeledBody};
use crate::obs::SensorLayout;
use crate::physics::WheeledSim;
use crate::sensors::{
    fast_rays, wheeled_proprio, CameraMount, CameraSpec, DepthCamera, DepthToRays, HeightScan,
    RasterCamera, StripCache,
};
use crate::task::curriculum::next_level;
use crate::task::reward::{rest_of_goal, StepState, Terms};
use crate::task::{Episode, Outcome, RestWindow};
use crate::terrain::{RouteField, RouteHint, TerrainGrid};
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
    /// Training: rewards, the curriculum between levels, and a new random body per episode.
    pub training: bool,
    /// The exploration bias is still part of the reward.
    pub explore: bool,
    /// Training: the camera each episode draws (else the configured one).
    pub cameras: Option<CameraDraw>,
    /// The raster cameras' pixel tables, shared by the envs whose cameras have the same image.
    pub strips: StripCache,
}

/// The depth camera: its tables for the rasters, or for rendering it with its image buffer.
enum Camera {
    Raster(RasterCamera),
    Rendered {
        camera: DepthCamera,
        unify: DepthToRays,
        depth: Vec<f32>,
    },
}

impl Camera {
    /// The camera `spec` as `ctx.rays` reads it (none for the fast rays or none at all).
    fn of(ctx: &Context, spec: &CameraSpec) -> Option<Camera> {
        let threshold = ctx.cfg.sensors.ground_threshold;
        match ctx.rays {
            RaySource::Camera => {
                let camera = DepthCamera::new(*spec);
                let strips = ctx.strips.get(&camera);
                Some(Camera::Raster(RasterCamera::with_strips(
                    &camera, strips, threshold,
                )))
            }
            RaySource::RenderedCamera => {
                let camera = DepthCamera::new(*spec);
                Some(Camera::Rendered {
                    unify: DepthToRays::new(&camera, threshold),
                    depth: vec![0.0; spec.width * spec.height],
                    camera,
                })
            }
            RaySource::Fast | RaySource::Off => None,
        }
    }
}

/// The configured camera on `body`, with the field of view, mount height and pitch that
/// `ctx.cameras` draws where it is set.
fn draw_camera(ctx: &Context, body: &WheeledBody, rng: &mut impl Rng) -> CameraSpec {
    let mut spec = CameraSpec::from_config(&ctx.cfg.sensors.camera, body.length, body.height);
    if let Some(d) = ctx.cameras {
        spec.hfov = uniform(rng, d.hfov);
        if let Some(h) = d.height {
            spec.mount.z = uniform(rng, h);
        }
        if let Some(p) = d.pitch {
            spec.mount.pitch = uniform(rng, p);
        }
    }
    spec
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
    /// This episode's goal reward so far, as a share of its maximum.
    goal_share: f32,
    /// This episode's poses over the last second, to judge rest at the goal.
    rest: RestWindow,
    /// Geodesic distances to this episode's goal, for the privileged route hint.
    route: RouteField,
    /// The last hint and where it was read (the reward and the observation of a step read it
    /// at the same point).
    hint: Option<((f32, f32), RouteHint)>,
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
        let camera = draw_camera(ctx, &body, &mut rng);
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
        let camera_state = Camera::of(ctx, camera);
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
            goal_share: 0.0,
            rest: RestWindow::new((0.0, 0.0, 0.0)),
            route: RouteField::default(),
            hint: None,
        }
    }

    /// Moves this env to `subfield` with a fresh random body of the training distribution.
    fn respawn(&mut self, ctx: &Context, subfield: usize) {
        let cfg = &ctx.cfg;
        let body = WheeledBody::sample(&cfg.embodiment, &mut self.rng);
        let camera = draw_camera(ctx, &body, &mut self.rng);
        self.mount = camera.mount;
        self.camera = Camera::of(ctx, &camera);
        self.sim = WheeledSim::configured(&body, &cfg.env);
        self.sim
            .set_obstacles(&ctx.terrain.subfields[subfield].obstacles);
        self.subfield = subfield;
    }

    /// Moves the episode's clock to a random step in its first half.
    pub fn start_part_way(&mut self, ctx: &Context) {
        self.episode.step = self.rng.random_range(0..ctx.max_steps / 2);
    }

    /// A fresh body on a random column of `level`, in a new episode.
    pub fn move_to_level(&mut self, ctx: &Context, level: usize) {
        let subfield = ctx
            .terrain
            .index(level, self.rng.random_range(0..ctx.terrain.cols));
        self.respawn(ctx, subfield);
        self.reset(ctx);
    }

    /// The curriculum's next subfield after an episode that ended `final_distance` from its
    /// goal: a random column of the next level.
    fn next_subfield(&mut self, ctx: &Context, final_distance: f32, out_of_bounds: bool) -> usize {
        let t = &ctx.terrain;
        let level = t.subfields[self.subfield].level;
        let level = next_level(
            &ctx.cfg.curriculum,
            level,
            t.rows,
            final_distance,
            out_of_bounds,
            &mut self.rng,
        );
        t.index(level, self.rng.random_range(0..t.cols))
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
        let raster = &ctx.terrain.subfields[self.subfield].raster;
        let body = self.sim.body();
        self.route
            .build(raster, body.inscribed_radius(), body.radius(), episode.goal);
        self.hint = None;
        self.episode = episode;
        self.finished = false;
        self.goal_share = 0.0;
        self.rest = RestWindow::new((episode.start.0, episode.start.1, yaw));
    }

    /// The route hint at `p`, read once per point.
    fn hint(&mut self, ctx: &Context, p: (f32, f32)) -> RouteHint {
        match self.hint {
            Some((at, h)) if at == p => h,
            _ => {
                let h = self
                    .route
                    .hint(&ctx.terrain.subfields[self.subfield].raster, p);
                self.hint = Some((p, h));
                h
            }
        }
    }

    /// One control step; when the episode ends, starts the next or finishes the trial.
    pub fn step(&mut self, ctx: &Context, cmd: (f32, f32)) -> StepInfo {
        if self.finished {
            return StepInfo::default();
        }
        let (max_v, max_w) = {
            let b = self.sim.body();
            (b.max_lin_vel, b.max_ang_vel)
        };
        // Motor noise on what is driven; a zero command holds the wheels still.
        let noise = ctx.cfg.domain_rand.action_noise;
        let cmd = if noise > 0.0 {
            let mut noisy = |c: f32, max: f32| {
                let e = max * noise * self.rng.random_range(-1.0..=1.0);
                if c == 0.0 {
                    0.0
                } else {
                    c + e
                }
            };
            (noisy(cmd.0, max_v), noisy(cmd.1, max_w))
        } else {
            cmd
        };
        let last = self.commands[0];
        self.commands.rotate_right(1);
        self.commands[0] = cmd;
        let collided = self.sim.step(self.commands[self.delay]);
        self.episode.step += 1;
        let (x, y, yaw) = self.sim.pose();
        let field = &ctx.terrain.subfields[self.subfield];
        let mut outcome = self.episode.outcome(field, (x, y), ctx.max_steps);
        let mut info = StepInfo {
            outcome,
            collided,
            level: field.level,
            ..StepInfo::default()
        };
        if ctx.training {
            let norm = |c: (f32, f32)| {
                [
                    (c.0 / max_v).clamp(-1.0, 1.0),
                    (c.1 / max_w).clamp(-1.0, 1.0),
                ]
            };
            let distance = self.episode.distance_to_goal((x, y));
            let (gx, gy) = (self.episode.goal.0 - x, self.episode.goal.1 - y);
            let (to_goal, route_distance) = if ctx.cfg.sensors.route_hint {
                let h = self.hint(ctx, (x, y));
                (h.direction, h.remaining)
            } else if distance > 1e-6 {
                ((gx / distance, gy / distance), distance)
            } else {
                ((0.0, 0.0), distance)
            };
            let (vx, vy, wz) = self.sim.velocity();
            let (s, c) = yaw.sin_cos();
            let dt = ctx.cfg.env.control_dt;
            let tolerance = ctx.cfg.task.goal_tolerance;
            let rested = self.rest.push((x, y, yaw), dt) && distance <= tolerance;
            if outcome == Outcome::Running && rested {
                outcome = Outcome::Settled;
                info.outcome = outcome;
            }
            let state = StepState {
                distance,
                route_distance,
                velocity: (c * vx - s * vy, s * vx + c * vy),
                yaw_rate: wz,
                heading: (c, s),
                to_goal,
                v_ref: self.episode.v_ref,
                time_left_s: (ctx.max_steps - self.episode.step.min(ctx.max_steps)) as f32 * dt,
                collided,
                action: norm(cmd),
                last_action: norm(last),
                tolerance,
            };
            let mut terms = Terms::of(&state, &ctx.cfg.reward);
            if outcome == Outcome::Settled {
                terms.settled = rest_of_goal(&state, ctx.cfg.reward.goal_window_s);
            }
            info.reward = terms.reward(&ctx.cfg.reward, ctx.explore, dt);
            self.goal_share += terms.goal * dt + terms.settled;
        }
        if outcome != Outcome::Running {
            info.final_distance = self.episode.distance_to_goal((x, y));
            info.success = outcome == Outcome::Settled
                || (outcome == Outcome::TimeOut
                    && info.final_distance <= ctx.cfg.task.goal_tolerance);
            info.goal_share = self.goal_share;
            if ctx.training {
                let out = outcome == Outcome::OutOfBounds;
                let next = self.next_subfield(ctx, info.final_distance, out);
                self.respawn(ctx, next);
            }
            if ctx.auto_reset {
                self.reset(ctx);
            } else {
                self.finished = true;
            }
        }
        info
    }

    /// The depth image of the last observation, where the camera renders one.
    pub fn depth_image(&self) -> Option<crate::policy::DepthImage<'_>> {
        match &self.camera {
            Some(Camera::Rendered { camera, depth, .. }) => Some(crate::policy::DepthImage {
                camera: &camera.spec,
                depth,
            }),
            _ => None,
        }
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
        let field = &ctx.terrain.subfields[self.subfield];
        let raster = &field.raster;
        let rays = &mut row[l.rays.clone()];
        match &mut self.camera {
            None if ctx.rays == RaySource::Off => {}
            None => fast_rays(raster, self.ray_pose(pose), rays),
            Some(Camera::Raster(cam)) => cam.rays(raster, &field.obstacles, pose, rays),
            Some(Camera::Rendered {
                camera,
                unify,
                depth,
            }) => {
                camera.render(self.sim.world(), self.sim.base_handle(), pose, depth);
                unify.convert(depth, rays);
            }
        }
        let hint = self.hint(ctx, (pose.0, pose.1));
        let (sy, cy) = pose.2.sin_cos();
        let (dx, dy) = hint.direction;
        row[l.route.clone()].copy_from_slice(&[
            hint.remaining,
            cy * dx + sy * dy,
            -sy * dx + cy * dy,
        ]);
        let scan = &mut row[l.height_scan.clone()];
        ctx.scan.measure(raster, pose, scan);
        let noise = ctx.cfg.domain_rand.height_scan_noise;
        if noise > 0.0 {
            for h in scan {
                *h += noise * self.rng.random_range(-1.0..=1.0);
            }
        }
    }
}
