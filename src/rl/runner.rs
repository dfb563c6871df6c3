//! `xnav train-expert`: iterations with a progress bar, a `metrics.csv` row each, checkpoints
//! every `train.checkpoint_every` iterations, at the end and at Ctrl-C, and the learning curve.

use super::trainer::{IterationStats, ResumeState, Trainer};
use crate::config::WheelConfig;
use crate::error::{Error, Result};
use crate::nn::{train_device, ActorCritic};
use crate::obs::WHEELED_ACTION;
use crate::policy::expert::ExpertMeta;
use crate::run::checkpoint::{load_json, load_state, save_json, save_state, save_weights};
use crate::run::{commit, draw_curve, iteration_bar, machine, read_columns, stop_flag, MetricsCsv};
use std::path::{Path, PathBuf};
use std::sync::atomic::Ordering;
use std::time::Instant;

const COLUMNS: [&str; 18] = [
    "iteration",
    "mean_return",
    "success",
    "goal_share",
    "episodes",
    "level",
    "exploration",
    "surrogate_loss",
    "value_loss",
    "entropy",
    "kl",
    "learning_rate",
    "std_v",
    "std_w",
    "env_s",
    "learner_s",
    "env_steps",
    "wall_s",
];

/// The panels of the learning curve, top to bottom.
pub const CURVE: [&str; 4] = ["success", "level", "mean_return", "entropy"];

pub struct RunOptions {
    pub out: PathBuf,
    /// Run until this many iterations in all (a resumed run counts those before it).
    pub iterations: usize,
    /// A checkpoint's `.safetensors` to continue from.
    pub resume: Option<PathBuf>,
    pub progress: bool,
}

/// Where a run ended.
#[derive(Clone, Debug)]
pub struct RunSummary {
    pub checkpoint: PathBuf,
    pub last: IterationStats,
    pub wall_s: f64,
    pub interrupted: bool,
}

fn row(s: &IterationStats, wall_s: f64) -> Vec<String> {
    let u = &s.update;
    vec![
        s.iteration.to_string(),
        format!("{:.4}", s.mean_return),
        format!("{:.4}", s.success),
        format!("{:.4}", s.goal_share),
        s.episodes.to_string(),
        format!("{:.3}", s.level),
        (s.exploration as u8).to_string(),
        format!("{:.5}", u.surrogate_loss),
        format!("{:.5}", u.value_loss),
        format!("{:.4}", u.entropy),
        format!("{:.5}", u.kl),
        format!("{:.3e}", u.learning_rate),
        format!("{:.4}", s.std_v),
        format!("{:.4}", s.std_w),
        format!("{:.3}", s.env_s),
        format!("{:.3}", s.learner_s),
        s.env_steps.to_string(),
        format!("{:.1}", wall_s),
    ]
}

/// Writes the checkpoint `stem.*` of the trainer's current state, trained by code at `commit`.
pub fn save_checkpoint(
    trainer: &Trainer,
    stem: &Path,
    last: &IterationStats,
    wall_s: f64,
    commit: &str,
) -> Result<PathBuf> {
    let weights = stem.with_extension("safetensors");
    let metrics = serde_json::to_value(last).unwrap_or_default();
    save_weights(&trainer.ppo.model, &weights)?;
    save_state(&trainer.ppo.model, &trainer.ppo.optim, stem)?;
    save_json(
        &trainer.meta(commit.to_string(), metrics),
        &stem.with_extension("json"),
    )?;
    save_json(
        &trainer.resume_state(wall_s),
        &stem.with_extension("train.json"),
    )?;
    Ok(weights)
}

