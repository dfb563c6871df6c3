//! One iteration of multi-expert DAgger (paper §IV-B3; Ross et al. 2011): random bodies of every
//! kind (`Group`s: wheeled, and quadrupeds of each size class) drive with Nav-ACT, executing the
//! first action of each chunk (or, with probability β, their expert's action); every body's own
//! expert, fed the privileged observation, labels each step; the labelled chunks join one
//! aggregated dataset, and Nav-ACT takes gradient steps on it.
//!
//! The gradient steps run on their own thread while the envs collect, so that neither waits
//! for the other: an iteration's steps train on minibatches drawn from the data aggregated up
//! to the iteration before, and its envs drive the student those steps produced in the
//! iteration before (one iteration later than a strictly alternating schedule would).

use super::buffer::Aggregate;
use super::chunks::{ChunkLabels, Sample};
use super::group::{Group, Unified};
use super::learner::Learner;
use crate::config::{DistillConfig, InferenceMode};
use crate::nn::{train_device, NavAct, Normalizer};
use crate::obs::{UnifiedLayout, UNIFIED_ACTION};
use crate::policy::nav_act::{NavActMeta, FORMAT};
use crate::policy::{Embodiment, NavActPolicy, Policy};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};
use std::time::Instant;

/// Who drives the envs while the expert labels.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "kebab-case")]
pub enum Mode {
    /// The student (DAgger), the expert with probability β.
    Dagger,
    /// The expert only (behaviour cloning on expert data, the ablation).
    OfflineBc,
}

/// What one iteration did.
#[derive(Clone, Copy, Debug, Default, Serialize)]
pub struct DistillStats {
    pub iteration: usize,
    pub beta: f32,
    pub learning_rate: f64,
    /// Mean chunk loss of the iteration's gradient steps.
    pub loss: f32,
    /// Mean |student − expert| action over the iteration's steps, as a share of the limits:
    /// (v, ω) over the body's limits; joint offsets over the expert's clip × action scale.
    pub action_error: f32,
    /// Episodes that ended in this iteration, and their share that ended at the goal.
    pub episodes: usize,
    pub success: f32,
    pub level: f32,
    pub samples: usize,
    pub env_s: f64,
    pub learner_s: f64,
    pub env_steps: u64,
}

/// What a resumed run continues from, beside the checkpoint (`NAME.train.json`).
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct DistillState {
    pub iteration: usize,
    pub env_steps: u64,
    pub wall_s: f64,
    /// Each env's curriculum level.
    pub levels: Vec<usize>,
}

pub struct Dagger {
    pub cfg: DistillConfig,
    pub mode: Mode,
    /// The envs of each body kind with their experts; the student's envs are theirs in turn.
    groups: Vec<Box<dyn Group>>,
    pub student: NavActPolicy,
    pub learner: Learner,
    pub data: Aggregate,
    labels: ChunkLabels,
    rng: ChaCha8Rng,
    pub iteration: usize,
    pub env_steps: u64,
}

/// The student's index of each group's first env.
fn firsts(groups: &[Box<dyn Group>]) -> Vec<usize> {
    groups
        .iter()
        .scan(0, |at, g| {
            let first = *at;
            *at += g.num_envs();
            Some(first)
        })
        .collect()
}

fn robots(groups: &[Box<dyn Group>]) -> Vec<Embodiment> {
    groups
        .iter()
        .flat_map(|g| (0..g.num_envs()).map(|i| g.robot(i)))
        .collect()
}

