//! `xnav track --robot go2,a1,anymal_b --ground flat,rough,stairs_up,stairs_down,blocks --episodes 200
//! [--policy CKPT]`

use std::path::PathBuf;
use std::sync::Arc;
use xnav::config::TerrainKind;
use xnav::embodiment::named_quadruped;
use xnav::eval::{size_class, track, Tracking, TrackingSpec};
use xnav::policy::LocoPolicy;
use xnav::task::Fall;

/// The grounds `track` walks on.
#[derive(Clone, Copy, Debug, clap::ValueEnum)]
enum Ground {
    /// Level ground.
    Flat,
    /// The rough heightfield, its easier half of levels.
    Rough,
    /// Out of a pit of stairs, its easier half of levels (risers of 5–12 cm).
    #[value(name = "stairs_up")]
    StairsUp,
    /// Down a pyramid of stairs, its easier half of levels.
    #[value(name = "stairs_down")]
    StairsDown,
    /// A random grid of blocks, its easier half of levels (up to 3–11 cm high).
    Blocks,
}

#[derive(clap::Args)]
pub struct Args {
    /// Named quadrupeds, comma-separated.
    #[arg(long, value_delimiter = ',', default_value = "go2,a1,anymal_b")]
    robot: Vec<String>,
    /// Grounds, comma-separated.
    #[arg(long, value_enum, value_delimiter = ',', default_value = "flat,rough")]
    ground: Vec<Ground>,
    /// Episodes per robot and ground, run in parallel.
    #[arg(long, default_value_t = 200, value_parser = clap::value_parser!(u32).range(1..=65536))]
    episodes: u32,
    /// The range of forward commands, m/s: MIN,MAX.
    #[arg(long, value_delimiter = ',', default_values_t = [0.3, 1.0])]
    speed: Vec<f32>,
    /// Seconds to reach the command, then seconds measured.
    #[arg(long, default_value_t = 1.0)]
    settle: f32,
    #[arg(long, default_value_t = 5.0)]
    measure: f32,
    /// A locomotion checkpoint (default: the shipped policy of each robot's size class).
    #[arg(long, value_name = "CKPT")]
    policy: Option<PathBuf>,
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Also write the rows as JSON.
    #[arg(long, value_name = "FILE")]
    json: Option<PathBuf>,
}

pub fn run(args: Args) -> anyhow::Result<()> {
    let [lo, hi] = match args.speed[..] {
        [lo, hi] if lo > 0.0 && lo <= hi && hi <= 5.0 => [lo, hi],
        _ => {
            return Err(xnav::Error::Flag {
                flag: format!(
                    "--speed {}",
                    args.speed
                        .iter()
                        .map(f32::to_string)
                        .collect::<Vec<_>>()
                        .join(",")
                ),
                message: "expected MIN,MAX with 0 < MIN <= MAX <= 5 m/s".into(),
            }
            .into())
        }
    };
    for (key, v) in [("--settle", args.settle), ("--measure", args.measure)] {
        if !(0.0..=60.0).contains(&v) || (key == "--measure" && v < 0.1) {
            return Err(xnav::Error::Flag {
                flag: format!("{key} {v}"),
                message: "expected 0..=60 s (--measure at least 0.1)".into(),
            }
            .into());
        }
    }
    let mut rows: Vec<Tracking> = Vec::new();
    println!(
        "{:<10} {:<11} {:>8} {:>12} {:>14} {:>11} {:>11} {:>12} {:>6} {:>9} {}",
        "robot",
        "ground",
        "episodes",
        "speed m/s",
        "speed error %",
        "speed/cmd",
        "|err| m/s",
        "height/stand",
        "falls",
        "fall rate",
        Fall::ALL.map(Fall::name).join(" ") + "  swing peak cm FL FR RL RR"
    );
    for name in &args.robot {
        let robot = named_quadruped(name)?;
        let class = size_class(&robot.body);
        let mut policy = match &args.policy {
            Some(p) => LocoPolicy::load(p)?,
            None => LocoPolicy::shipped(class)?,
        };
        let body = Arc::new(robot.body);
        for &g in &args.ground {
            let spec = TrackingSpec {
                ground: match g {
                    Ground::Flat => TerrainKind::Flat,
                    Ground::Rough => TerrainKind::Rough,
                    Ground::StairsUp => TerrainKind::StairsUp,
                    Ground::StairsDown => TerrainKind::StairsDown,
                    Ground::Blocks => TerrainKind::Blocks,
                },
                episodes: args.episodes as usize,
                speeds: [lo, hi],
                settle_s: args.settle,
                measure_s: args.measure,
                seed: args.seed,
            };
            let t = track(&mut policy, name, body.clone(), &spec)?;
            let causes =
                Fall::ALL.map(|c| format!("{:>w$}", t.falls_by_cause[&c], w = c.name().len()));
            println!(
                "{:<10} {:<11} {:>8} {:>12} {:>14.1} {:>11.2} {:>11.3} {:>12.2} {:>6} {:>8.1}% {}",
                t.robot,
                t.ground,
                t.episodes,
                format!("{lo:.1}–{hi:.1}"),
                100.0 * t.mean_speed_error,
                t.mean_speed_ratio,
                t.mean_abs_error,
                t.mean_height_ratio,
                t.falls,
                100.0 * t.fall_rate,
                causes.join(" ")
                    + &t.swing_peak_m
                        .map(|h| format!(" {:>4.1}", 100.0 * h))
                        .concat()
            );
            rows.push(t);
        }
    }
    if let Some(path) = &args.json {
        xnav::run::checkpoint::save_json(&rows, path)?;
        println!("wrote {}", path.display());
    }
    Ok(())
}
