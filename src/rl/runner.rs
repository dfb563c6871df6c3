//! `xnav train-expert`: PPO as a `run::Job` (progress bar, `metrics.csv`, checkpoints every
//! `train.checkpoint_every` iterations, at the end and at Ctrl-C, the learning curve).

use super::task::TrainTask;
use super::trainer::{IterationStats, ResumeState, Trainer};
use crate::error::{Error, Result};
use crate::nn::{train_device, ActorCritic};
use crate::obs::RowLayout;
use crate::policy::expert::ExpertMeta;
use crate::run::checkpoint::{
    load_json, load_state, load_weights, save_json, save_state, save_weights,
};
use crate::run::{
    resumable, resume_path, run_job, Job, JobEnd, JobSpec, Panel, LEVEL_PANEL, SUCCESS_PANEL,
};
use std::path::{Path, PathBuf};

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
    "bounds_loss",
    "kl",
    "learning_rate",
    "action_std",
    "env_s",
    "learner_s",
    "env_steps",
    "wall_s",
];

/// The panels of the learning curve, top to bottom.
pub const CURVE: [Panel; 4] = [
    SUCCESS_PANEL,
    LEVEL_PANEL,
    Panel {
        column: "mean_return",
        title: "Mean return of the episodes ended in the iteration",
        y: "return",
    },
    Panel {
        column: "entropy",
        title: "Policy entropy: the Gaussian's, summed over the action's dimensions",
        y: "entropy (nats)",
    },
];

pub struct RunOptions {
    pub out: PathBuf,
    /// Run until this many iterations in all (a resumed run counts those before it).
    pub iterations: usize,
    /// A checkpoint's `.safetensors` to continue from.
    pub resume: Option<PathBuf>,
    /// A checkpoint's `.safetensors` whose weights a fresh run starts from (`Trainer::warm_start`).
    pub init: Option<PathBuf>,
    pub progress: bool,
}

/// Where a run ended.
pub type RunSummary = JobEnd<IterationStats>;

/// Writes the checkpoint `stem.*` of the trainer's current state, trained by code at `commit`.
pub fn save_checkpoint<C: TrainTask>(
    trainer: &Trainer<C>,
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

impl<C: TrainTask> Job for Trainer<C> {
    type Stats = IterationStats;

    fn done(&self) -> usize {
        self.iteration
    }

    fn iterate(&mut self) -> IterationStats {
        self.iteration()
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
            format!("{:.5}", u.bounds_loss),
            format!("{:.5}", u.kl),
            format!("{:.3e}", u.learning_rate),
            format!("{:.4}", s.action_std),
            format!("{:.3}", s.env_s),
            format!("{:.3}", s.learner_s),
            s.env_steps.to_string(),
            format!("{:.1}", wall_s),
        ]
    }

    fn message(s: &IterationStats) -> String {
        let steps = s.env_steps as f64 / s.iteration.max(1) as f64;
        format!(
            "return {:7.3} success {:5.1}% level {:4.2} {:6.0} steps/s",
            s.mean_return,
            100.0 * s.success,
            s.level,
            steps / (s.env_s + s.learner_s)
        )
    }

    fn save(
        &self,
        stem: &Path,
        last: &IterationStats,
        wall_s: f64,
        commit: &str,
    ) -> Result<PathBuf> {
        save_checkpoint(self, stem, last, wall_s, commit)
    }

    fn provenance(&self) -> serde_json::Value {
        let warm = self
            .warm_start
            .as_ref()
            .map(|(from, it)| serde_json::json!({ "from": from, "iteration": it }));
        serde_json::json!({
            "iterations": self.iteration,
            "env_steps": self.env_steps,
            "warm_start": warm,
        })
    }
}

/// A trainer continuing from the checkpoint `weights` (its `.safetensors`).
pub fn resume_trainer<C: TrainTask>(cfg: &C, weights: &Path) -> Result<(Trainer<C>, ResumeState)> {
    let (stem, state_path) = resumable(weights)?;
    let mut trainer = Trainer::new(cfg)?;
    let meta = fitting_meta(&trainer, weights, false)?;
    let state: ResumeState = load_json(&state_path)?;
    let optim = burn::optim::AdamConfig::new().init();
    let (model, optim) = load_state(blank_model(cfg, &trainer), optim, &stem)?;
    trainer.restore(model, optim, meta, &state);
    Ok((trainer, state))
}

