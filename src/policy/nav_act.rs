//! Nav-ACT as a policy (paper §IV-B4): it sees only what a real robot has (the unified rays,
//! the goal, the reference speed, the base's length and width, proprioception and its
//! history), keeps each env's last S_o unified observations as the memory, and turns the
//! predicted chunks into one action per step by the configured inference mode.

use super::temporal_ensemble::TemporalEnsemble;
use super::{Embodiment, Policy};
use crate::config::{DistillConfig, InferenceMode};
use crate::error::Result;
use crate::nn::{device, values, NavAct, Normalizer};
use crate::obs::{SensorLayout, UnifiedLayout, UnifiedSource, UNIFIED_ACTION};
use crate::run::checkpoint::{check_meta, load_meta, load_weights, parse_meta};
use burn::tensor::{Tensor, TensorData};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// The format tag of a Nav-ACT checkpoint's metadata.
pub const FORMAT: &str = "xnav-nav-act/1";

/// The name of the shipped general policy, compiled into the binary from
/// `assets/policies/xnav.*` so that `--policy xnav` works from anywhere.
pub const SHIPPED: &str = "xnav";
const SHIPPED_WEIGHTS: &[u8] = include_bytes!("../../assets/policies/xnav.safetensors");
const SHIPPED_META: &str = include_str!("../../assets/policies/xnav.json");

/// What sits beside Nav-ACT's weights (`NAME.json` beside `NAME.safetensors`).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct NavActMeta {
    pub format: String,
    /// The distillation configuration it was trained with.
    pub config: DistillConfig,
    pub layout: UnifiedLayout,
    /// The normaliser of one unified observation, applied to every token of the memory.
    pub normalizer: Normalizer,
    /// DAgger iterations behind these weights.
    pub iteration: usize,
    pub commit: String,
    /// The last iteration's row of `metrics.csv`.
    pub metrics: serde_json::Value,
}

impl NavActMeta {
    /// Checks the metadata read from `path`: its format, its configuration, that its layout
    /// is the one its history length gives, and its normaliser's size.
    pub fn check(&self, path: &Path) -> Result<()> {
        let expected = UnifiedLayout::new(self.config.nav_act.history);
        let fault = if self.layout != expected {
            Some(format!(
                "its observation layout ({} values) is not the one its configuration gives ({} values)",
                self.layout.len, expected.len
            ))
        } else {
            self.normalizer.fault(self.layout.len)
        };
        check_meta(path, (&self.format, FORMAT), &self.config, fault)
    }
}

/// One env's memory, history and chunks.
#[derive(Clone, Debug)]
struct Student {
    size: [f32; 2],
    limits: (f32, f32),
    history: Vec<f32>,
    /// The last S_o unified observations, oldest first.
    window: Vec<f32>,
    /// Whether this episode has been observed yet.
    started: bool,
    ensemble: TemporalEnsemble,
    /// The chunk executed open-loop (`chunk` mode) and the index of its next action.
    queue: Vec<f32>,
    next: usize,
}

/// Nav-ACT driving a batch of envs.
pub struct NavActPolicy {
    pub model: NavAct,
    pub meta: NavActMeta,
    name: String,
    pub mode: InferenceMode,
    /// The share of the limits within which a command component is zero.
    pub deadband: f32,
    envs: Vec<Student>,
    scratch: Vec<f32>,
}

impl NavActPolicy {
    /// Loads `NAME.safetensors` and its `NAME.json`.
    pub fn load(path: &Path) -> Result<Self> {
        let (meta, meta_path, name) = load_meta::<NavActMeta>(path)?;
        Self::from_parts(meta, path, None, &meta_path, name)
    }

    /// The shipped general policy (`--policy xnav`).
    pub fn shipped() -> Result<Self> {
        let path = Path::new("assets/policies/xnav.safetensors");
        let meta_path = path.with_extension("json");
        let meta: NavActMeta = parse_meta(SHIPPED_META, &meta_path)?;
        Self::from_parts(
            meta,
            path,
            Some(SHIPPED_WEIGHTS),
            &meta_path,
            SHIPPED.into(),
        )
    }

    /// Builds the policy from its metadata and the weights at `path` (or `bytes`).
    pub fn from_parts(
        meta: NavActMeta,
        path: &Path,
        bytes: Option<&[u8]>,
        meta_path: &Path,
        name: String,
    ) -> Result<Self> {
        meta.check(meta_path)?;
        let model = NavAct::new(meta.layout.len, &meta.config.nav_act, &device());
        let model = load_weights(model, path, bytes)?;
        Ok(Self::new(model, meta, name))
    }

    pub fn new(model: NavAct, meta: NavActMeta, name: String) -> Self {
        NavActPolicy {
            model,
            mode: meta.config.inference.wheeled,
            deadband: meta.config.inference.deadband,
            meta,
            name,
            envs: Vec::new(),
            scratch: Vec::new(),
        }
    }

    fn student(&self, robot: &Embodiment) -> Student {
        let n = &self.meta.config.nav_act;
        let l = &self.meta.layout;
        Student {
            size: [robot.body.length, robot.body.width],
            limits: (robot.body.max_lin_vel, robot.body.max_ang_vel),
            history: vec![0.0; l.history_len()],
            window: vec![0.0; n.obs_frames * l.len],
            started: false,
            ensemble: TemporalEnsemble::new(
                n.chunk,
                UNIFIED_ACTION,
                self.meta.config.inference.ensemble_k,
            ),
            queue: vec![0.0; n.chunk * UNIFIED_ACTION],
            next: n.chunk,
        }
    }

    /// Env `i` starts a new episode with `robot`.
    pub fn restart(&mut self, i: usize, robot: &Embodiment) {
        self.envs[i] = self.student(robot);
    }

