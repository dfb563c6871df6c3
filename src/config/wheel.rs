//! `configs/wheel.toml`: the wheeled simulation. The shipped file documents every key.

use super::{Check, CurriculumConfig, NetConfig, PpoConfig, RewardConfig, TrainConfig, Validate};
use serde::{Deserialize, Serialize};

/// The whole wheeled configuration.
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct WheelConfig {
    pub env: EnvConfig,
    pub terrain: TerrainConfig,
    pub embodiment: WheeledRanges,
    pub sensors: SensorConfig,
    pub domain_rand: DomainRandConfig,
    pub task: TaskConfig,
    pub reward: RewardConfig,
    pub curriculum: CurriculumConfig,
    pub policy: NetConfig,
    pub ppo: PpoConfig,
    pub train: TrainConfig,
}

/// How physics substeps are taken inside one control step.
#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum SubstepMode {
    /// `physics_substeps` rapier steps, the drive re-evaluated before each.
    Steps,
    /// One rapier step of the whole control step with `physics_substeps` solver substeps.
    Solver,
}

#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct EnvConfig {
    pub num_envs: usize,
    pub episode_s: f32,
    pub control_dt: f32,
    pub physics_substeps: usize,
    pub substep_mode: SubstepMode,
    pub seed: u64,
}

#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct TerrainConfig {
    pub rows: usize,
    pub cols: usize,
    pub subfield_size: f32,
    pub cell: f32,
    pub start_radius: f32,
    pub clearance: f32,
    pub initial_level_max: usize,
    pub seed: u64,
    pub obstacles: ObstacleConfig,
}

#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ObstacleConfig {
    pub count: [usize; 2],
    pub size_easy: [f32; 2],
    pub size_hard: [f32; 2],
    pub height: [f32; 2],
    pub box_weight: f32,
    pub pyramid_weight: f32,
    pub cylinder_weight: f32,
}

/// Sampling ranges of random wheeled bodies.
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct WheeledRanges {
    pub mass: [f32; 2],
    pub length: [f32; 2],
    pub width: [f32; 2],
    pub height: [f32; 2],
    pub cylinder_prob: f32,
    pub max_lin_vel: [f32; 2],
    pub max_ang_vel: [f32; 2],
    pub max_lin_acc: [f32; 2],
    pub max_ang_acc: [f32; 2],
}

#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct SensorConfig {
    pub lin_vel_noise: f32,
    pub ang_vel_noise: f32,
    pub ground_threshold: f32,
    pub height_scan: HeightScanConfig,
    pub camera: CameraConfig,
    /// The expert observes the privileged route hint, and its reward follows the route
    /// (exploration along the route's direction, the goal kernel on the geodesic distance).
    /// Defaults to off only so that checkpoints made before the key existed still load.
    #[serde(default)]
    pub route_hint: bool,
    /// The expert observes its body's limits (top speed and yaw rate, the rated
    /// accelerations). Defaults to off only so that checkpoints made before the key existed
    /// still load.
    #[serde(default)]
    pub body_limits: bool,
}

#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct HeightScanConfig {
    pub length: f32,
    pub width: f32,
    pub spacing: f32,
}

impl HeightScanConfig {
    /// Range checks of `[sensors.height_scan]`.
    pub fn check(&self, c: &mut Check) {
        c.within("sensors.height_scan.length", self.length, 0.1, 10.0);
        c.within("sensors.height_scan.width", self.width, 0.1, 10.0);
        c.within("sensors.height_scan.spacing", self.spacing, 0.02, 1.0);
    }

    /// Points along x and along y.
    pub fn grid(&self) -> (usize, usize) {
        let n = |extent: f32| (extent / self.spacing + 1e-3).floor() as usize + 1;
        (n(self.length), n(self.width))
    }
}

#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct CameraConfig {
    pub width: usize,
    pub height: usize,
    pub hfov_deg: f32,
    pub pitch_deg: f32,
    pub mount_back: f32,
    pub mount_up: f32,
    pub min_range: f32,
    pub max_range: f32,
}

#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct DomainRandConfig {
    pub friction: [f32; 2],
    pub added_mass: [f32; 2],
    pub action_delay_steps: [usize; 2],
    pub action_noise: f32,
    pub height_scan_noise: f32,
}

#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct TaskConfig {
    pub goal_distance: [f32; 2],
    pub ref_speed: [f32; 2],
    pub goal_tolerance: f32,
}

impl TaskConfig {
    /// Checks the keys of a `[task]` table for subfields `subfield_size` m wide.
    pub fn check(&self, c: &mut Check, subfield_size: f32) {
        c.range("goal_distance", self.goal_distance, 0.5, 50.0);
        c.range("ref_speed", self.ref_speed, 0.01, 10.0);
        c.within("goal_tolerance", self.goal_tolerance, 0.05, 5.0);
        c.holds(
            "goal_distance",
            self.goal_distance[0] < subfield_size,
            "the shortest goal distance must fit inside a subfield",
        );
    }
}

impl WheelConfig {
    /// The shipped `configs/wheel.toml`, compiled in so tests and benches share its values.
    pub fn shipped() -> Self {
        super::parse(
            include_str!("../../configs/wheel.toml"),
            std::path::Path::new("configs/wheel.toml"),
        )
        .expect("the shipped configs/wheel.toml is valid")
    }

