//! `xnav bench sim [--robot wheeled|quadruped] [--terrain flat|rough] --envs N --steps K
//! [--camera] [--json]`, `xnav bench learner`

use super::{config_or, ConfigArg};
use xnav::config::{QuadrupedConfig, TerrainKind, WheelConfig};
use xnav::env::RaySource;

#[derive(clap::Subcommand)]
pub enum Bench {
    /// Control steps per second of N parallel envs: each a 0.02 s control step of
    /// `physics_substeps` physics substeps, with the height scan and 128 unified rays.
    /// Wheeled bodies drive to their goals on the obstacle curriculum; quadrupeds trot in
    /// place from their gait clocks under PD on flat or rough ground.
    Sim(SimArgs),
    /// Samples per second of one PPO epoch (forward, backward, Adam) at the configured
    /// network sizes and rollout size, first untimed, then `--epochs` timed.
    Learner(LearnerArgs),
}

#[derive(clap::Args)]
pub struct LearnerArgs {
    #[command(flatten)]
    config: ConfigArg,
    /// The networks' activation (default: policy.activation).
    #[arg(long, value_enum)]
    activation: Option<xnav::config::ActivationKind>,
    /// Timed epochs.
    #[arg(long, default_value_t = 3, value_parser = clap::value_parser!(u32).range(1..=100))]
    epochs: u32,
    /// Print one JSON object instead of a sentence.
    #[arg(long)]
    json: bool,
}

/// The bodies `bench sim` steps.
#[derive(Clone, Copy, clap::ValueEnum)]
pub enum SimRobot {
    /// Random wheeled bodies (configs/wheel.toml).
    Wheeled,
    /// Random 12-DOF quadrupeds of the configured size class (configs/quadruped.toml).
    Quadruped,
}

/// The ground quadrupeds stand on in `bench sim`.
#[derive(Clone, Copy, clap::ValueEnum)]
pub enum SimTerrain {
    /// Level ground (a half-space).
    Flat,
    /// The rough heightfield with large elevation changes, one subfield per level.
    Rough,
}

#[derive(clap::Args)]
pub struct SimArgs {
    /// Configuration file (default: the shipped configs/wheel.toml, or configs/quadruped.toml
    /// with --robot quadruped).
    #[arg(long, value_name = "TOML")]
    config: Option<std::path::PathBuf>,
    /// Which bodies to step.
    #[arg(long, value_enum, default_value = "wheeled")]
    robot: SimRobot,
    /// The quadrupeds' ground (quadrupeds only).
    #[arg(long, value_enum)]
    terrain: Option<SimTerrain>,
    /// The quadrupeds' size class (default: bodies.class of the configuration).
    #[arg(long, value_enum)]
    class: Option<xnav::config::SizeClass>,
    /// Number of parallel envs (overrides env.num_envs).
    #[arg(long, default_value_t = 1024, value_parser = clap::value_parser!(u32).range(1..=65536))]
    envs: u32,
    /// Control steps to time.
    #[arg(long, default_value_t = 200, value_parser = clap::value_parser!(u32).range(1..))]
    steps: u32,
    /// Take the rays from the depth camera (computed on the rasters as §IV-B1 converts its
    /// image) instead of the fast raster rays.
    #[arg(long)]
    camera: bool,
    /// With --camera: render the camera in rapier (the reference) instead.
    #[arg(long, requires = "camera")]
    rendered: bool,
    /// Print one JSON object instead of a sentence.
    #[arg(long)]
    json: bool,
}

pub fn run(bench: Bench) -> anyhow::Result<()> {
    match bench {
        Bench::Sim(args) => sim(args),
        Bench::Learner(args) => learner(args),
    }
}

fn learner(args: LearnerArgs) -> anyhow::Result<()> {
    let mut cfg = config_or(args.config.config.as_deref(), WheelConfig::shipped)?;
    if let Some(a) = args.activation {
        cfg.policy.activation = a;
    }
    let r = xnav::bench::learner(&cfg, args.epochs as usize);
    if args.json {
        println!("{}", serde_json::to_string(&r)?);
    } else {
        println!(
            "PPO epoch of {} samples in {} minibatches, obs {}, actor {:?}, critic {:?}, {:?}, {} threads: {:.0} samples/s (epochs {:?} s)",
            r.samples,
            r.minibatches,
            r.observation,
            r.actor_hidden,
            r.critic_hidden,
            r.activation,
            r.threads,
            r.samples_per_s,
            r.epoch_s
        );
    }
    Ok(())
}

fn sim(args: SimArgs) -> anyhow::Result<()> {
    let r = match args.robot {
        SimRobot::Wheeled => {
            if args.terrain.is_some() || args.class.is_some() {
                anyhow::bail!(xnav::Error::config(
                    "--terrain",
                    "--terrain and --class apply to --robot quadruped only"
                ));
            }
            let mut cfg = config_or(args.config.as_deref(), WheelConfig::shipped)?;
            cfg.env.num_envs = args.envs as usize;
            let rays = match (args.camera, args.rendered) {
                (true, true) => RaySource::RenderedCamera,
                (true, false) => RaySource::Camera,
                _ => RaySource::Fast,
            };
            xnav::bench::sim(&cfg, args.steps as usize, rays)
        }
        SimRobot::Quadruped => {
            if args.camera {
                anyhow::bail!(xnav::Error::config(
                    "--camera",
                    "quadrupeds read the fast rays; --camera applies to --robot wheeled only"
                ));
            }
            let mut cfg = config_or(args.config.as_deref(), QuadrupedConfig::shipped)?;
            cfg.env.num_envs = args.envs as usize;
            if let Some(c) = args.class {
                cfg.bodies.class = c;
            }
            let kind = match args.terrain.unwrap_or(SimTerrain::Flat) {
                SimTerrain::Flat => TerrainKind::Flat,
                SimTerrain::Rough => TerrainKind::Rough,
            };
            xnav::bench::quadruped_sim(&cfg, kind, args.steps as usize)?
        }
    };
    if args.json {
        println!("{}", serde_json::to_string(&r)?);
    } else {
        println!(
            "{} on {}: {} envs × {} steps ({} rays, {} threads): {:.0} env-steps/s{}, peak memory {:.0} MiB",
            r.robot,
            r.terrain,
            r.envs,
            r.steps,
            r.rays,
            r.threads,
            r.env_steps_per_s,
            match (r.falls, r.blowups) {
                (Some(f), Some(b)) => format!(", {f} falls, {b} blow-ups"),
                _ => String::new(),
            },
            r.peak_rss_mib.unwrap_or(f64::NAN)
        );
    }
    Ok(())
}
