//! `VecEnv`: N wheeled environments stepped in parallel with rayon, each with its own rapier
//! world and random stream, writing its observations into one preallocated row-major buffer.
//! An env that ends its episode resets itself in the same step, so its row then holds the first
//! observation of the next episode; `infos` says how the last one ended.

mod quadruped;
mod slot;
mod train;

use crate::config::WheelConfig;
use crate::embodiment::WheeledBody;
pub use crate::obs::QuadLayout;
use crate::obs::SensorLayout;
use crate::sensors::{CameraSpec, HeightScan, StripCache};
use crate::task::{Episode, Outcome};
use crate::terrain::{Subfield, TerrainGrid};
pub use quadruped::{Bodies, QuadStart, QuadStepInfo, QuadrupedEnv, CONTACT_SLACK};
use rayon::prelude::*;
use slot::{Context, Slot};
use std::sync::Arc;
pub use train::{TrainEnv, Transition};

/// Where the 128 unified rays come from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RaySource {
    /// Sphere tracing on the rasters (training).
    Fast,
    /// The depth camera's rays computed on the rasters (`sensors::RasterCamera`): what §IV-B1
    /// makes of its image, without rendering it (evaluation, distillation).
    Camera,
    /// The depth camera rendered in rapier and converted by §IV-B1: the reference that the
    /// raster camera is checked against.
    RenderedCamera,
    /// None: the rows' ray fields stay zero (for the privileged expert, which does not read them).
    Off,
}

impl RaySource {
    /// Its name in reports and JSON.
    pub fn name(self) -> &'static str {
        match self {
            RaySource::Fast => "fast",
            RaySource::Camera => "camera",
            RaySource::RenderedCamera => "rendered-camera",
            RaySource::Off => "none",
        }
    }
}

/// The camera a training env draws for each episode (distillation's camera diversity, §IV-B1):
/// the configured camera on the episode's body, with its horizontal field of view, and where
/// given its mount height above the floor and its downward pitch, drawn uniformly from these
/// ranges (m; rad).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CameraDraw {
    pub hfov: [f32; 2],
    pub height: Option<[f32; 2]>,
    pub pitch: Option<[f32; 2]>,
}

/// What one env's last control step did.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StepInfo {
    /// How the episode ended, or `Running`.
    pub outcome: Outcome,
    /// The body touched an obstacle during the step.
    pub collided: bool,
    /// At an episode's end: within the goal tolerance of the goal.
    pub success: bool,
    /// At an episode's end: its final distance to the goal, m.
    pub final_distance: f32,
    /// The level of the subfield the step was taken on.
    pub level: usize,
    /// Training only: the step's reward.
    pub reward: f32,
    /// Training only, at an episode's end: its goal reward as a share of the maximum.
    pub goal_share: f32,
}

/// One evaluation trial: a body with its camera on a subfield, and the episode it runs.
#[derive(Clone, Debug)]
pub struct Trial {
    pub subfield: usize,
    pub body: WheeledBody,
    pub camera: CameraSpec,
    pub episode: Episode,
    /// Initial heading, rad.
    pub yaw: f32,
    /// The trial's number in its protocol, and the random stream its env draws from.
    pub stream: u64,
}

impl Context {
    fn new(
        cfg: &WheelConfig,
        terrain: Arc<TerrainGrid>,
        rays: RaySource,
        auto_reset: bool,
        training: bool,
    ) -> Self {
        let scan = HeightScan::new(&cfg.sensors.height_scan);
        Context {
            cfg: cfg.clone(),
            layout: SensorLayout::wheeled(scan.len()),
            scan,
            terrain,
            rays,
            max_steps: cfg.episode_steps(),
            auto_reset,
            training,
            explore: true,
            cameras: None,
            strips: StripCache::default(),
        }
    }
}

/// N environments of one configuration.
pub struct VecEnv {
    ctx: Context,
    slots: Vec<Slot>,
    obs: Vec<f32>,
    infos: Vec<StepInfo>,
}

