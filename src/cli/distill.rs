//! `xnav distill --config configs/distill.toml [--out runs/NAME] [--iterations N]
//! [--num-envs N] [--seed S] [--mode dagger|offline-bc] [--resume CKPT|latest]`

use super::config_or;
use std::path::{Path, PathBuf};
use xnav::config::DistillConfig;
use xnav::distill::{distill, DistillOptions, Mode};

#[derive(clap::Args)]
pub struct Args {
    /// Distillation configuration (default: the shipped configs/distill.toml).
    #[arg(long, value_name = "TOML")]
    config: Option<PathBuf>,
    /// Run folder: metrics.csv, checkpoints/, learning_curve.png, provenance.json.
    #[arg(long, value_name = "DIR", default_value = "runs/distill")]
    out: PathBuf,
    /// DAgger iterations in all (default: train.iterations); a resumed run counts those before
    /// it. The learning rate falls over train.iterations and stays at its end value after them.
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..))]
    iterations: Option<u32>,
    /// Envs the student drives (default: dagger.num_envs).
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=65536))]
    num_envs: Option<u32>,
    /// Seed of the initialisation, the minibatches and the β draws (default: the config's).
    #[arg(long)]
    seed: Option<u64>,
    /// `dagger`: the student drives and the experts label; `offline-bc`: the experts drive.
    #[arg(long, value_enum, default_value = "dagger")]
    mode: Mode,
    /// Continue from a checkpoint (`checkpoints/iter_N.safetensors`), or with `latest` from the
    /// newest complete checkpoint in the run folder (`--out`), passing over one that a kill tore.
    #[arg(long, value_name = "CKPT|latest")]
    resume: Option<PathBuf>,
}

pub fn run(args: Args) -> anyhow::Result<()> {
    let mut cfg = config_or(args.config.as_deref(), DistillConfig::shipped)?;
    if let Some(n) = args.num_envs {
        cfg.dagger.num_envs = n as usize;
    }
    if let Some(s) = args.seed {
        cfg.train.seed = s;
    }
    let opts = DistillOptions {
        out: args.out.clone(),
        iterations: args.iterations.map_or(cfg.train.iterations, |n| n as usize),
        resume: args.resume,
        mode: args.mode,
        progress: true,
    };
    let s = distill(&cfg, &opts)?;
    println!(
        "{} after {} iterations ({} env steps) in {:.0} s: loss {:.4}, action error {:.3}, success {:.1}%; checkpoint {}",
        if s.interrupted { "stopped" } else { "done" },
        s.last.iteration,
        s.last.env_steps,
        s.wall_s,
        s.last.loss,
        s.last.action_error,
        100.0 * s.last.success,
        s.checkpoint.display()
    );
    println!(
        "wrote {}",
        Path::new(&args.out).join("learning_curve.png").display()
    );
    Ok(())
}
