//! `xnav train-expert --config configs/wheel.toml|configs/quad_loco_small.toml [--out runs/NAME]
//! [--iterations N] [--num-envs N] [--seed S] [--resume CKPT|latest | --init CKPT]`

use super::{config_or, ConfigArg};
use std::path::PathBuf;
use xnav::config::{load, task_of, LocoConfig, TaskKind, WheelConfig};
use xnav::rl::{train, RunOptions, TrainTask};

#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    config: ConfigArg,
    /// Run folder: metrics.csv, checkpoints/, learning_curve.png, config.json.
    #[arg(long, value_name = "DIR", default_value = "runs/wheel_expert")]
    out: PathBuf,
    /// PPO iterations in all (default: train.iterations); a resumed run counts those before it.
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..))]
    iterations: Option<u32>,
    /// Parallel envs (default: env.num_envs).
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=65536))]
    num_envs: Option<u32>,
    /// Seed of the envs' streams, the initialisation and the action noise (default: the config's).
    #[arg(long)]
    seed: Option<u64>,
    /// Continue from a checkpoint (`checkpoints/iter_N.safetensors`), or with `latest` from the
    /// newest complete checkpoint in the run folder (`--out`), passing over one that a kill tore.
    #[arg(long, value_name = "CKPT|latest")]
    resume: Option<PathBuf>,
    /// Start a new run (iteration 0, fresh optimiser, curriculum and normaliser) from the weights
    /// of another run's checkpoint that reads the same observation rows or fewer: a warm start,
    /// e.g. the large-class locomotion policy from the small one (its actions rescaled to the
    /// file's action scale, so that it asks for the joint targets it asked for). The file's
    /// networks may be wider (as many hidden layers, each as wide or wider): the new inputs and
    /// units start silent, and the policy acts as it did.
    #[arg(long, value_name = "CKPT", conflicts_with = "resume")]
    init: Option<PathBuf>,
}

/// Trains the expert the configuration names: wheeled navigation (no `expert` key) or
/// `expert = "locomotion"`.
pub fn run(args: Args) -> anyhow::Result<()> {
    let path = args.config.config.as_deref();
    match path.map(task_of).transpose()?.flatten() {
        None => run_task(config_or(path, WheelConfig::shipped)?, args),
        Some(TaskKind::Locomotion | TaskKind::Navigation) => {
            let p = path.expect("an expert key comes from a file");
            run_task(load::<LocoConfig>(p)?, args)
        }
    }
}

fn run_task<C: TrainTask>(mut cfg: C, args: Args) -> anyhow::Result<()> {
    cfg.override_run(args.num_envs.map(|n| n as usize), args.seed);
    let opts = RunOptions {
        out: args.out.clone(),
        iterations: args.iterations.map_or(cfg.run().iterations, |n| n as usize),
        resume: args.resume,
        init: args.init,
        progress: true,
    };
    let s = train(&cfg, &opts)?;
    println!(
        "{} after {} iterations ({} env steps) in {:.0} s: success {:.1}%, mean level {:.2}; checkpoint {}",
        if s.interrupted { "stopped" } else { "done" },
        s.last.iteration,
        s.last.env_steps,
        s.wall_s,
        100.0 * s.last.success,
        s.last.level,
        s.checkpoint.display()
    );
    println!("wrote {}", args.out.join("learning_curve.png").display());
    Ok(())
}
