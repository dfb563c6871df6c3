//! `xnav bench sim --envs N --steps K [--camera] [--json]`

use super::{wheel_config, ConfigArg};
use xnav::env::RaySource;

#[derive(clap::Subcommand)]
pub enum Bench {
    /// Control steps per second of N parallel envs: each a 0.02 s control step of
    /// `physics_substeps` physics substeps, with the height scan and 128 unified rays.
    Sim(SimArgs),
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
    let Bench::Sim(args) = bench;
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
