//! `xnav sim-robot --robot NAME --connect ADDR --trials N`: the simulator plays the robot for a
//! running `xnav run`: each trial of the evaluation protocol is one robot with its own
//! connection, which sends its rendered depth image and odometry every step and applies the
//! reply. It prints SR and SPL as `xnav eval` does, on the same trials.

use super::eval::{print_summaries, wheeled_robot};
use super::{config_or, ConfigArg};
use std::net::SocketAddr;
use std::path::PathBuf;
use xnav::config::WheelConfig;
use xnav::env::RaySource;
use xnav::eval::{evaluate, CameraChoice, Protocol, RobotChoice};
use xnav::runtime::RemotePolicy;
use xnav::Error;

#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    config: ConfigArg,
    /// Robots, comma-separated: jackal, dingo, create3, turtlebot2, random-wheeled (the
    /// runtime must serve the same robot).
    #[arg(
        long,
        value_delimiter = ',',
        default_value = "jackal",
        conflicts_with = "urdf"
    )]
    robot: Vec<String>,
    /// A differential-drive robot described by this URDF instead.
    #[arg(long, value_name = "URDF")]
    urdf: Option<PathBuf>,
    /// The URDF robot's limits and camera mount.
    #[arg(long, value_name = "TOML", requires = "urdf")]
    robot_config: Option<PathBuf>,
    /// Where `xnav run` listens.
    #[arg(long, default_value = "127.0.0.1:7000")]
    connect: SocketAddr,
    /// Trials per robot, the first of `xnav eval`'s with the same seed.
    #[arg(long, default_value_t = 50, value_parser = clap::value_parser!(u32).range(1..=100_000))]
    trials: u32,
    /// Seed of the held-out layouts and trials.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// The robots' simulated 90° cameras, or their own.
    #[arg(long, value_enum, default_value = "sim")]
    camera: CameraChoice,
    /// Control steps per second at most (real time is 50); 0: as fast as the replies come.
    #[arg(long, default_value_t = 50.0)]
    rate: f32,
    /// Write every figure and the settings as JSON.
    #[arg(long, value_name = "FILE")]
    json: Option<PathBuf>,
}

pub fn run(args: Args) -> anyhow::Result<()> {
    let cfg = config_or(args.config.config.as_deref(), WheelConfig::shipped)?;
    if !(args.rate.is_finite() && (0.0..=10_000.0).contains(&args.rate)) {
        return Err(Error::Flag {
            flag: "--rate".into(),
            message: format!("{} is not a rate in 0..=10000 steps/s", args.rate),
        }
        .into());
    }
    let robots: Vec<(String, RobotChoice)> = match &args.urdf {
        Some(path) => {
            let r = xnav::embodiment::from_urdf(path, args.robot_config.as_deref())?;
            vec![(r.name.clone(), RobotChoice::Named(r))]
        }
        None => args
            .robot
            .iter()
            .map(|name| {
                super::run::refuse_legs(name)?;
                wheeled_robot(name)
            })
            .collect::<anyhow::Result<_>>()?,
    };
    let protocol = Protocol::new(args.trials as usize, args.seed, args.camera);
    let rate = (args.rate > 0.0).then_some(args.rate);
    let mut remote = RemotePolicy::connect(args.connect, rate)?;
    let summaries = evaluate(
        &cfg,
        &protocol,
        &robots,
        &mut remote,
        RaySource::RenderedCamera,
        None,
    )?;
    if let Some(why) = &remote.failure {
        return Err(Error::Flag {
            flag: "--connect".into(),
            message: format!("the runtime at {} failed the loop: {why}", args.connect),
        }
        .into());
    }
    print_summaries(&summaries);
    println!(
        "the runtime's latency as it reported it: {}",
        remote.latency.summary()
    );
    if let Some(path) = &args.json {
        let doc = serde_json::json!({
            "settings": {"protocol": protocol, "rays": "rendered-camera", "connect": args.connect.to_string(), "rate": args.rate},
            "results": summaries,
            "latency_ms": {"p50": remote.latency.quantile(0.5), "p99": remote.latency.quantile(0.99), "max": remote.latency.quantile(1.0), "misses": remote.latency.misses(), "frames": remote.latency.samples.len()},
        });
        std::fs::write(path, serde_json::to_string_pretty(&doc)?).map_err(|e| Error::Output {
            file: path.clone(),
            message: format!("cannot write the JSON: {e}"),
        })?;
    }
    Ok(())
}
