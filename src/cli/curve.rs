//! `xnav curve --run runs/NAME [--out FILE.png]`: redraws a run's learning curve from its
//! `metrics.csv` (the picture a run draws when it ends), with the panels of its kind: PPO's
//! for `train-expert`, DAgger's for `distill`, told apart by the columns.

use std::path::PathBuf;
use xnav::error::Error;
use xnav::run::{draw_curve, read_header};

#[derive(clap::Args)]
pub struct Args {
    /// The run folder (or its `metrics.csv`).
    #[arg(long, value_name = "DIR")]
    run: PathBuf,
    /// Where to draw (default: `learning_curve.png` in the run folder).
    #[arg(long, value_name = "FILE.png")]
    out: Option<PathBuf>,
}

pub fn run(args: Args) -> anyhow::Result<()> {
    let metrics = if args.run.is_dir() {
        args.run.join("metrics.csv")
    } else {
        args.run.clone()
    };
    let header = read_header(&metrics)?;
    let has = |c: &str| header.iter().any(|h| h == c);
    let panels: &[_] = if has("entropy") {
        &xnav::rl::CURVE
    } else if has("action_error") {
        &xnav::distill::CURVE
    } else {
        return Err(Error::config(
            &metrics,
            "not a metrics.csv of train-expert (no `entropy` column) or of distill (no `action_error`)",
        )
        .into());
    };
    let out = args.out.unwrap_or_else(|| {
        metrics
            .parent()
            .unwrap_or(std::path::Path::new("."))
            .join("learning_curve.png")
    });
    draw_curve(&metrics, panels, &out)?;
    println!("wrote {}", out.display());
    Ok(())
}
