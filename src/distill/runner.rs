//! `xnav distill`: DAgger iterations with a progress bar, a `metrics.csv` row each, atomic
//! checkpoints every `train.checkpoint_every` iterations, at the end and at Ctrl-C, the
//! learning curve and the provenance file. A resumed run gets back Nav-ACT, AdamW's state, the
//! normaliser and the counters; the aggregated dataset is not saved (it is gigabytes), so it
//! starts empty and fills again from the resumed student's own driving.

use super::dagger::{Dagger, DistillState, DistillStats, Mode};
use crate::config::DistillConfig;
use crate::error::{Error, Result};
use crate::nn::{train_device, NavAct};
use crate::policy::expert::SHIPPED;
use crate::policy::nav_act::NavActMeta;
use crate::policy::Expert;
use crate::run::checkpoint::{load_json, load_state, save_json, save_state, save_weights};
use crate::run::{commit, draw_curve, iteration_bar, machine, read_columns, stop_flag, MetricsCsv};
use std::path::{Path, PathBuf};
use std::sync::atomic::Ordering;
use std::time::Instant;

const COLUMNS: [&str; 13] = [
    "iteration",
    "beta",
    "learning_rate",
    "loss",
    "action_error",
    "success",
    "episodes",
    "level",
    "samples",
    "env_s",
    "learner_s",
    "env_steps",
    "wall_s",
];

/// The panels of the learning curve, top to bottom.
pub const CURVE: [&str; 4] = ["loss", "action_error", "success", "level"];

pub struct DistillOptions {
    pub out: PathBuf,
    pub iterations: usize,
    pub resume: Option<PathBuf>,
    pub mode: Mode,
    pub progress: bool,
}

#[derive(Clone, Debug)]
pub struct DistillSummary {
    pub checkpoint: PathBuf,
    pub last: DistillStats,
    pub wall_s: f64,
    pub interrupted: bool,
}

fn row(s: &DistillStats, wall_s: f64) -> Vec<String> {
    vec![
        s.iteration.to_string(),
        format!("{:.3}", s.beta),
        format!("{:.3e}", s.learning_rate),
        format!("{:.5}", s.loss),
        format!("{:.4}", s.action_error),
        format!("{:.4}", s.success),
        s.episodes.to_string(),
        format!("{:.3}", s.level),
        s.samples.to_string(),
        format!("{:.3}", s.env_s),
        format!("{:.3}", s.learner_s),
        s.env_steps.to_string(),
        format!("{:.1}", wall_s),
    ]
}

/// The expert named in the configuration: the shipped one, or a checkpoint.
pub fn load_expert(name: &str) -> Result<Expert> {
    if name == SHIPPED {
        Expert::shipped()
    } else {
        Expert::load(Path::new(name))
    }
}

/// Writes the checkpoint `stem.*`: weights, metadata, the learner's state and the counters.
pub fn save_checkpoint(
    dagger: &Dagger,
    stem: &Path,
    last: &DistillStats,
    wall_s: f64,
    commit: &str,
) -> Result<PathBuf> {
    let weights = stem.with_extension("safetensors");
    let metrics = serde_json::to_value(last).unwrap_or_default();
    save_weights(&dagger.student.model, &weights)?;
    save_state(&dagger.learner.model, &dagger.learner.optim, stem)?;
    save_json(
        &dagger.meta(commit.to_string(), metrics),
        &stem.with_extension("json"),
    )?;
    save_json(&dagger.state(wall_s), &stem.with_extension("train.json"))?;
    Ok(weights)
}