    /// Appends the unified observation of each env in `envs` (their rows of `obs`) to its
    /// memory; the first observation of an episode fills the whole memory.
    /// `obs` is a batch of rows of any body kind (`source`); env `i`'s row is row `i − first`,
    /// so that the envs of each kind fill their own range of the memories.
    pub fn observe<S: UnifiedSource>(
        &mut self,
        source: &S,
        obs: &[f32],
        (first, envs): (usize, &[usize]),
    ) {
        let l = &self.meta.layout;
        let d = l.len;
        let len = source.row_len();
        self.scratch.resize(d, 0.0);
        for &i in envs {
            let s = &mut self.envs[i];
            let k = i - first;
            let row = &obs[k * len..(k + 1) * len];
            l.fill(source, row, s.size, &s.history, &mut self.scratch);
            if s.started {
                s.window.copy_within(d.., 0);
                let last = s.window.len() - d;
                s.window[last..].copy_from_slice(&self.scratch);
            } else {
                for token in s.window.chunks_exact_mut(d) {
                    token.copy_from_slice(&self.scratch);
                }
                s.started = true;
            }
        }
    }

    /// Env `i`'s memory, S_o unified observations, oldest first (not normalised).
    pub fn window(&self, i: usize) -> &[f32] {
        &self.envs[i].window
    }

    /// Chunks `[envs.len(), S_a, 14]` for the envs' current memories.
    pub fn predict(&self, envs: &[usize]) -> Vec<f32> {
        if envs.is_empty() {
            return Vec::new();
        }
        let n = &self.meta.config.nav_act;
        let d = self.meta.layout.len;
        let mut rows = Vec::with_capacity(envs.len() * n.obs_frames * d);
        for &i in envs {
            rows.extend_from_slice(&self.envs[i].window);
        }
        self.meta.normalizer.apply(&mut rows);
        let window = Tensor::from_data(
            TensorData::new(rows, [envs.len(), n.obs_frames, d]),
            &device(),
        );
        values(self.model.forward(window))
    }

    /// Whether env `i` needs a new chunk for its next action.
    pub fn needs_chunk(&self, i: usize) -> bool {
        self.mode != InferenceMode::Chunk || self.envs[i].next >= self.meta.config.nav_act.chunk
    }

    /// Env `i`'s action now, from its newly predicted `chunk` (where it needed one).
    pub fn decide(&mut self, i: usize, chunk: Option<&[f32]>) -> [f32; UNIFIED_ACTION] {
        let s = &mut self.envs[i];
        let mut a = [0.0; UNIFIED_ACTION];
        match (self.mode, chunk) {
            (InferenceMode::First, Some(c)) => a.copy_from_slice(&c[..UNIFIED_ACTION]),
            (InferenceMode::Te, Some(c)) => s.ensemble.step(c, &mut a),
            (InferenceMode::Chunk, c) => {
                if let Some(c) = c {
                    s.queue.copy_from_slice(c);
                    s.next = 0;
                }
                a.copy_from_slice(&s.queue[s.next * UNIFIED_ACTION..(s.next + 1) * UNIFIED_ACTION]);
                s.next += 1;
            }
            (_, None) => unreachable!("te and first predict a chunk every step"),
        }
        a
    }

    /// A wheeled body's command `(v, ω)` from a unified action, within env `i`'s limits; a
    /// component within `deadband` of its limit of zero is zero.
    pub fn command(&self, i: usize, a: &[f32; UNIFIED_ACTION]) -> (f32, f32) {
        let (max_v, max_w) = self.envs[i].limits;
        let component = |x: f32, max: f32| {
            if x.abs() < self.deadband * max {
                0.0
            } else {
                x.clamp(-max, max)
            }
        };
        (component(a[0], max_v), component(a[1], max_w))
    }

    /// Env `i` executed `action`: it joins the history with the proprioception it acted on.
    pub fn executed(&mut self, i: usize, action: &[f32; UNIFIED_ACTION]) {
        let l = &self.meta.layout;
        let s = &mut self.envs[i];
        let newest = &s.window[s.window.len() - l.len..];
        l.push_frame(&mut s.history, action, newest);
    }
}

/// A wheeled command `(v, ω)` as a unified action.
pub fn unified_wheeled(v: f32, w: f32) -> [f32; UNIFIED_ACTION] {
    let mut a = [0.0; UNIFIED_ACTION];
    a[0] = v;
    a[1] = w;
    a
}

impl Policy for NavActPolicy {
    fn name(&self) -> String {
        self.name.clone()
    }

    fn reset(&mut self, robots: &[Embodiment], _control_dt: f32) {
        self.envs = robots.iter().map(|r| self.student(r)).collect();
    }

    fn act(&mut self, layout: &SensorLayout, obs: &[f32], live: &[bool], actions: &mut [f32]) {
        let live_rows: Vec<usize> = (0..live.len()).filter(|&i| live[i]).collect();
        self.observe(layout, obs, (0, &live_rows));
        let need: Vec<usize> = live_rows
            .iter()
            .copied()
            .filter(|&i| self.needs_chunk(i))
            .collect();
        let chunks = self.predict(&need);
        let per = self.meta.config.nav_act.chunk * UNIFIED_ACTION;
        let mut chunk_of = need.iter().zip(chunks.chunks_exact(per)).peekable();
        for &i in &live_rows {
            let chunk = match chunk_of.peek() {
                Some((&j, c)) if j == i => {
                    let c = *c;
                    chunk_of.next();
                    Some(c)
                }
                _ => None,
            };
            let a = self.decide(i, chunk);
            let (v, w) = self.command(i, &a);
            self.executed(i, &unified_wheeled(v, w));
            actions[2 * i] = v;
            actions[2 * i + 1] = w;
        }
    }
}