impl Dagger {
    /// A fresh run over `groups` (control steps of `control_dt`), with a randomly initialised
    /// Nav-ACT seeded by `train.seed`.
    pub fn new(
        cfg: &DistillConfig,
        groups: Vec<Box<dyn Group>>,
        control_dt: f32,
        mode: Mode,
    ) -> Self {
        let n = groups.iter().map(|g| g.num_envs()).sum();
        let layout = UnifiedLayout::new(cfg.nav_act.history);
        let dev = train_device();
        dev.seed(cfg.train.seed);
        let model = NavAct::new(layout.len, &cfg.nav_act, &dev);
        let learner = Learner::new(model, cfg, layout.len, dev);
        let meta = NavActMeta {
            format: FORMAT.into(),
            config: cfg.clone(),
            normalizer: Normalizer::new(layout.len),
            layout: layout.clone(),
            iteration: 0,
            commit: String::new(),
            metrics: serde_json::Value::Null,
        };
        let mut student = NavActPolicy::new(learner.inference_model(), meta, "xnav".into());
        student.mode = InferenceMode::First;
        student.reset(&robots(&groups), control_dt);
        let window = cfg.nav_act.obs_frames * layout.len;
        let rng = ChaCha8Rng::seed_from_u64(cfg.train.seed);
        Dagger {
            data: Aggregate::new(
                cfg.dagger.buffer,
                window,
                cfg.nav_act.chunk * UNIFIED_ACTION,
            ),
            labels: ChunkLabels::new(n, cfg.nav_act.chunk),
            rng,
            cfg: cfg.clone(),
            mode,
            groups,
            student,
            learner,
            iteration: 0,
            env_steps: 0,
        }
    }

    /// Envs over all groups.
    pub fn num_envs(&self) -> usize {
        self.groups.iter().map(|g| g.num_envs()).sum()
    }

    /// Collects `dagger.steps_per_iteration` steps of every env, then takes the gradient steps.
    pub fn iteration(&mut self) -> DistillStats {
        let beta = match self.mode {
            Mode::Dagger => self.cfg.beta(self.iteration),
            Mode::OfflineBc => 1.0,
        };
        let mut stats = DistillStats {
            iteration: self.iteration + 1,
            beta,
            ..DistillStats::default()
        };
        let updates = if self.data.is_empty() {
            0
        } else {
            self.cfg.dagger.updates_per_iteration
        };
        let lr = self.cfg.learning_rate(self.iteration);
        let batches: Vec<_> = (0..updates)
            .map(|_| self.data.sample(self.cfg.dagger.batch, &mut self.rng))
            .collect();
        let normalizer = self.student.meta.normalizer.clone();
        let learner = &mut self.learner;
        let (mut error, mut compared, mut successes, mut level) = (0.0, 0usize, 0usize, 0.0);
        let (loss, learner_s) = std::thread::scope(|scope| {
            let steps = scope.spawn(move || {
                let t = Instant::now();
                let loss: f32 = batches
                    .into_iter()
                    .map(|b| learner.step(b, &normalizer, lr))
                    .sum();
                (loss, t.elapsed().as_secs_f64())
            });
            let t0 = Instant::now();
            for _ in 0..self.cfg.dagger.steps_per_iteration {
                let (e, c) = Collect {
                    groups: &mut self.groups,
                    student: &mut self.student,
                    labels: &mut self.labels,
                    data: &mut self.data,
                    rng: &mut self.rng,
                    cfg: &self.cfg,
                    mode: self.mode,
                }
                .step(beta);
                error += e;
                compared += c;
                for g in &self.groups {
                    for i in 0..g.num_envs() {
                        level += g.step_level(i) as f32;
                        if let Some(success) = g.ended(i) {
                            stats.episodes += 1;
                            successes += success as usize;
                        }
                    }
                }
            }
            stats.env_s = t0.elapsed().as_secs_f64();
            steps.join().expect("the learner's thread does not panic")
        });
        let steps = self.cfg.dagger.steps_per_iteration * self.num_envs();
        self.env_steps += steps as u64;
        stats.action_error = error / compared.max(1) as f32;
        stats.success = successes as f32 / stats.episodes.max(1) as f32;
        stats.level = level / steps as f32;
        self.student.model = self.learner.inference_model();
        stats.loss = loss / updates.max(1) as f32;
        stats.learning_rate = lr;
        stats.learner_s = learner_s;
        stats.samples = self.data.len();
        stats.env_steps = self.env_steps;
        self.iteration += 1;
        stats
    }

