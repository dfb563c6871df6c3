//! The loop of an iterating job (PPO, DAgger) and what it shows and listens to: the progress
//! bar, Ctrl-C, `metrics.csv`, atomic checkpoints, the learning curve and the provenance file.

use super::checkpoint::{newest_complete, save_json, seal, unseal, verify};
use super::{commit, draw_curve, machine, read_columns, MetricsCsv, Panel};
use crate::error::{Error, Result};
use indicatif::{ProgressBar, ProgressStyle};
use serde::Serialize;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::Instant;

/// A flag that the first Ctrl-C sets, so the job finishes its iteration and checkpoints; a
/// second Ctrl-C exits at once. A second handler cannot be installed (tests run several jobs
/// in one process): the first one's flag then stays the only one, and that is ignored.
fn stop_flag() -> Arc<AtomicBool> {
    let stop = Arc::new(AtomicBool::new(false));
    let flag = stop.clone();
    let _ = ctrlc::set_handler(move || {
        if flag.swap(true, Ordering::SeqCst) {
            std::process::exit(130);
        }
    });
    stop
}

/// A bar over `total` iterations starting at `first`, hidden when `show` is false.
fn iteration_bar(total: usize, first: usize, show: bool) -> ProgressBar {
    let bar = if show {
        ProgressBar::new(total as u64)
    } else {
        ProgressBar::hidden()
    };
    bar.set_style(
        ProgressStyle::with_template(
            "{pos:>5}/{len} [{bar:25}] {msg} {elapsed} elapsed, ETA {eta}",
        )
        .expect("a valid template")
        .progress_chars("=> "),
    );
    bar.set_position(first as u64);
    bar
}

/// A job that advances one iteration at a time: PPO or DAgger.
pub trait Job {
    type Stats: Serialize + Default;
    /// Iterations done, counting those before a resume.
    fn done(&self) -> usize;
    fn iterate(&mut self) -> Self::Stats;
    /// The iteration's row of `metrics.csv`, and the progress bar's message.
    fn row(s: &Self::Stats, wall_s: f64) -> Vec<String>;
    fn message(s: &Self::Stats) -> String;
    /// Writes the checkpoint `stem.*`, trained by code at `commit`; returns its weights' path.
    fn save(&self, stem: &Path, last: &Self::Stats, wall_s: f64, commit: &str) -> Result<PathBuf>;
    /// The job's own fields of `provenance.json`.
    fn provenance(&self) -> serde_json::Value;
}

/// Where and how long a job runs.
pub struct JobSpec<'a> {
    pub out: &'a Path,
    pub columns: &'a [&'a str],
    /// The learning curve's panels, top to bottom.
    pub curve: &'a [Panel],
    pub iterations: usize,
    pub checkpoint_every: usize,
    /// A resumed run: the wall time of the run before.
    pub resumed_wall_s: Option<f64>,
    pub progress: bool,
}

/// Where a job ended.
#[derive(Clone, Debug)]
pub struct JobEnd<S> {
    pub checkpoint: PathBuf,
    pub last: S,
    pub wall_s: f64,
    pub interrupted: bool,
}

/// The stem and state file of the checkpoint `weights`, if it is complete (`verify`).
pub fn resumable(weights: &Path) -> Result<(PathBuf, PathBuf)> {
    let stem = weights.with_extension("");
    if !weights.exists() {
        return Err(Error::config(weights, "no such checkpoint"));
    }
    verify(&stem)?;
    Ok((stem.clone(), stem.with_extension("train.json")))
}

/// What `--resume ARG` names: the checkpoint `ARG`, or for `latest` the newest complete one in
/// `out/checkpoints` (one that a kill tore is passed over).
pub fn resume_path(arg: &Path, out: &Path) -> Result<PathBuf> {
    if arg != Path::new("latest") {
        return Ok(arg.to_path_buf());
    }
    let dir = out.join("checkpoints");
    newest_complete(&dir).ok_or_else(|| {
        Error::config(
            &dir,
            "--resume latest: no complete checkpoint here to resume from",
        )
    })
}

/// Runs `job` to `spec.iterations` into `spec.out`: `config.json`, a `metrics.csv` row per
/// iteration, checkpoints every `checkpoint_every` iterations, at the end and at Ctrl-C (each
/// `iter_N.*` and `latest.*`), the learning curve and `provenance.json`.
pub fn run_job<J: Job>(
    job: &mut J,
    config: &impl Serialize,
    spec: &JobSpec,
) -> Result<JobEnd<J::Stats>> {
    let out = spec.out;
    let dir = out.join("checkpoints");
    std::fs::create_dir_all(&dir).map_err(|e| Error::Output {
        file: out.to_path_buf(),
        message: format!("cannot create the run folder: {e}"),
    })?;
    let first = job.done();
    // The code that runs is the code at launch: read the commit now, not when saving.
    let commit = commit();
    save_json(config, &out.join("config.json"))?;
    let metrics_path = out.join("metrics.csv");
    let keep = spec.resumed_wall_s.map(|_| first);
    let mut csv = MetricsCsv::open(&metrics_path, spec.columns, keep)?;
    let stop = stop_flag();
    let bar = iteration_bar(spec.iterations, first, spec.progress);
    let wall0 = spec.resumed_wall_s.unwrap_or(0.0);
    let t0 = Instant::now();
    let mut last = J::Stats::default();
    let mut checkpoint = dir.join("latest.safetensors");
    let mut interrupted = false;
    while job.done() < spec.iterations {
        last = job.iterate();
        let wall = wall0 + t0.elapsed().as_secs_f64();
        csv.row(&J::row(&last, wall))?;
        bar.set_position(job.done() as u64);
        bar.set_message(J::message(&last));
        interrupted = stop.load(Ordering::SeqCst);
        let n = job.done();
        if n.is_multiple_of(spec.checkpoint_every) || interrupted || n == spec.iterations {
            let save = |stem: &Path| -> Result<PathBuf> {
                unseal(stem)?;
                let weights = job.save(stem, &last, wall, &commit)?;
                seal(stem, n)?;
                Ok(weights)
            };
            checkpoint = save(&dir.join(format!("iter_{n:06}")))?;
            save(&dir.join("latest"))?;
        }
        if interrupted {
            break;
        }
    }
    bar.finish();
    draw_curve(&metrics_path, spec.curve, &out.join("learning_curve.png"))?;
    let wall_s = wall0 + t0.elapsed().as_secs_f64();
    let times = read_columns(&metrics_path, &["env_s", "learner_s"])?;
    let sum = |c: &[f32]| c.iter().map(|&t| t as f64).sum::<f64>();
    let mut provenance = serde_json::json!({
        "command": std::env::args().collect::<Vec<_>>().join(" "),
        "commit": commit,
        "machine": machine(),
        "threads": rayon::current_num_threads(),
        "wall_s": wall_s,
        "env_s": sum(&times[0]),
        "learner_s": sum(&times[1]),
        "interrupted": interrupted,
        "checkpoint": checkpoint,
        "final": last,
    });
    if let (Some(p), serde_json::Value::Object(extra)) =
        (provenance.as_object_mut(), job.provenance())
    {
        p.extend(extra);
    }
    save_json(&provenance, &out.join("provenance.json"))?;
    Ok(JobEnd {
        checkpoint,
        last,
        wall_s,
        interrupted,
    })
}
