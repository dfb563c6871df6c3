//! `configs/quadruped.toml`: the quadruped simulation: procedural bodies of each size class,
//! the hard terrains, sensors and domain randomisation. The shipped file documents every key.

use super::{Check, HeightScanConfig, SubstepMode, TerrainConfig, Validate};
use crate::embodiment::LegLayout;
use serde::{Deserialize, Serialize};

#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct QuadrupedConfig {
    pub env: QuadEnvConfig,
    pub bodies: BodiesConfig,
    pub small: QuadrupedRanges,
    pub large: QuadrupedRanges,
    pub terrain: TerrainConfig,
    pub hard_terrain: HardTerrainConfig,
    pub sensors: QuadSensorConfig,
    pub domain_rand: QuadDomainRand,
}

#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct QuadEnvConfig {
    pub num_envs: usize,
    pub episode_s: f32,
    pub control_dt: f32,
    pub physics_substeps: usize,
    pub substep_mode: SubstepMode,
    pub solver_iterations: usize,
    pub internal_pgs_iterations: usize,
    /// Whether each calf carries a capsule collider from the knee to just above the foot that
    /// touches the ground and obstacles (as legged_gym's calf meshes do), or the foot alone
    /// touches them; off in files written before the key.
    #[serde(default)]
    pub calf_contacts: bool,
    /// How the legs are jointed to the base; a multibody in files written before the key.
    #[serde(default)]
    pub articulation: Articulation,
    pub seed: u64,
}

/// How a quadruped's links are jointed.
#[derive(Clone, Copy, Debug, Default, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum Articulation {
    /// One rapier multibody in reduced coordinates (the free base and 12 revolute joints).
    #[default]
    Multibody,
    /// 13 rigid bodies held together by rapier's impulse joints (maximal coordinates), each
    /// joint's armature added to its child link's inertia about the joint axis.
    Impulse,
}

impl QuadEnvConfig {
    /// The physics step: the control step over its substeps, s.
    pub fn physics_dt(&self) -> f32 {
        self.control_dt / self.physics_substeps as f32
    }
}

/// Which size class and leg layouts the envs draw their bodies from.
#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq, Eq, clap::ValueEnum)]
#[serde(rename_all = "lowercase")]
pub enum SizeClass {
    /// Under 30 kg (the `[small]` ranges).
    Small,
    /// Over 30 kg (the `[large]` ranges).
    Large,
}

#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct BodiesConfig {
    pub class: SizeClass,
    pub layouts: Vec<LegLayout>,
}

/// Sampling ranges of one size class around a template robot (GenLoco; paper eq. 3).
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct QuadrupedRanges {
    pub total_mass: [f32; 2],
    pub scale: [f32; 2],
    pub base_half_extents: [f32; 3],
    pub base_extent_factor: [f32; 2],
    pub hip: [f32; 2],
    pub hip_x_factor: [f32; 2],
    pub lateral: f32,
    pub calf: [f32; 2],
    pub thigh_ratio: [f32; 2],
    pub foot_radius: f32,
    pub masses: [f32; 4],
    pub mass_factor: [f32; 2],
    pub kp: f32,
    pub kd: f32,
    pub gain_factor: [f32; 2],
    pub torque: [f32; 3],
    pub velocity: [f32; 3],
    pub stance_depth: [f32; 2],
    pub hip_abduction: [f32; 2],
    pub base_com: [f32; 3],
    pub base_inertia_factor: [f32; 2],
    pub thigh_com: [f32; 2],
    pub thigh_com_lateral: f32,
    pub calf_com: [f32; 2],
    pub action_scale: f32,
}

impl QuadrupedRanges {
    /// Total mass of the template, kg.
    pub fn template_mass(&self) -> f32 {
        self.masses[0] + 4.0 * (self.masses[1] + self.masses[2] + self.masses[3])
    }