    /// The metadata of the current student, trained by code at `commit`.
    pub fn meta(&self, commit: String, metrics: serde_json::Value) -> NavActMeta {
        NavActMeta {
            iteration: self.iteration,
            commit,
            metrics,
            config: self.cfg.clone(),
            ..self.student.meta.clone()
        }
    }

    pub fn state(&self, wall_s: f64) -> DistillState {
        DistillState {
            iteration: self.iteration,
            env_steps: self.env_steps,
            wall_s,
            levels: self
                .groups
                .iter()
                .flat_map(|g| (0..g.num_envs()).map(|i| g.level(i)))
                .collect(),
        }
    }

    /// Continues at `state`: its counters, each env on its saved level with a new body and
    /// episode, and a fresh stream of minibatch and β draws (stream `iteration` of the seed).
    pub fn restore(&mut self, state: &DistillState) {
        self.iteration = state.iteration;
        self.env_steps = state.env_steps;
        let mut levels = state.levels.iter();
        let starts = firsts(&self.groups);
        for (g, first) in self.groups.iter_mut().zip(starts) {
            for i in 0..g.num_envs() {
                if let Some(&level) = levels.next() {
                    g.place_on_level(i, level);
                    self.student.restart(first + i, &g.robot(i));
                }
            }
        }
        self.labels = ChunkLabels::new(self.num_envs(), self.cfg.nav_act.chunk);
        self.rng = ChaCha8Rng::seed_from_u64(self.cfg.train.seed);
        self.rng.set_stream(state.iteration as u64);
    }
}

/// What one collection step touches, borrowed from `Dagger` apart from its learner.
struct Collect<'a> {
    groups: &'a mut [Box<dyn Group>],
    student: &'a mut NavActPolicy,
    labels: &'a mut ChunkLabels,
    data: &'a mut Aggregate,
    rng: &'a mut ChaCha8Rng,
    cfg: &'a DistillConfig,
    mode: Mode,
}

impl Collect<'_> {
    /// One control step of every env; returns the summed student-expert action error (shares
    /// of the limits) and how many steps it covers.
    fn step(self, beta: f32) -> (f32, usize) {
        let starts = firsts(self.groups);
        for (g, &first) in self.groups.iter().zip(&starts) {
            g.observe(self.student, first);
        }
        let n: usize = self.groups.iter().map(|g| g.num_envs()).sum();
        let all: Vec<usize> = (0..n).collect();
        let d = self.student.meta.layout.len;
        let newest: Vec<f32> = all
            .iter()
            .flat_map(|&i| {
                let w = self.student.window(i);
                w[w.len() - d..].to_vec()
            })
            .collect();
        self.student.meta.normalizer.update(&newest);
        let chunks = match self.mode {
            Mode::Dagger => self.student.predict(&all),
            Mode::OfflineBc => Vec::new(),
        };
        let per = self.cfg.nav_act.chunk * UNIFIED_ACTION;
        let (mut error, mut compared) = (0.0, 0);
        for (g, &first) in self.groups.iter_mut().zip(&starts) {
            let labels = g.labels();
            let mut executed: Vec<Unified> = Vec::with_capacity(labels.len());
            for (i, label) in labels.iter().enumerate() {
                let k = first + i;
                let done = self.labels.push(k, self.student.window(k), label, g.part());
                store(self.data, &done);
                let mut exec = *label;
                if self.mode == Mode::Dagger {
                    let a = self
                        .student
                        .decide(k, Some(&chunks[k * per..(k + 1) * per]));
                    let own = g.student_action(self.student, first, i, &a);
                    error += g.error(i, &own, label);
                    compared += 1;
                    if self.rng.random::<f32>() >= beta {
                        exec = own;
                    }
                }
                self.student.executed(k, &exec);
                executed.push(exec);
            }
            g.step(&executed);
            for i in 0..g.num_envs() {
                if g.ended(i).is_some() {
                    let done = self.labels.end_episode(first + i);
                    store(self.data, &done);
                    self.student.restart(first + i, &g.robot(i));
                }
            }
        }
        (error, compared)
    }
}

fn store(data: &mut Aggregate, samples: &[Sample]) {
    for s in samples {
        data.push(s);
    }
}