impl VecEnv {
    /// Builds `cfg.env.num_envs` envs on a freshly generated terrain.
    pub fn new(cfg: &WheelConfig, rays: RaySource) -> Self {
        let terrain = Arc::new(TerrainGrid::generate(
            &cfg.terrain,
            cfg.sensors.ground_threshold,
        ));
        Self::with_terrain(cfg, terrain, rays)
    }

    /// Builds the envs on a given terrain (shared between env sets, or hand-made in tests).
    /// Env `i` draws its body and every later random number from stream `i` of the seed. The
    /// envs are spread evenly over the subfields of levels `0..=initial_level_max`, neighbours
    /// sharing a subfield, so that the threads' caches hold the rasters they read.
    pub fn with_terrain(cfg: &WheelConfig, terrain: Arc<TerrainGrid>, rays: RaySource) -> Self {
        Self::spread(Context::new(cfg, terrain, rays, true, false))
    }

    /// Training envs on a freshly generated terrain: as `new`, and each step also computes its
    /// reward; at an episode's end the curriculum picks the next level and the env draws a new
    /// random body. The expert reads the height scan, so PPO casts no rays (`RaySource::Off`);
    /// distillation casts the fast rays for the student. The first episodes start part-way
    /// through their time (as legged_gym randomises `episode_length_buf`), so that the envs'
    /// episodes do not all end in the same iteration.
    pub fn training(cfg: &WheelConfig, rays: RaySource) -> Self {
        Self::training_with(cfg, rays, None)
    }

    /// Training envs (as `training`) that see through the depth camera (`RaySource::Camera`),
    /// each episode through one drawn by `cameras`.
    pub fn training_with_cameras(cfg: &WheelConfig, cameras: CameraDraw) -> Self {
        Self::training_with(cfg, RaySource::Camera, Some(cameras))
    }

    fn training_with(cfg: &WheelConfig, rays: RaySource, cameras: Option<CameraDraw>) -> Self {
        let terrain = Arc::new(TerrainGrid::generate(
            &cfg.terrain,
            cfg.sensors.ground_threshold,
        ));
        let mut ctx = Context::new(cfg, terrain, rays, true, true);
        ctx.cameras = cameras;
        let mut env = Self::spread(ctx);
        env.observe_each(|slot, ctx| slot.start_part_way(ctx));
        env
    }

    fn spread(ctx: Context) -> Self {
        let cfg = &ctx.cfg;
        let n = cfg.env.num_envs;
        let levels = (cfg.terrain.initial_level_max + 1).min(ctx.terrain.rows);
        let cols = ctx.terrain.cols;
        let fields = levels * cols;
        let slots: Vec<Slot> = (0..n)
            .into_par_iter()
            .map(|i| {
                let k = i * fields / n;
                Slot::sampled(&ctx, i as u64, ctx.terrain.index(k / cols, k % cols))
            })
            .collect();
        let mut env = VecEnv::from_slots(ctx, slots);
        env.reset_all();
        env
    }

    /// One env per trial, each running its given episode once: when it ends the env stops and
    /// its row keeps its last observation (`is_finished`). Random draws (observation noise,
    /// domain randomisation) come from stream `trial.stream` of the configured seed.
    pub fn trials(
        cfg: &WheelConfig,
        terrain: Arc<TerrainGrid>,
        trials: &[Trial],
        rays: RaySource,
    ) -> Self {
        let ctx = Context::new(cfg, terrain, rays, false, false);
        let slots: Vec<Slot> = trials
            .par_iter()
            .map(|t| {
                let mut slot = Slot::new(&ctx, t.stream, t.subfield, &t.body, &t.camera);
                slot.begin(&ctx, t.episode, t.yaw);
                slot
            })
            .collect();
        let mut env = VecEnv::from_slots(ctx, slots);
        env.observe_each(|_, _| {});
        env
    }

    /// Applies `f` to every env, then writes its observation row, in parallel.
    fn observe_each(&mut self, f: impl Fn(&mut Slot, &Context) + Sync) {
        let ctx = &self.ctx;
        self.slots
            .par_iter_mut()
            .zip(self.obs.par_chunks_mut(ctx.layout.len))
            .for_each(|(slot, row)| {
                f(slot, ctx);
                slot.observe(ctx, row);
            });
    }