    fn check(&self, key: &str, c: &mut Check) {
        let k = |s: &str| format!("{key}.{s}");
        c.range(&k("total_mass"), self.total_mass, 0.5, 500.0);
        c.range(&k("scale"), self.scale, 0.2, 5.0);
        for (i, &h) in self.base_half_extents.iter().enumerate() {
            c.within(&format!("{key}.base_half_extents[{i}]"), h, 0.01, 2.0);
        }
        c.range(&k("base_extent_factor"), self.base_extent_factor, 0.1, 5.0);
        c.within(&k("hip[0]"), self.hip[0], 0.02, 2.0);
        c.within(&k("hip[1]"), self.hip[1], 0.0, 1.0);
        c.range(&k("hip_x_factor"), self.hip_x_factor, 0.3, 3.0);
        c.within(&k("lateral"), self.lateral, 0.0, 1.0);
        c.range(&k("calf"), self.calf, 0.03, 2.0);
        c.range(&k("thigh_ratio"), self.thigh_ratio, 0.3, 3.0);
        c.within(&k("foot_radius"), self.foot_radius, 0.005, 0.2);
        for (i, &m) in self.masses.iter().enumerate() {
            c.within(&format!("{key}.masses[{i}]"), m, 0.01, 200.0);
        }
        c.range(&k("mass_factor"), self.mass_factor, 0.1, 5.0);
        c.within(&k("kp"), self.kp, 0.1, 2000.0);
        c.within(&k("kd"), self.kd, 0.0, 200.0);
        c.range(&k("gain_factor"), self.gain_factor, 0.1, 5.0);
        for (i, &t) in self.torque.iter().enumerate() {
            c.within(&format!("{key}.torque[{i}]"), t, 0.1, 2000.0);
        }
        for (i, &v) in self.velocity.iter().enumerate() {
            c.within(&format!("{key}.velocity[{i}]"), v, 0.1, 200.0);
        }
        c.range(&k("stance_depth"), self.stance_depth, 0.3, 0.98);
        c.range(&k("hip_abduction"), self.hip_abduction, 0.0, 0.5);
        for (i, &f) in self.base_com.iter().enumerate() {
            c.within(&format!("{key}.base_com[{i}]"), f, 0.0, 0.5);
        }
        c.range(
            &k("base_inertia_factor"),
            self.base_inertia_factor,
            0.1,
            5.0,
        );
        c.range(&k("thigh_com"), self.thigh_com, 0.0, 1.0);
        c.within(&k("thigh_com_lateral"), self.thigh_com_lateral, 0.0, 0.5);
        c.range(&k("calf_com"), self.calf_com, 0.0, 1.0);
        c.within(&k("action_scale"), self.action_scale, 0.01, 2.0);
    }
}

/// The hard terrains of §IV-A5 (Fig. 5).
#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum TerrainKind {
    /// Level ground (the obstacle field with no obstacles).
    Flat,
    /// The obstacle field on level ground, as for the wheeled robots.
    Obstacles,
    /// A pit of stairs: from the central platform a body climbs out.
    StairsUp,
    /// A pyramid of stairs: from the central platform a body walks down.
    StairsDown,
    /// A random grid of blocks.
    Blocks,
    /// Rough ground with large elevation changes.
    Rough,
    /// The obstacle field on rough ground.
    RoughObstacles,
}

impl TerrainKind {
    /// Its name in the configuration files.
    pub fn name(self) -> &'static str {
        match self {
            TerrainKind::Flat => "flat",
            TerrainKind::Obstacles => "obstacles",
            TerrainKind::StairsUp => "stairs_up",
            TerrainKind::StairsDown => "stairs_down",
            TerrainKind::Blocks => "blocks",
            TerrainKind::Rough => "rough",
            TerrainKind::RoughObstacles => "rough_obstacles",
        }
    }

    /// Whether it is level ground or an obstacle field, the layouts of the paper's obstacle
    /// experts; the others are the hard terrains of its terrain experts (§V-A1).
    pub fn is_obstacle_field(self) -> bool {
        matches!(
            self,
            TerrainKind::Flat | TerrainKind::Obstacles | TerrainKind::RoughObstacles
        )
    }
}

#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct HardTerrainConfig {
    pub kinds: Vec<TerrainKind>,
    pub platform: f32,
    pub stair_width: f32,
    pub stair_height: [f32; 2],
    pub block_size: f32,
    pub block_height: [f32; 2],
    pub rough_noise: [f32; 2],
    pub rough_elevation: [f32; 2],
    pub rough_wavelength: f32,
    /// Whether physics builds stairs and blocks as the raster's flat-topped columns, every
    /// riser and block edge a vertical wall, instead of the heightfield whose steps ramp over
    /// one cell; false in files written before the key.
    #[serde(default)]
    pub vertical_edges: bool,
}

#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct QuadSensorConfig {
    pub lin_vel_noise: f32,
    pub gravity_noise: f32,
    pub joint_pos_noise: f32,
    pub joint_vel_noise: f32,
    pub height_scan_noise: f32,
    pub gait_frequency: [f32; 2],
    pub height_scan: HeightScanConfig,
}

#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct QuadDomainRand {
    pub friction: [f32; 2],
    pub added_mass: [f32; 2],
    pub push_interval_s: [f32; 2],
    pub push_velocity: f32,
    pub action_delay_steps: [usize; 2],
    pub gain_factor: [f32; 2],
}

