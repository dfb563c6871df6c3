//! `xnav run --robot NAME --policy xnav --listen ADDR`: the policy on a real robot, served at
//! 50 Hz over the protocol of `docs/protocol.md` (`runtime`).

use super::{config_or, ConfigArg};
use std::net::SocketAddr;
use std::path::PathBuf;
use std::time::Duration;
use xnav::config::WheelConfig;
use xnav::embodiment::{from_urdf, named, quadruped_names, NamedRobot};
use xnav::policy::{nav_act, Embodiment, NavActPolicy, Policy};
use xnav::runtime::{bind, serve, ServeOptions, Session, SessionConfig};
use xnav::Error;

#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    config: ConfigArg,
    /// The robot: jackal, dingo, create3, turtlebot2 (see `xnav robots`).
    #[arg(long, default_value = "jackal", conflicts_with = "urdf")]
    robot: String,
    /// A differential-drive robot described by this URDF instead of a named one.
    #[arg(long, value_name = "URDF")]
    urdf: Option<PathBuf>,
    /// The URDF robot's limits and camera mount (the schema of assets/robots/jackal.toml).
    #[arg(long, value_name = "TOML", requires = "urdf")]
    robot_config: Option<PathBuf>,
    /// `xnav` (the shipped Nav-ACT) or a Nav-ACT checkpoint (`xnav distill`); the experts read
    /// privileged observations no robot has.
    #[arg(long, default_value = "xnav")]
    policy: String,
    /// Where to listen for robots (one TCP connection per robot).
    #[arg(long, default_value = "127.0.0.1:7000")]
    listen: SocketAddr,
    /// Without a frame for this long, the robot is told to stop, ms.
    #[arg(long, default_value_t = 500, value_parser = clap::value_parser!(u64).range(1..=60_000))]
    timeout_ms: u64,
    /// A frame arriving more than this behind the robot's clock is refused as late, ms.
    #[arg(long, default_value_t = 100, value_parser = clap::value_parser!(u64).range(1..=60_000))]
    max_age_ms: u64,
    /// Exit after this many robots have connected and left, printing the latency of every
    /// frame (default: serve until killed, a line per robot as it leaves).
    #[arg(long)]
    sessions: Option<usize>,
}

/// The wheeled robot a runtime or simulated robot serves: `--robot` or `--urdf`.
pub(super) fn robot(
    name: &str,
    urdf: Option<&std::path::Path>,
    sidecar: Option<&std::path::Path>,
) -> anyhow::Result<NamedRobot> {
    if let Some(path) = urdf {
        return Ok(from_urdf(path, sidecar)?);
    }
    refuse_legs(name)?;
    Ok(named(name)?)
}

/// The one-line refusal of a quadruped `--robot`: no general policy for legs ships yet.
pub(super) fn refuse_legs(name: &str) -> anyhow::Result<()> {
    if quadruped_names().contains(&name) {
        return Err(Error::Flag {
            flag: "--robot".into(),
            message: format!("{name} is a quadruped; no general policy for legs ships yet, so the runtime serves wheeled robots (jackal, dingo, create3, turtlebot2)"),
        }
        .into());
    }
    Ok(())
}

fn policy(name: &str) -> anyhow::Result<NavActPolicy> {
    if name == nav_act::SHIPPED {
        return Ok(NavActPolicy::shipped()?);
    }
    let path = std::path::Path::new(name);
    let meta = std::fs::read_to_string(path.with_extension("json")).unwrap_or_default();
    let other = ["wheel-expert", "quad-expert", "dwa", "oracle"].contains(&name);
    if other || (path.exists() && !meta.contains(nav_act::FORMAT)) {
        return Err(Error::Flag {
            flag: "--policy".into(),
            message: format!("{name} is not a Nav-ACT checkpoint; a robot runs xnav or a checkpoint of `xnav distill` (the experts read privileged observations)"),
        }
        .into());
    }
    Ok(NavActPolicy::load(path)?)
}

pub fn run(args: Args) -> anyhow::Result<()> {
    let cfg = config_or(args.config.config.as_deref(), WheelConfig::shipped)?;
    let robot = robot(
        &args.robot,
        args.urdf.as_deref(),
        args.robot_config.as_deref(),
    )?;
    let loaded = policy(&args.policy)?;
    let name = Policy::name(&loaded);
    let (model, meta) = (loaded.model, loaded.meta);
    let listener = bind(args.listen)?;
    let c = &robot.config.camera;
    let embodiment = Embodiment {
        body: robot.body.clone(),
        ray_origin: (c.x, c.y),
        walked: false,
    };
    eprintln!(
        "xnav run: {} on {} at {} (protocol v{}), a stop after {} ms without a frame",
        name,
        robot.name,
        args.listen,
        xnav::runtime::protocol::VERSION,
        args.timeout_ms
    );
    let opts = ServeOptions {
        timeout: Duration::from_millis(args.timeout_ms),
        sessions: args.sessions,
    };
    let latency = serve(listener, &opts, || {
        let policy = NavActPolicy::new(model.clone(), meta.clone(), name.clone());
        Session::new(
            Box::new(policy),
            SessionConfig {
                robot: embodiment.clone(),
                control_dt: cfg.env.control_dt,
                ground_threshold: cfg.sensors.ground_threshold,
                max_age: args.max_age_ms as f64 * 1e-3,
            },
        )
    })?;
    println!("xnav run: {}", latency.summary());
    Ok(())
}
