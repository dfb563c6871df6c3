//! `xnav distill`: DAgger as a `run::Job` (progress bar, `metrics.csv`, atomic checkpoints
//! every `train.checkpoint_every` iterations, at the end and at Ctrl-C, the learning curve and
//! the provenance file). A resumed run gets back Nav-ACT, AdamW's state, the
//! normaliser and the counters; the aggregated dataset is not saved (it is gigabytes), so it
//! starts empty and fills again from the resumed student's own driving.

use super::dagger::{Dagger, DistillState, DistillStats, Mode};
use super::group::Group;
use super::legs::LegGroup;
use super::wheeled::WheeledGroup;
use crate::config::{DistillConfig, SizeClass};
use crate::error::{Error, Result};
use crate::nn::{train_device, NavAct};
use crate::policy::expert::SHIPPED;
use crate::policy::nav_act::NavActMeta;
use crate::policy::{Expert, LocoPolicy, SHIPPED_EXPERT};
use crate::run::checkpoint::{load_json, load_state, save_json, save_state, save_weights};
use crate::run::{
    resumable, resume_path, run_job, Job, JobEnd, JobSpec, Panel, LEVEL_PANEL, SUCCESS_PANEL,
};
use std::path::{Path, PathBuf};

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
pub const CURVE: [Panel; 4] = [
    Panel {
        column: "loss",
        title: "Chunk loss of eq. 5: mean over the iteration's gradient steps",
        y: "loss",
    },
    Panel {
        column: "action_error",
        title: "Student against expert: mean |command difference|",
        y: "share of the limits",
    },
    SUCCESS_PANEL,
    LEVEL_PANEL,
];

pub struct DistillOptions {
    pub out: PathBuf,
    pub iterations: usize,
    pub resume: Option<PathBuf>,
    pub mode: Mode,
    pub progress: bool,
}

pub type DistillSummary = JobEnd<DistillStats>;

/// The wheeled expert named in the configuration: the shipped one, or a checkpoint.
pub fn load_expert(name: &str) -> Result<Expert> {
    if name == SHIPPED {
        Expert::shipped()
    } else {
        Expert::load(Path::new(name))
    }
}

/// The quadruped navigation expert of `class` that the configuration's `key` names: the
/// shipped one (`quad-expert`), or a checkpoint, which must navigate and be of that class.
fn load_leg_expert(class: SizeClass, key: &str, name: &str) -> Result<LocoPolicy> {
    let expert = if name == SHIPPED_EXPERT {
        LocoPolicy::shipped_expert(class)?
    } else {
        LocoPolicy::load(Path::new(name))?
    };
    if !expert.navigates() || expert.class() != class {
        return Err(Error::config(
            name,
            format!("{key}: not a navigation expert of {class:?} quadrupeds (configs/quad_*.toml trains them)"),
        ));
    }
    Ok(expert)
}

/// The envs of every body kind `cfg` names, each with its expert, and their one control step.
fn groups(cfg: &DistillConfig) -> Result<(Vec<Box<dyn Group>>, f32)> {
    let mut groups: Vec<Box<dyn Group>> = Vec::new();
    let mut steps: Vec<(String, f32)> = Vec::new();
    if !cfg.experts.wheeled.is_empty() {
        let expert = load_expert(&cfg.experts.wheeled)?;
        let sim = expert.meta.config.clone();
        steps.push((cfg.experts.wheeled.clone(), sim.env.control_dt));
        groups.push(Box::new(WheeledGroup::new(cfg, sim, expert)));
    }
    for (class, key, name) in cfg.experts.quadrupeds() {
        let expert = load_leg_expert(class, key, name)?;
        steps.push((name.to_string(), expert.meta.config.sim.env.control_dt));
        groups.push(Box::new(LegGroup::new(
            expert,
            cfg.dagger.quadruped_envs,
            name,
        )?));
    }
    let (first, dt) = steps[0].clone();
    if let Some((name, other)) = steps.iter().find(|(_, d)| *d != dt) {
        return Err(Error::config(
            name,
            format!("its control step is {other} s, {first}'s {dt} s; Nav-ACT runs at one rate"),
        ));
    }
    Ok((groups, dt))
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

impl Job for Dagger {
    type Stats = DistillStats;

    fn done(&self) -> usize {
        self.iteration
    }

    fn iterate(&mut self) -> DistillStats {
        self.iteration()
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

    fn message(s: &DistillStats) -> String {
        format!(
            "loss {:.4} error {:5.3} success {:5.1}% beta {:.2} {} samples",
            s.loss,
            s.action_error,
            100.0 * s.success,
            s.beta,
            s.samples
        )
    }

    fn save(&self, stem: &Path, last: &DistillStats, wall_s: f64, commit: &str) -> Result<PathBuf> {
        save_checkpoint(self, stem, last, wall_s, commit)
    }

    fn provenance(&self) -> serde_json::Value {
        serde_json::json!({
            "mode": self.mode,
            "experts": self.cfg.experts,
            "iterations": self.iteration,
            "env_steps": self.env_steps,
        })
    }
}

/// Puts the checkpoint `weights` (its `.safetensors`) back into a fresh `dagger`.
fn resume(dagger: &mut Dagger, weights: &Path) -> Result<DistillState> {
    let (stem, state_path) = resumable(weights)?;
    let meta_path = stem.with_extension("json");
    let meta: NavActMeta = load_json(&meta_path)?;
    meta.check(&meta_path)?;
    if meta.layout != dagger.student.meta.layout || meta.config.nav_act != dagger.cfg.nav_act {
        return Err(Error::config(
            weights,
            "its Nav-ACT sizes or observation layout differ from this configuration's",
        ));
    }
    let state: DistillState = load_json(&state_path)?;
    if state.levels.len() != dagger.num_envs() {
        return Err(Error::config(
            &state_path,
            format!(
                "it saved {} envs, this configuration drives {} (dagger.num_envs, dagger.quadruped_envs and [experts] must be the run's own)",
                state.levels.len(),
                dagger.num_envs()
            ),
        ));
    }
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
    let (groups, control_dt) = groups(cfg)?;
    let mut dagger = Dagger::new(cfg, groups, control_dt, opts.mode);
    let resumed_wall_s = match &opts.resume {
        Some(ckpt) => Some(resume(&mut dagger, &resume_path(ckpt, &opts.out)?)?.wall_s),
        None => None,
    };
    let spec = JobSpec {
        out: &opts.out,
        columns: &COLUMNS,
        curve: &CURVE,
        iterations: opts.iterations,
        checkpoint_every: cfg.train.checkpoint_every,
        resumed_wall_s,
        progress: opts.progress,
    };
    run_job(&mut dagger, cfg, &spec)
}