    /// Control steps in one episode.
    pub fn episode_steps(&self) -> u32 {
        (self.env.episode_s / self.env.control_dt).round() as u32
    }
}

impl Validate for WheelConfig {
    fn validate(&self, c: &mut Check) {
        let e = &self.env;
        c.within("env.num_envs", e.num_envs, 1, 65536);
        c.within("env.episode_s", e.episode_s, 1.0, 600.0);
        c.within("env.control_dt", e.control_dt, 0.005, 0.1);
        c.within("env.physics_substeps", e.physics_substeps, 1, 16);

        let t = &self.terrain;
        t.check(c, self.sensors.ground_threshold);

        let b = &self.embodiment;
        c.range("embodiment.mass", b.mass, 0.1, 500.0);
        c.range("embodiment.length", b.length, 0.05, 3.0);
        c.range("embodiment.width", b.width, 0.05, 3.0);
        c.range("embodiment.height", b.height, 0.02, 2.0);
        c.within("embodiment.cylinder_prob", b.cylinder_prob, 0.0, 1.0);
        c.range("embodiment.max_lin_vel", b.max_lin_vel, 0.05, 10.0);
        c.range("embodiment.max_ang_vel", b.max_ang_vel, 0.1, 20.0);
        c.range("embodiment.max_lin_acc", b.max_lin_acc, 0.01, 100.0);
        c.range("embodiment.max_ang_acc", b.max_ang_acc, 0.01, 200.0);

        let s = &self.sensors;
        c.within("sensors.lin_vel_noise", s.lin_vel_noise, 0.0, 1.0);
        c.within("sensors.ang_vel_noise", s.ang_vel_noise, 0.0, 2.0);
        c.within("sensors.ground_threshold", s.ground_threshold, 0.0, 0.5);
        s.height_scan.check(c);
        let k = &s.camera;
        c.within("sensors.camera.width", k.width, 8, 2048);
        c.within("sensors.camera.height", k.height, 4, 2048);
        c.within("sensors.camera.hfov_deg", k.hfov_deg, 10.0, 170.0);
        c.within("sensors.camera.pitch_deg", k.pitch_deg, -45.0, 60.0);
        c.within("sensors.camera.mount_back", k.mount_back, 0.0, 1.0);
        c.within("sensors.camera.mount_up", k.mount_up, 0.0, 1.0);
        c.within("sensors.camera.min_range", k.min_range, 0.0, 5.0);
        c.within("sensors.camera.max_range", k.max_range, 1.0, 100.0);

        let d = &self.domain_rand;
        c.range("domain_rand.friction", d.friction, 0.05, 3.0);
        c.range("domain_rand.added_mass", d.added_mass, -0.5, 2.0);
        c.range(
            "domain_rand.action_delay_steps",
            d.action_delay_steps,
            0,
            10,
        );
        c.within("domain_rand.action_noise", d.action_noise, 0.0, 1.0);
        c.within(
            "domain_rand.height_scan_noise",
            d.height_scan_noise,
            0.0,
            1.0,
        );

        c.nested("task", |c| self.task.check(c, t.subfield_size));
        self.reward.check(c);
        self.curriculum.check(c);
        self.policy.check(c);
        self.ppo.check(c);
        self.train.check(c);
    }
}

impl TerrainConfig {
    /// Range checks of `[terrain]`; obstacles must be taller than `ground_threshold`.
    pub fn check(&self, c: &mut Check, ground_threshold: f32) {
        c.within("terrain.rows", self.rows, 1, 64);
        c.within("terrain.cols", self.cols, 1, 256);
        c.within("terrain.subfield_size", self.subfield_size, 4.0, 50.0);
        c.within("terrain.cell", self.cell, 0.01, 0.2);
        c.within("terrain.start_radius", self.start_radius, 0.3, 5.0);
        c.within("terrain.clearance", self.clearance, 0.05, 2.0);
        c.holds(
            "terrain.initial_level_max",
            self.initial_level_max < self.rows,
            &format!(
                "{} is not a level: allowed 0 ..= {} (terrain.rows - 1)",
                self.initial_level_max,
                self.rows.saturating_sub(1)
            ),
        );
        c.holds(
            "terrain.start_radius",
            2.0 * self.start_radius < self.subfield_size,
            "the start zone must fit inside the subfield",
        );
        let o = &self.obstacles;
        c.range("terrain.obstacles.count", o.count, 0, 400);
        c.range("terrain.obstacles.size_easy", o.size_easy, 0.05, 5.0);
        c.range("terrain.obstacles.size_hard", o.size_hard, 0.05, 5.0);
        c.range("terrain.obstacles.height", o.height, 0.05, 5.0);
        c.within("terrain.obstacles.box_weight", o.box_weight, 0.0, f32::MAX);
        c.within(
            "terrain.obstacles.pyramid_weight",
            o.pyramid_weight,
            0.0,
            f32::MAX,
        );
        c.within(
            "terrain.obstacles.cylinder_weight",
            o.cylinder_weight,
            0.0,
            f32::MAX,
        );
        c.holds(
            "terrain.obstacles",
            o.count[1] == 0 || o.box_weight + o.pyramid_weight + o.cylinder_weight > 0.0,
            "box_weight, pyramid_weight and cylinder_weight cannot all be 0",
        );
        c.holds(
            "terrain.obstacles.height",
            o.height[0] > ground_threshold,
            "the lowest obstacle must be taller than sensors.ground_threshold",
        );
    }
}