    fn from_slots(ctx: Context, slots: Vec<Slot>) -> Self {
        let n = slots.len();
        VecEnv {
            obs: vec![0.0; n * ctx.layout.len],
            infos: vec![StepInfo::default(); n],
            ctx,
            slots,
        }
    }

    /// Whether env `i`'s trial has ended (always false with auto-reset).
    pub fn is_finished(&self, i: usize) -> bool {
        self.slots[i].finished
    }

    /// Ends env `i`'s trial now.
    pub fn finish(&mut self, i: usize) {
        self.slots[i].finished = true;
    }

    /// Starts a new episode in every env.
    pub fn reset_all(&mut self) {
        self.observe_each(|slot, ctx| slot.reset(ctx));
        self.infos.fill(StepInfo::default());
    }

    /// One control step of every env; `actions` holds N commands `(v, ω)` in m/s and rad/s,
    /// clipped to each body's limits.
    pub fn step(&mut self, actions: &[f32]) {
        assert_eq!(actions.len(), 2 * self.slots.len(), "one (v, ω) per env");
        let ctx = &self.ctx;
        self.slots
            .par_iter_mut()
            .zip(self.obs.par_chunks_mut(ctx.layout.len))
            .zip(self.infos.par_iter_mut())
            .zip(actions.par_chunks(2))
            .for_each(|(((slot, row), info), a)| {
                *info = slot.step(ctx, (a[0], a[1]));
                slot.observe(ctx, row);
            });
    }

    /// Switches the exploration bias of the training reward on or off.
    pub fn set_exploration(&mut self, on: bool) {
        self.ctx.explore = on;
    }

    /// Moves env `i` to `level` (a random column) with a fresh body and a new episode, as the
    /// curriculum would; for resuming a run at its saved levels.
    pub fn place_on_level(&mut self, i: usize, level: usize) {
        let ctx = &self.ctx;
        let n = ctx.layout.len;
        self.slots[i].move_to_level(ctx, level.min(ctx.terrain.rows - 1));
        self.slots[i].observe(ctx, &mut self.obs[i * n..(i + 1) * n]);
    }

    pub fn num_envs(&self) -> usize {
        self.slots.len()
    }

    /// The layout of one observation row.
    pub fn layout(&self) -> &SensorLayout {
        &self.ctx.layout
    }

    /// All observation rows, `num_envs × layout().len`.
    pub fn obs(&self) -> &[f32] {
        &self.obs
    }

    /// How each env's last step went.
    pub fn infos(&self) -> &[StepInfo] {
        &self.infos
    }

    pub fn terrain(&self) -> &TerrainGrid {
        &self.ctx.terrain
    }

    /// The height-scan points in the base frame.
    pub fn height_scan(&self) -> &HeightScan {
        &self.ctx.scan
    }

    /// Env `i`'s body, pose `(x, y, yaw)` in its subfield, subfield and episode.
    pub fn body(&self, i: usize) -> &WheeledBody {
        self.slots[i].sim.body()
    }

    pub fn pose(&self, i: usize) -> (f32, f32, f32) {
        self.slots[i].sim.pose()
    }

    pub fn subfield(&self, i: usize) -> &Subfield {
        &self.ctx.terrain.subfields[self.slots[i].subfield]
    }

    /// Env `i`'s base-frame velocity `(v_x, v_y, ω)`.
    pub fn velocity(&self, i: usize) -> (f32, f32, f32) {
        self.slots[i].sim.velocity()
    }

    pub fn episode(&self, i: usize) -> &Episode {
        &self.slots[i].episode
    }

    /// Env `i`'s depth image of its last observation, where it renders one
    /// (`RaySource::RenderedCamera`).
    pub fn depth_image(&self, i: usize) -> Option<crate::policy::DepthImage<'_>> {
        self.slots[i].depth_image()
    }

    /// The horizontal origin of env `i`'s rays (its camera) in subfield coordinates.
    pub fn ray_origin(&self, i: usize) -> (f32, f32) {
        let s = &self.slots[i];
        let p = s.ray_pose(s.sim.pose());
        (p.0, p.1)
    }
}
