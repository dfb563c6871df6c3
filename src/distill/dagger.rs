//! One iteration of multi-expert DAgger (paper §IV-B3; Ross et al. 2011): random bodies drive
//! with Nav-ACT, executing the first action of each chunk (or, with probability β, their
//! expert's action); every body's own expert, fed the privileged observation, labels each step;
//! the labelled chunks join the aggregated dataset, and Nav-ACT takes gradient steps on it.
//!
//! The gradient steps run on their own thread while the envs collect, so that neither waits
//! for the other: an iteration's steps train on minibatches drawn from the data aggregated up
//! to the iteration before, and its envs drive the student those steps produced in the
//! iteration before (one iteration later than a strictly alternating schedule would).

use super::buffer::Aggregate;
use super::chunks::{ChunkLabels, Sample};
use super::learner::Learner;
use crate::config::{DistillConfig, InferenceMode, WheelConfig};
use crate::embodiment::WheeledBody;
use crate::env::VecEnv;
use crate::nn::{train_device, NavAct, Normalizer};
use crate::obs::{UnifiedLayout, UNIFIED_ACTION};
use crate::policy::expert::{action_of, command};
use crate::policy::nav_act::{unified_wheeled, NavActMeta, FORMAT};
use crate::policy::{Embodiment, Expert, NavActPolicy, Policy};
use crate::task::Outcome;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};
use std::time::Instant;

/// The action dims a wheeled body reads: (v, ω).
const WHEELED_PART: [f32; UNIFIED_ACTION] = {
    let mut p = [0.0; UNIFIED_ACTION];
    p[0] = 1.0;
    p[1] = 1.0;
    p
};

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
    /// Mean |student − expert| command over the iteration's steps, as a share of the limits.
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
    pub env: VecEnv,
    pub expert: Expert,
    pub student: NavActPolicy,
    pub learner: Learner,
    pub data: Aggregate,
    labels: ChunkLabels,
    /// Each env's last executed command as the expert's normalised action (its a_{t−1}).
    last_share: Vec<[f32; 2]>,
    rng: ChaCha8Rng,
    pub iteration: usize,
    pub env_steps: u64,
}

fn embodiment(body: &WheeledBody) -> Embodiment {
    Embodiment {
        body: body.clone(),
        ray_origin: (0.0, 0.0),
    }
}

impl Dagger {
    /// A fresh run: envs of the expert's own simulation configuration (`sim`, with the
    /// distillation's env count), a randomly initialised Nav-ACT seeded by `train.seed`.
    pub fn new(cfg: &DistillConfig, mut sim: WheelConfig, expert: Expert, mode: Mode) -> Self {
        sim.env.num_envs = cfg.dagger.num_envs;
        let env = VecEnv::training_with_cameras(&sim, cfg.camera.draw());
        let n = env.num_envs();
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
        let robots: Vec<Embodiment> = (0..n).map(|i| embodiment(env.body(i))).collect();
        student.reset(&robots, sim.env.control_dt);
        let window = cfg.nav_act.obs_frames * layout.len;
        let rng = ChaCha8Rng::seed_from_u64(cfg.train.seed);
        Dagger {
            data: Aggregate::new(
                cfg.dagger.buffer,
                window,
                cfg.nav_act.chunk * UNIFIED_ACTION,
            ),
            labels: ChunkLabels::new(n, cfg.nav_act.chunk),
            last_share: vec![[0.0; 2]; n],
            rng,
            cfg: cfg.clone(),
            mode,
            env,
            expert,
            student,
            learner,
            iteration: 0,
            env_steps: 0,
        }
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
                    env: &mut self.env,
                    expert: &mut self.expert,
                    student: &mut self.student,
                    labels: &mut self.labels,
                    data: &mut self.data,
                    last_share: &mut self.last_share,
                    rng: &mut self.rng,
                    cfg: &self.cfg,
                    mode: self.mode,
                }
                .step(beta);
                error += e;
                compared += c;
                for info in self.env.infos() {
                    level += info.level as f32;
                    if info.outcome != Outcome::Running {
                        stats.episodes += 1;
                        successes += info.success as usize;
                    }
                }
            }
            stats.env_s = t0.elapsed().as_secs_f64();
            steps.join().expect("the learner's thread does not panic")
        });
        let steps = self.cfg.dagger.steps_per_iteration * self.env.num_envs();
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
            levels: (0..self.env.num_envs())
                .map(|i| self.env.subfield(i).level)
                .collect(),
        }
    }

    /// Continues at `state`: its counters, each env on its saved level with a new body and
    /// episode, and a fresh stream of minibatch and β draws (stream `iteration` of the seed).
    pub fn restore(&mut self, state: &DistillState) {
        self.iteration = state.iteration;
        self.env_steps = state.env_steps;
        for (i, &level) in state.levels.iter().enumerate().take(self.env.num_envs()) {
            self.env.place_on_level(i, level);
            let robot = embodiment(self.env.body(i));
            self.student.restart(i, &robot);
            self.last_share[i] = [0.0; 2];
        }
        self.labels = ChunkLabels::new(self.env.num_envs(), self.cfg.nav_act.chunk);
        self.rng = ChaCha8Rng::seed_from_u64(self.cfg.train.seed);
        self.rng.set_stream(state.iteration as u64);
    }
}

