//! `configs/distill.toml`: Nav-ACT, its inference, multi-expert DAgger and the camera
//! diversity of distillation. The shipped file documents every key and cites its source.

use super::{Check, TrainConfig, Validate};
use serde::{Deserialize, Serialize};

#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct DistillConfig {
    pub experts: ExpertsConfig,
    pub nav_act: NavActConfig,
    pub inference: InferenceConfig,
    pub dagger: DaggerConfig,
    pub camera: CameraDiversity,
    pub train: TrainConfig,
}

/// The expert of each body type: `wheel-expert` (compiled in), a checkpoint path or "" (no
/// wheeled bodies) for wheels; for each quadruped size class `quad-expert` (the shipped navigation expert of the
/// class), a checkpoint path, or "" (no quadrupeds of that class). The quadruped keys are
/// absent from checkpoints made before legs joined DAgger: none.
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ExpertsConfig {
    pub wheeled: String,
    #[serde(default)]
    pub quadruped_small: String,
    #[serde(default)]
    pub quadruped_large: String,
}

impl ExpertsConfig {
    /// The quadruped experts named: their size class, key and name.
    pub fn quadrupeds(&self) -> Vec<(super::SizeClass, &'static str, &str)> {
        use super::SizeClass::{Large, Small};
        [
            (
                Small,
                "experts.quadruped_small",
                self.quadruped_small.as_str(),
            ),
            (
                Large,
                "experts.quadruped_large",
                self.quadruped_large.as_str(),
            ),
        ]
        .into_iter()
        .filter(|(_, _, name)| !name.is_empty())
        .collect()
    }
}

/// Nav-ACT's sizes (paper §IV-B2).
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct NavActConfig {
    pub d_model: usize,
    pub d_ff: usize,
    pub heads: usize,
    pub layers: usize,
    /// S_o: unified observations in the memory.
    pub obs_frames: usize,
    /// S_a: actions per chunk.
    pub chunk: usize,
    /// N_hist: frames of action and proprioception history in each observation.
    pub history: usize,
}

/// How a chunk becomes the action executed now (paper §IV-B4).
#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq, Eq, clap::ValueEnum)]
#[serde(rename_all = "lowercase")]
pub enum InferenceMode {
    /// The temporal ensemble of eq. 6 over every chunk that predicts this step.
    Te,
    /// The first action of the newest chunk, predicted every step.
    First,
    /// A chunk predicted every S_a steps and executed open-loop.
    Chunk,
}

#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct InferenceConfig {
    pub wheeled: InferenceMode,
    /// k of the ensemble's weights exp(−k·i).
    pub ensemble_k: f32,
    /// A command component within this share of the body's limit of zero is zero, as the
    /// wheeled expert's `policy.action_deadband` makes its own (absent from checkpoints made
    /// before it: none).
    #[serde(default)]
    pub deadband: f32,
}

/// The chunk loss of eq. 5, or its L1 form.
#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum LossKind {
    L2,
    L1,
}

#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct DaggerConfig {
    pub num_envs: usize,
    /// Envs of each quadruped size class that `experts` names (absent from checkpoints made
    /// before legs joined: none).
    #[serde(default)]
    pub quadruped_envs: usize,
    pub steps_per_iteration: usize,
    pub buffer: usize,
    pub batch: usize,
    pub updates_per_iteration: usize,
    /// AdamW's learning rate falls linearly from `learning_rate` to `learning_rate_end` over
    /// `train.iterations`, and stays there in iterations after them (a run extended by resuming).
    pub learning_rate: f64,
    pub learning_rate_end: f64,
    pub weight_decay: f32,
    pub max_grad_norm: f32,
    pub loss: LossKind,
    /// β, the chance that the expert's action is executed, falls linearly from `beta_start`
    /// to 0 over the first `beta_iterations` iterations.
    pub beta_start: f32,
    pub beta_iterations: usize,
}

/// The camera each episode draws (`env::CameraDraw`): its horizontal field of view, mount
/// height and pitch, each uniform in its range. The height and pitch may be absent only in
/// checkpoints made before they existed (the configured camera's then).
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct CameraDiversity {
    pub hfov_deg: [f32; 2],
    #[serde(default)]
    pub mount_height: Option<[f32; 2]>,
    #[serde(default)]
    pub pitch_deg: Option<[f32; 2]>,
}