/// Puts the checkpoint `weights` (its `.safetensors`) back into a fresh `dagger`.
fn resume(dagger: &mut Dagger, weights: &Path) -> Result<DistillState> {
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
    let meta: NavActMeta = load_json(&stem.with_extension("json"))?;
    if meta.layout != dagger.student.meta.layout || meta.config.nav_act != dagger.cfg.nav_act {
        return Err(Error::config(
            weights,
            "its Nav-ACT sizes or observation layout differ from this configuration's",
        ));
    }
    let state: DistillState = load_json(&state_path)?;
    let model = NavAct::new(meta.layout.len, &meta.config.nav_act, &train_device());
    // The learner's own AdamW (with its weight decay) takes the saved moments; a plain Adam
    // holds its place meanwhile.
    let optim = std::mem::replace(
        &mut dagger.learner.optim,
        burn::optim::AdamConfig::new().init(),
    );
    let (model, optim) = load_state(model, optim, &stem)?;
    dagger.learner.model = model;
    dagger.learner.optim = optim;
    dagger.student.model = dagger.learner.inference_model();
    dagger.student.meta.normalizer = meta.normalizer;
    dagger.restore(&state);
    Ok(state)
}

/// Distils the experts of `cfg` into Nav-ACT, into `opts.out`.
pub fn distill(cfg: &DistillConfig, opts: &DistillOptions) -> Result<DistillSummary> {
    let out = &opts.out;
    let expert = load_expert(&cfg.experts.wheeled)?;
    let sim = expert.meta.config.clone();
    let mut dagger = Dagger::new(cfg, sim, expert, opts.mode);
    let wall0 = match &opts.resume {
        Some(ckpt) => resume(&mut dagger, ckpt)?.wall_s,
        None => 0.0,
    };
    std::fs::create_dir_all(out.join("checkpoints")).map_err(|e| Error::Output {
        file: out.clone(),
        message: format!("cannot create the run folder: {e}"),
    })?;
    let first = dagger.iteration;
    let commit = commit();
    save_json(cfg, &out.join("config.json"))?;
    let metrics_path = out.join("metrics.csv");
    let mut csv = MetricsCsv::open(&metrics_path, &COLUMNS, opts.resume.as_ref().map(|_| first))?;
    let stop = stop_flag();
    let bar = iteration_bar(opts.iterations, first, opts.progress);
    let t0 = Instant::now();
    let mut last = DistillStats::default();
    let mut checkpoint = out.join("checkpoints").join("latest.safetensors");
    let mut interrupted = false;
    while dagger.iteration < opts.iterations {
        last = dagger.iteration();
        let wall = wall0 + t0.elapsed().as_secs_f64();
        csv.row(&row(&last, wall))?;
        bar.set_position(dagger.iteration as u64);
        bar.set_message(format!(
            "loss {:.4} error {:5.3} success {:5.1}% beta {:.2} {} samples",
            last.loss,
            last.action_error,
            100.0 * last.success,
            last.beta,
            last.samples
        ));
        interrupted = stop.load(Ordering::SeqCst);
        let due = dagger.iteration.is_multiple_of(cfg.train.checkpoint_every);
        if due || interrupted || dagger.iteration == opts.iterations {
            let stem = out
                .join("checkpoints")
                .join(format!("iter_{:06}", dagger.iteration));
            checkpoint = save_checkpoint(&dagger, &stem, &last, wall, &commit)?;
            save_checkpoint(
                &dagger,
                &out.join("checkpoints").join("latest"),
                &last,
                wall,
                &commit,
            )?;
        }
        if interrupted {
            break;
        }
    }
    bar.finish();
    draw_curve(&metrics_path, &CURVE, &out.join("learning_curve.png"))?;
    let wall_s = wall0 + t0.elapsed().as_secs_f64();
    let times = read_columns(&metrics_path, &["env_s", "learner_s"])?;
    let sum = |c: &[f32]| c.iter().map(|&t| t as f64).sum::<f64>();
    let provenance = serde_json::json!({
        "command": std::env::args().collect::<Vec<_>>().join(" "),
        "commit": commit,
        "machine": machine(),
        "threads": rayon::current_num_threads(),
        "mode": opts.mode,
        "expert": cfg.experts.wheeled,
        "iterations": dagger.iteration,
        "env_steps": dagger.env_steps,
        "wall_s": wall_s,
        "collection_s": sum(&times[0]),
        "learner_s": sum(&times[1]),
        "interrupted": interrupted,
        "checkpoint": checkpoint,
        "final": last,
    });
    save_json(&provenance, &out.join("provenance.json"))?;
    Ok(DistillSummary {
        checkpoint,
        last,
        wall_s,
        interrupted,
    })
}