/// What one collection step touches, borrowed from `Dagger` apart from its learner.
struct Collect<'a> {
    env: &'a mut VecEnv,
    expert: &'a mut Expert,
    student: &'a mut NavActPolicy,
    labels: &'a mut ChunkLabels,
    data: &'a mut Aggregate,
    last_share: &'a mut [[f32; 2]],
    rng: &'a mut ChaCha8Rng,
    cfg: &'a DistillConfig,
    mode: Mode,
}

impl Collect<'_> {
    /// One control step of every env; returns the summed student-expert command error (shares
    /// of the limits) and how many steps it covers.
    fn step(mut self, beta: f32) -> (f32, usize) {
        let n = self.env.num_envs();
        let layout = self.env.layout().clone();
        let all: Vec<usize> = (0..n).collect();
        self.student.observe(&layout, self.env.obs(), &all);
        let d = self.student.meta.layout.len;
        let newest: Vec<f32> = all
            .iter()
            .flat_map(|&i| {
                let w = self.student.window(i);
                w[w.len() - d..].to_vec()
            })
            .collect();
        self.student.meta.normalizer.update(&newest);

        let env = &self.env;
        let last = &self.last_share;
        let shares = self
            .expert
            .shares(&layout, env.obs(), &all, |i| (last[i], env.body(i)));
        let chunks = match self.mode {
            Mode::Dagger => self.student.predict(&all),
            Mode::OfflineBc => Vec::new(),
        };
        let per = self.cfg.nav_act.chunk * UNIFIED_ACTION;
        let mut commands = vec![0.0; 2 * n];
        let (mut error, mut compared) = (0.0, 0);
        for i in 0..n {
            let b = self.env.body(i);
            let limits = (b.max_lin_vel, b.max_ang_vel);
            let (ev, ew) = command(shares[i], limits, &self.expert.meta.config.policy);
            let label = unified_wheeled(ev, ew);
            let done = self
                .labels
                .push(i, self.student.window(i), &label, &WHEELED_PART);
            self.store(&done);
            let mut exec = (ev, ew);
            if self.mode == Mode::Dagger {
                let a = self
                    .student
                    .decide(i, Some(&chunks[i * per..(i + 1) * per]));
                let (sv, sw) = self.student.command(i, &a);
                error += 0.5 * ((sv - ev).abs() / limits.0 + (sw - ew).abs() / limits.1);
                compared += 1;
                if self.rng.random::<f32>() >= beta {
                    exec = (sv, sw);
                }
            }
            self.student.executed(i, &unified_wheeled(exec.0, exec.1));
            self.last_share[i] = action_of(exec, limits, &self.expert.meta.config.policy);
            commands[2 * i] = exec.0;
            commands[2 * i + 1] = exec.1;
        }
        self.env.step(&commands);
        for i in 0..n {
            if self.env.infos()[i].outcome != Outcome::Running {
                let done = self.labels.end_episode(i);
                self.store(&done);
                let robot = embodiment(self.env.body(i));
                self.student.restart(i, &robot);
                self.last_share[i] = [0.0; 2];
            }
        }
        (error, compared)
    }

    fn store(&mut self, samples: &[Sample]) {
        for s in samples {
            self.data.push(s);
        }
    }
}
