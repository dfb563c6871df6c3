//! What every long job shares: checkpoints written atomically, `metrics.csv`, the progress
//! bar and the learning-curve picture.

pub mod checkpoint;
mod curve;
mod job;
mod metrics;

pub use curve::{draw_curve, Panel, LEVEL_PANEL, SUCCESS_PANEL};
pub use job::{resumable, resume_path, run_job, Job, JobEnd, JobSpec};
pub use metrics::{read_columns, read_header, MetricsCsv};

/// This machine in words: CPU model, logical cores, memory (from /proc on Linux).
pub fn machine() -> String {
    let read = |p: &str| std::fs::read_to_string(p).unwrap_or_default();
    let cpuinfo = read("/proc/cpuinfo");
    let model = cpuinfo
        .lines()
        .find(|l| l.starts_with("model name"))
        .and_then(|l| l.split(':').nth(1))
        .map_or("unknown CPU".to_string(), |m| m.trim().to_string());
    let cores = std::thread::available_parallelism().map_or(0, |n| n.get());
    let mem_gib = read("/proc/meminfo")
        .lines()
        .find(|l| l.starts_with("MemTotal:"))
        .and_then(|l| l.split_whitespace().nth(1))
        .and_then(|k| k.parse::<f64>().ok())
        .map_or(f64::NAN, |k| k / 1024.0 / 1024.0);
    format!("{model}, {cores} logical cores, {mem_gib:.0} GiB")
}

/// The commit this binary's source is at, from `git` in the working directory, with `-dirty`
/// when the tree has changes; `unknown` outside a checkout.
pub fn commit() -> String {
    let git = |args: &[&str]| {
        std::process::Command::new("git")
            .args(args)
            .output()
            .ok()
            .filter(|o| o.status.success())
            .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
    };
    match git(&["rev-parse", "--short=12", "HEAD"]) {
        Some(hash) => {
            let dirty = git(&["status", "--porcelain", "--untracked-files=no"])
                .is_some_and(|s| !s.is_empty());
            if dirty {
                format!("{hash}-dirty")
            } else {
                hash
            }
        }
        None => "unknown".into(),
    }
}
