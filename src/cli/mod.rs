//! Parses the command line and hands each subcommand to its one function. A user's mistake
//! (a typed `xnav::Error`) prints one line and exits with status 2; clap's own usage errors
//! exit with 2 as well.

mod bench;
mod curve;
mod distill;
mod eval;
mod export;
mod preview;
mod robots;
mod run;
mod sim_robot;
mod track;
mod train;

use clap::{Parser, Subcommand};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// xnav: one navigation policy for many robot bodies (X-Nav, RA-L 2025), on a CPU.
#[derive(Parser)]
#[command(version, about, long_about = None)]
struct Cli {
    /// Worker threads for the parallel environments (default: all cores).
    #[arg(long, global = true)]
    threads: Option<usize>,
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Draw the world from above: subfields of several levels, bodies, rays and height scan;
    /// with --quadruped the hard terrains and quadrupeds from the side; with --robot NAME
    /// --side one quadruped's kinematic chain.
    Preview(preview::Args),
    /// Train a PPO expert with privileged observations (height scan, body parameters).
    TrainExpert(train::Args),
    /// Distil the experts into Nav-ACT by multi-expert DAgger; the student sees only depth rays,
    /// the goal, the reference speed, its size and its proprioception.
    Distill(distill::Args),
    /// Evaluate a policy on robots with the paper's protocol: SR and SPL, table, JSON, plot.
    Eval(eval::Args),
    /// Write a policy's network as ONNX (opset 17, the normaliser inside) with a JSON contract:
    /// the observation layout with offsets and units, the action layout and what to do with it.
    Export(export::Args),
    /// Serve a policy to a real robot at 50 Hz over TCP (docs/protocol.md): depth images and
    /// odometry in, (v, ω) out, with a stop when frames stop coming.
    Run(run::Args),
    /// Play a robot for a running `xnav run` with the simulator: the evaluation's trials over
    /// the protocol, SR and SPL as `xnav eval` prints them.
    SimRobot(sim_robot::Args),
    /// List the named robots: type, mass, footprint, limits and cameras.
    Robots,
    /// Measure how closely a quadruped locomotion policy follows forward velocity commands on
    /// flat ground, rough ground, stairs and blocks: speed error, the base's height, falls by
    /// cause and each foot's swing height per named robot.
    Track(track::Args),
    /// Redraw a run's learning curve from its metrics.csv.
    Curve(curve::Args),
    /// Measure throughput: env-steps per second of the simulator (wheeled or quadruped),
    /// samples per second of PPO.
    #[command(subcommand)]
    Bench(bench::Bench),
}

pub fn main() -> ExitCode {
    let cli = Cli::parse();
    if let Some(n) = cli.threads {
        if let Err(e) = rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build_global()
        {
            eprintln!("error: --threads {n}: {e}");
            return ExitCode::from(2);
        }
    }
    let result = match cli.command {
        Command::Preview(args) => preview::run(args),
        Command::Bench(b) => bench::run(b),
        Command::Robots => robots::run(),
        Command::Curve(args) => curve::run(args),
        Command::Track(args) => track::run(args),
        Command::Eval(args) => eval::run(args),
        Command::Export(args) => export::run(args),
        Command::Run(args) => run::run(args),
        Command::SimRobot(args) => sim_robot::run(args),
        Command::TrainExpert(args) => train::run(args),
        Command::Distill(args) => distill::run(args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => match e.downcast_ref::<xnav::Error>() {
            Some(user) => {
                // Messages of other crates (a parser's, a loader's) may span lines: one line here.
                let text = user.to_string();
                let line: Vec<&str> = text
                    .lines()
                    .map(str::trim)
                    .filter(|l| !l.is_empty())
                    .collect();
                eprintln!("error: {}", line.join(" "));
                ExitCode::from(2)
            }
            None => {
                eprintln!("error: {e:#}");
                ExitCode::FAILURE
            }
        },
    }
}

/// The configuration at `path`, or the shipped one (`WheelConfig::shipped`, ...) without one.
fn config_or<T>(path: Option<&Path>, shipped: fn() -> T) -> anyhow::Result<T>
where
    T: serde::de::DeserializeOwned + xnav::config::Validate,
{
    Ok(match path {
        Some(p) => xnav::config::load(p)?,
        None => shipped(),
    })
}

/// `--config` as every subcommand takes it.
#[derive(clap::Args)]
struct ConfigArg {
    /// Configuration file (default: the shipped configs/wheel.toml).
    #[arg(long, value_name = "TOML")]
    config: Option<PathBuf>,
}
