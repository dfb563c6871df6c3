//! `xnav preview [--config TOML] [--out preview.png]`: the wheeled world;
//! `xnav preview --quadruped`: the hard terrains and quadrupeds from the side;
//! `xnav preview --robot go2 --side`: one quadruped's kinematic chain from the side.

use super::config_or;
use std::path::PathBuf;
use xnav::config::{QuadrupedConfig, WheelConfig};
use xnav::embodiment::named_quadruped;

#[derive(clap::Args)]
pub struct Args {
    /// Configuration file (default: the shipped configs/wheel.toml, or configs/quadruped.toml
    /// with --quadruped).
    #[arg(long, value_name = "TOML")]
    config: Option<PathBuf>,
    /// Where to write the PNG picture.
    #[arg(long, default_value = "preview.png")]
    out: PathBuf,
    /// Draw the quadrupeds' hard terrains (hardest level, heights in colour, a body with its
    /// rays and height scan on each) and Go2, A1, ANYmal B and sampled FE and FEBK bodies
    /// from the side, to scale.
    #[arg(long, conflicts_with_all = ["robot", "side"])]
    quadruped: bool,
    /// With --side: the named quadruped to draw (go2, a1, anymal_b).
    #[arg(long, requires = "side")]
    robot: Option<String>,
    /// Draw one quadruped from its left side in the default pose, 1.4 m across: base box,
    /// front camera (black square), each leg's hip, thigh, knee and foot (front legs red, hind blue, far legs pale), the
    /// ground line and a 10 cm bar, to check its shape against the real robot.
    #[arg(long, requires = "robot")]
    side: bool,
}

pub fn run(args: Args) -> anyhow::Result<()> {
    if let Some(name) = &args.robot {
        let robot = named_quadruped(name)?;
        xnav::preview::draw_side(&robot.body, &robot.name, &args.out, 600)?;
    } else if args.quadruped {
        let cfg = config_or(args.config.as_deref(), QuadrupedConfig::shipped)?;
        xnav::preview::draw_quadrupeds(&cfg, &args.out)?;
    } else {
        let cfg = config_or(args.config.as_deref(), WheelConfig::shipped)?;
        xnav::preview::draw(&cfg, &args.out)?;
    }
    println!("wrote {}", args.out.display());
    Ok(())
}