impl CameraDiversity {
    /// The envs' per-episode draw, angles in radians.
    pub fn draw(&self) -> crate::env::CameraDraw {
        let rad = |[a, b]: [f32; 2]| [a.to_radians(), b.to_radians()];
        crate::env::CameraDraw {
            hfov: rad(self.hfov_deg),
            height: self.mount_height,
            pitch: self.pitch_deg.map(rad),
        }
    }
}

impl DistillConfig {
    /// The shipped `configs/distill.toml`.
    pub fn shipped() -> Self {
        super::parse(
            include_str!("../../configs/distill.toml"),
            std::path::Path::new("configs/distill.toml"),
        )
        .expect("the shipped configs/distill.toml is valid")
    }

    /// The learning rate at `iteration`.
    pub fn learning_rate(&self, iteration: usize) -> f64 {
        let d = &self.dagger;
        let t = (iteration as f64 / self.train.iterations as f64).min(1.0);
        d.learning_rate + t * (d.learning_rate_end - d.learning_rate)
    }

    /// β at `iteration`.
    pub fn beta(&self, iteration: usize) -> f32 {
        let d = &self.dagger;
        if d.beta_iterations == 0 {
            return 0.0;
        }
        d.beta_start * (1.0 - iteration as f32 / d.beta_iterations as f32).max(0.0)
    }
}

impl Validate for DistillConfig {
    fn validate(&self, c: &mut Check) {
        c.holds(
            "experts.wheeled",
            !self.experts.wheeled.is_empty() || !self.experts.quadrupeds().is_empty(),
            "name an expert of at least one body kind: wheel-expert or a checkpoint's .safetensors here, or quad-expert as experts.quadruped_small or _large",
        );
        let n = &self.nav_act;
        c.within("nav_act.d_model", n.d_model, 4, 2048);
        c.within("nav_act.d_ff", n.d_ff, 4, 8192);
        c.within("nav_act.heads", n.heads, 1, 64);
        c.holds(
            "nav_act.heads",
            n.d_model.is_multiple_of(n.heads.max(1)),
            "must divide nav_act.d_model",
        );
        c.within("nav_act.layers", n.layers, 1, 16);
        c.within("nav_act.obs_frames", n.obs_frames, 1, 64);
        c.within("nav_act.chunk", n.chunk, 1, 64);
        c.within("nav_act.history", n.history, 1, 64);
        c.within("inference.ensemble_k", self.inference.ensemble_k, 0.0, 10.0);
        c.within("inference.deadband", self.inference.deadband, 0.0, 0.5);
        let d = &self.dagger;
        c.within("dagger.num_envs", d.num_envs, 1, 65536);
        if !self.experts.quadrupeds().is_empty() {
            c.within("dagger.quadruped_envs", d.quadruped_envs, 1, 65536);
        }
        c.within(
            "dagger.steps_per_iteration",
            d.steps_per_iteration,
            1,
            10_000,
        );
        c.within("dagger.buffer", d.buffer, 1, 10_000_000);
        c.within("dagger.batch", d.batch, 1, 65536);
        c.within(
            "dagger.updates_per_iteration",
            d.updates_per_iteration,
            0,
            10_000,
        );
        c.within("dagger.learning_rate", d.learning_rate, 1e-7, 1.0);
        c.within(
            "dagger.learning_rate_end",
            d.learning_rate_end,
            0.0,
            d.learning_rate,
        );
        c.within("dagger.weight_decay", d.weight_decay, 0.0, 1.0);
        c.within("dagger.max_grad_norm", d.max_grad_norm, 0.0, 1e6);
        c.within("dagger.beta_start", d.beta_start, 0.0, 1.0);
        c.within("dagger.beta_iterations", d.beta_iterations, 0, 1_000_000);
        c.range("camera.hfov_deg", self.camera.hfov_deg, 10.0, 90.0);
        if let Some(h) = self.camera.mount_height {
            c.range("camera.mount_height", h, 0.02, 2.0);
        }
        if let Some(p) = self.camera.pitch_deg {
            c.range("camera.pitch_deg", p, -45.0, 60.0);
        }
        self.train.check(c);
    }
}