/// A fresh run on `cfg` that starts from the policy `weights` (a `.safetensors` beside its
/// `.json`: a checkpoint or a shipped policy), which reads the same observation rows or rows
/// that this configuration's extend (`RowLayout::extends`), into the configuration's networks,
/// as deep and at least as wide (`ActorCritic::embed`: the new inputs and units start silent).
/// The normaliser starts from the policy's moments on its inputs (0 and 1 on new ones) with a
/// count of zero, so that the run's first rows replace them and the run standardises over its
/// own envs; with `train.keep_normalizer` the policy's inputs keep its moments, frozen, and
/// only the new ones are standardised, so that the policy reads its inputs as it learned them
/// (a navigation task's route commands, all forward, standardised afresh, read a stop as a
/// fast walk backward). Where the configuration's action scale
/// differs from the policy's, its actions are rescaled to ask for the same joint targets
/// (`ActorCritic::scale_actions`). `train.warm_std` sets its action σ afresh.
pub fn warm_trainer<C: TrainTask>(cfg: &C, weights: &Path) -> Result<Trainer<C>> {
    let mut trainer = Trainer::new(cfg)?;
    let meta = fitting_meta(&trainer, weights, true)?;
    let from = C::row_len(&meta.layout);
    let n = &mut trainer.normalizer;
    n.mean[..from].copy_from_slice(&meta.normalizer.mean);
    n.var[..from].copy_from_slice(&meta.normalizer.var);
    if cfg.run().keep_normalizer {
        n.frozen = from;
    }
    let blank = ActorCritic::new(from, C::ACTIONS, meta.config.net(), &train_device());
    let model = load_weights(blank, weights, None)?
        .embed(trainer.ppo.model.clone())
        .ok_or_else(|| {
            Error::config(
                weights,
                "its networks do not fit in this configuration's: [policy] needs as many hidden \
                 layers, each at least as wide",
            )
        })?
        .scale_actions(meta.config.action_scale() / cfg.action_scale());
    let model = match cfg.run().warm_std {
        Some(std) => model.with_std(std),
        None => model,
    };
    trainer.warm_start(model, weights.display().to_string(), meta.iteration);
    Ok(trainer)
}

/// The metadata beside `weights`, checked, whose observation rows are the trainer's or, with
/// `widen`, extended by them.
fn fitting_meta<C: TrainTask>(
    trainer: &Trainer<C>,
    weights: &Path,
    widen: bool,
) -> Result<ExpertMeta<C>> {
    let meta_path = weights.with_extension("json");
    let meta: ExpertMeta<C> = load_json(&meta_path)?;
    meta.check(&meta_path)?;
    let fits = meta.layout == trainer.layout || (widen && trainer.layout.extends(&meta.layout));
    if !fits {
        return Err(Error::config(
            weights,
            "its observation layout differs from this configuration's (height scan or sizes)",
        ));
    }
    Ok(meta)
}

fn blank_model<C: TrainTask>(cfg: &C, trainer: &Trainer<C>) -> ActorCritic {
    ActorCritic::new(
        C::row_len(&trainer.layout),
        C::ACTIONS,
        cfg.net(),
        &train_device(),
    )
}

/// Runs PPO on `cfg` into `opts.out`.
pub fn train<C: TrainTask>(cfg: &C, opts: &RunOptions) -> Result<RunSummary> {
    let (mut trainer, resumed_wall_s) = match &opts.resume {
        Some(ckpt) => {
            let (t, s) = resume_trainer(cfg, &resume_path(ckpt, &opts.out)?)?;
            (t, Some(s.wall_s))
        }
        None => match &opts.init {
            Some(init) => (warm_trainer(cfg, init)?, None),
            None => (Trainer::new(cfg)?, None),
        },
    };
    let spec = JobSpec {
        out: &opts.out,
        columns: &COLUMNS,
        curve: &CURVE,
        iterations: opts.iterations,
        checkpoint_every: cfg.run().checkpoint_every,
        resumed_wall_s,
        progress: opts.progress,
    };
    run_job(&mut trainer, cfg, &spec)
}
