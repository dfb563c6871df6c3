//! The evaluation protocol (paper §VI-A): held-out layouts drawn evenly over the curriculum's
//! levels from seeds disjoint from training, random starts and goals with a path for the robot,
//! reference speeds from the configured range, at most 1500 control steps of 0.02 s.

use super::geodesic::FreeMap;
use crate::config::WheelConfig;
use crate::embodiment::{uniform, NamedRobot, WheeledBody};
use crate::env::Trial;
use crate::sensors::{CameraMount, CameraSpec};
use crate::task::Episode;
use crate::terrain::TerrainGrid;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::Serialize;

/// Layouts of the protocol.
pub const LAYOUTS: usize = 100;
/// Control steps a trial may last.
pub const MAX_STEPS: u32 = 1500;

/// Which camera a named robot carries in simulation.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, clap::ValueEnum)]
#[serde(rename_all = "lowercase")]
pub enum CameraChoice {
    /// The simulated camera of configs/wheel.toml (90° field of view), at the robot's mount.
    Sim,
    /// The robot's own camera (its field of view, resolution, pitch and range), where it has one.
    Native,
}

/// The robot a set of trials runs.
#[derive(Clone, Debug)]
pub enum RobotChoice {
    Named(NamedRobot),
    /// A fresh body of the training distribution per trial, from held-out seeds.
    RandomWheeled,
}

/// The settings a report records.
#[derive(Clone, Debug, Serialize)]
pub struct Protocol {
    pub trials: usize,
    pub layouts: usize,
    pub max_steps: u32,
    pub seed: u64,
    pub camera: CameraChoice,
}

impl Protocol {
    /// The paper's protocol (`LAYOUTS` held-out layouts, trials of at most `MAX_STEPS`) with
    /// `trials` trials from `seed`, the robots carrying `camera`.
    pub fn new(trials: usize, seed: u64, camera: CameraChoice) -> Self {
        Protocol {
            trials,
            layouts: LAYOUTS,
            max_steps: MAX_STEPS,
            seed,
            camera,
        }
    }

    /// The simulation configuration trials run under: episodes of `max_steps`, nominal
    /// dynamics (friction 1, no added mass, no delay, no action noise); sensor noise stays as
    /// configured.
    pub fn sim_config(&self, cfg: &WheelConfig) -> WheelConfig {
        let mut c = cfg.clone();
        c.env.episode_s = self.max_steps as f32 * c.env.control_dt;
        c.env.seed = crate::terrain::layout_seed(self.seed, usize::MAX, true);
        c.domain_rand.friction = [1.0, 1.0];
        c.domain_rand.added_mass = [0.0, 0.0];
        c.domain_rand.action_delay_steps = [0, 0];
        c.domain_rand.action_noise = 0.0;
        c
    }

    /// The held-out layouts.
    pub fn layouts(&self, cfg: &WheelConfig) -> TerrainGrid {
        TerrainGrid::held_out(
            &cfg.terrain,
            self.layouts,
            self.seed,
            cfg.sensors.ground_threshold,
        )
    }

    /// The trials for `robot`: trial `t` on layout `t mod layouts`, its draws from stream `t` of
    /// the held-out seed, so every robot meets the same layouts in the same order. A start and
    /// goal are redrawn until the goal has a path for this robot's radius; trials without one
    /// after 64 draws are left out and counted (the second value).
    pub fn trials(
        &self,
        cfg: &WheelConfig,
        grid: &TerrainGrid,
        robot: &RobotChoice,
    ) -> (Vec<Trial>, usize) {
        let mut trials = Vec::with_capacity(self.trials);
        let mut infeasible = 0;
        for t in 0..self.trials {
            let mut rng =
                ChaCha8Rng::seed_from_u64(crate::terrain::layout_seed(self.seed, 0, true));
            rng.set_stream(t as u64);
            let (body, camera) = match robot {
                RobotChoice::Named(r) => (r.body.clone(), self.camera_of(cfg, r)),
                RobotChoice::RandomWheeled => {
                    let b = WheeledBody::sample(&cfg.embodiment, &mut rng);
                    let c = CameraSpec::from_config(&cfg.sensors.camera, b.length, b.height);
                    (b, c)
                }
            };
            let layout = t % self.layouts;
            let field = &grid.subfields[layout];
            let free = FreeMap::new(&field.raster, body.radius());
            let drawn = (0..64).find_map(|_| {
                let start = field.sample_start(body.radius(), &mut rng);
                let goal = field.sample_goal(start, cfg.task.goal_distance, &mut rng);
                free.shortest_path(start, goal).map(|_| (start, goal))
            });
            let Some((start, goal)) = drawn else {
                infeasible += 1;
                continue;
            };
            let yaw = rng.random_range(-std::f32::consts::PI..std::f32::consts::PI);
            let v_ref = uniform(&mut rng, cfg.task.ref_speed).min(body.max_lin_vel);
            trials.push(Trial {
                subfield: layout,
                body,
                camera,
                episode: Episode {
                    start,
                    goal,
                    v_ref,
                    step: 0,
                },
                yaw,
                stream: t as u64,
            });
        }
        (trials, infeasible)
    }

    fn camera_of(&self, cfg: &WheelConfig, robot: &NamedRobot) -> CameraSpec {
        let m = &robot.config.camera;
        let mount = |pitch_deg: f32| CameraMount {
            x: m.x,
            y: m.y,
            z: m.z,
            pitch: pitch_deg.to_radians(),
        };
        match (&robot.config.native_camera, self.camera) {
            (Some(n), CameraChoice::Native) => CameraSpec {
                width: n.width,
                height: n.height,
                hfov: n.hfov_deg.to_radians(),
                range: [n.min_range, n.max_range],
                mount: mount(n.pitch_deg),
            },
            // The simulated camera's intrinsics, at the robot's own mount.
            _ => CameraSpec {
                mount: mount(m.pitch_deg),
                ..CameraSpec::from_config(&cfg.sensors.camera, 0.0, 0.0)
            },
        }
    }
}