impl QuadDomainRand {
    /// The robot as built: nominal friction, mass, gains, no motor delay and no pushes. What
    /// evaluation of a named or described robot uses; the ranges are for training.
    pub fn nominal(&mut self) {
        self.friction = [1.0, 1.0];
        self.added_mass = [0.0, 0.0];
        self.gain_factor = [1.0, 1.0];
        self.action_delay_steps = [0, 0];
        self.push_velocity = 0.0;
    }
}

impl QuadrupedConfig {
    /// The shipped `configs/quadruped.toml`, compiled in so tests and benches share its values.
    pub fn shipped() -> Self {
        super::parse(
            include_str!("../../configs/quadruped.toml"),
            std::path::Path::new("configs/quadruped.toml"),
        )
        .expect("the shipped configs/quadruped.toml is valid")
    }

    /// The ranges of the configured size class.
    pub fn ranges(&self) -> &QuadrupedRanges {
        match self.bodies.class {
            SizeClass::Small => &self.small,
            SizeClass::Large => &self.large,
        }
    }

    /// Control steps in one episode.
    pub fn episode_steps(&self) -> usize {
        (self.env.episode_s / self.env.control_dt).round() as usize
    }
}

impl Validate for QuadrupedConfig {
    fn validate(&self, c: &mut Check) {
        let e = &self.env;
        c.within("env.num_envs", e.num_envs, 1, 65536);
        c.within("env.episode_s", e.episode_s, 1.0, 600.0);
        c.within("env.control_dt", e.control_dt, 0.005, 0.1);
        c.within("env.physics_substeps", e.physics_substeps, 1, 16);
        c.within("env.solver_iterations", e.solver_iterations, 1, 16);
        c.within(
            "env.internal_pgs_iterations",
            e.internal_pgs_iterations,
            1,
            16,
        );
        c.holds(
            "bodies.layouts",
            !self.bodies.layouts.is_empty(),
            "name at least one of \"fe\", \"febk\"",
        );
        self.small.check("small", c);
        self.large.check("large", c);
        // Obstacles must rise over the hard terrain's obstacle threshold (`terrain/hard.rs`).
        self.terrain.check(c, 0.05);
        let h = &self.hard_terrain;
        c.holds(
            "hard_terrain.kinds",
            !h.kinds.is_empty(),
            "name at least one terrain kind",
        );
        c.within("hard_terrain.platform", h.platform, 0.3, 5.0);
        c.holds(
            "hard_terrain.platform",
            2.0 * h.platform < self.terrain.subfield_size,
            "the start platform must fit inside the subfield",
        );
        c.within("hard_terrain.stair_width", h.stair_width, 0.1, 2.0);
        c.range("hard_terrain.stair_height", h.stair_height, 0.0, 0.5);
        c.within("hard_terrain.block_size", h.block_size, 0.1, 5.0);
        c.range("hard_terrain.block_height", h.block_height, 0.0, 1.0);
        c.range("hard_terrain.rough_noise", h.rough_noise, 0.0, 0.5);
        c.range("hard_terrain.rough_elevation", h.rough_elevation, 0.0, 5.0);
        c.within(
            "hard_terrain.rough_wavelength",
            h.rough_wavelength,
            0.5,
            50.0,
        );
        let s = &self.sensors;
        c.within("sensors.lin_vel_noise", s.lin_vel_noise, 0.0, 1.0);
        c.within("sensors.gravity_noise", s.gravity_noise, 0.0, 1.0);
        c.within("sensors.joint_pos_noise", s.joint_pos_noise, 0.0, 1.0);
        c.within("sensors.joint_vel_noise", s.joint_vel_noise, 0.0, 10.0);
        c.within("sensors.height_scan_noise", s.height_scan_noise, 0.0, 1.0);
        c.range("sensors.gait_frequency", s.gait_frequency, 0.1, 10.0);
        s.height_scan.check(c);
        let d = &self.domain_rand;
        c.range("domain_rand.friction", d.friction, 0.05, 3.0);
        c.range("domain_rand.added_mass", d.added_mass, -0.5, 2.0);
        c.range("domain_rand.push_interval_s", d.push_interval_s, 0.1, 600.0);
        c.within("domain_rand.push_velocity", d.push_velocity, 0.0, 5.0);
        c.range(
            "domain_rand.action_delay_steps",
            d.action_delay_steps,
            0,
            10,
        );
        c.range("domain_rand.gain_factor", d.gain_factor, 0.1, 5.0);
    }
}