/// A trainer continuing from the checkpoint `weights` (its `.safetensors`).
pub fn resume_trainer(cfg: &WheelConfig, weights: &Path) -> Result<(Trainer, ResumeState)> {
    let stem = weights.with_extension("");
    let state_path = stem.with_extension("train.json");
    if !weights.exists() || !state_path.exists() {
        return Err(Error::config(
            weights,
            format!(
                "not a resumable checkpoint: expected it and {}",
                state_path.display()
            ),
        ));
    }
    let meta: ExpertMeta = load_json(&stem.with_extension("json"))?;
    let state: ResumeState = load_json(&state_path)?;
    let mut trainer = Trainer::new(cfg);
    if meta.layout != trainer.layout {
        return Err(Error::config(
            weights,
            "its observation layout differs from this configuration's (height scan or sizes)",
        ));
    }
    let dev = train_device();
    let model = ActorCritic::new(trainer.layout.len, WHEELED_ACTION, &cfg.policy, &dev);
    let optim = burn::optim::AdamConfig::new().init();
    let (model, optim) = load_state(model, optim, &stem)?;
    trainer.restore(model, optim, meta, &state);
    Ok((trainer, state))
}

/// Runs PPO on `cfg` into `opts.out`.
pub fn train(cfg: &WheelConfig, opts: &RunOptions) -> Result<RunSummary> {
    let out = &opts.out;
    let (mut trainer, wall0) = match &opts.resume {
        Some(ckpt) => {
            let (t, s) = resume_trainer(cfg, ckpt)?;
            (t, s.wall_s)
        }
        None => (Trainer::new(cfg), 0.0),
    };
    std::fs::create_dir_all(out.join("checkpoints")).map_err(|e| Error::Output {
        file: out.clone(),
        message: format!("cannot create the run folder: {e}"),
    })?;
    let first = trainer.iteration;
    // The code that runs is the code at launch: read the commit now, not when saving.
    let commit = commit();
    save_json(cfg, &out.join("config.json"))?;
    let metrics_path = out.join("metrics.csv");
    let mut csv = MetricsCsv::open(&metrics_path, &COLUMNS, opts.resume.as_ref().map(|_| first))?;
    let stop = stop_flag();
    let bar = iteration_bar(opts.iterations, first, opts.progress);
    let t0 = Instant::now();
    let mut last = IterationStats::default();
    let mut checkpoint = out.join("checkpoints").join("latest.safetensors");
    let mut interrupted = false;
    while trainer.iteration < opts.iterations {
        last = trainer.iteration();
        let wall = wall0 + t0.elapsed().as_secs_f64();
        csv.row(&row(&last, wall))?;
        let sps = (trainer.cfg.ppo.steps_per_env * trainer.env.num_envs()) as f64
            / (last.env_s + last.learner_s);
        bar.set_position(trainer.iteration as u64);
        bar.set_message(format!(
            "return {:7.3} success {:5.1}% level {:4.2} {:6.0} steps/s",
            last.mean_return,
            100.0 * last.success,
            last.level,
            sps
        ));
        interrupted = stop.load(Ordering::SeqCst);
        let due = trainer
            .iteration
            .is_multiple_of(trainer.cfg.train.checkpoint_every);
        if due || interrupted || trainer.iteration == opts.iterations {
            let stem = out
                .join("checkpoints")
                .join(format!("iter_{:06}", trainer.iteration));
            checkpoint = save_checkpoint(&trainer, &stem, &last, wall, &commit)?;
            let latest = out.join("checkpoints").join("latest");
            save_checkpoint(&trainer, &latest, &last, wall, &commit)?;
        }
        if interrupted {
            break;
        }
    }
    bar.finish();
    draw_curve(&metrics_path, &CURVE, &out.join("learning_curve.png"))?;
    let wall_s = wall0 + t0.elapsed().as_secs_f64();
    let times = read_columns(&metrics_path, &["env_s", "learner_s"])?;
    let (env_s, learner_s): (f64, f64) = (
        times[0].iter().map(|&t| t as f64).sum(),
        times[1].iter().map(|&t| t as f64).sum(),
    );
    let provenance = serde_json::json!({
        "command": std::env::args().collect::<Vec<_>>().join(" "),
        "commit": commit,
        "machine": machine(),
        "threads": rayon::current_num_threads(),
        "iterations": trainer.iteration,
        "env_steps": trainer.env_steps,
        "wall_s": wall_s,
        "simulation_s": env_s,
        "learner_s": learner_s,
        "interrupted": interrupted,
        "checkpoint": checkpoint,
        "final": last,
    });
    save_json(&provenance, &out.join("provenance.json"))?;
    Ok(RunSummary {
        checkpoint,
        last,
        wall_s,
        interrupted,
    })
}
