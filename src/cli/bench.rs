//! `xnav bench sim --envs N --steps K [--camera] [--json]`

use super::{wheel_config, ConfigArg};
use xnav::env::RaySource;

#[derive(clap::Subcommand)]
pub enum Bench {
    /// Control steps per second of N parallel envs: each a 0.02 s control step of
    /// `physics_substeps` physics substeps, with the height scan and 128 unified rays.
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

#[derive(clap::Args)]
pub struct SimArgs {
    #[command(flatten)]
    config: ConfigArg,
    /// Number of parallel envs (overrides env.num_envs).
    #[arg(long, default_value_t = 1024, value_parser = clap::value_parser!(u32).range(1..=65536))]
    envs: u32,
    /// Control steps to time.
    #[arg(long, default_value_t = 200, value_parser = clap::value_parser!(u32).range(1..))]
    steps: u32,
    /// Take the rays from the depth camera (raycast in rapier) instead of the fast raster rays.
    #[arg(long)]
    camera: bool,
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
    let mut cfg = wheel_config(args.config.config.as_deref())?;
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
    let mut cfg = wheel_config(args.config.config.as_deref())?;
    cfg.env.num_envs = args.envs as usize;
    let rays = if args.camera {
        RaySource::Camera
    } else {
        RaySource::Fast
    };
    let r = xnav::bench::sim(&cfg, args.steps as usize, rays);
    if args.json {
        println!("{}", serde_json::to_string(&r)?);
    } else {
        println!(
            "{} envs × {} steps ({} rays, {} threads): {:.0} env-steps/s, peak memory {:.0} MiB",
            r.envs,
            r.steps,
            r.rays,
            r.threads,
            r.env_steps_per_s,
            r.peak_rss_mib.unwrap_or(f64::NAN)
        );
    }
    Ok(())
}
