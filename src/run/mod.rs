//! What every long job shares: checkpoints written atomically, `metrics.csv`, the progress
//! bar and the learning-curve picture.

pub mod checkpoint;
mod curve;
mod metrics;

pub use curve::draw_curve;
pub use metrics::MetricsCsv;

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
