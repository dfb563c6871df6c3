//! `xnav preview --config configs/wheel.toml --out preview.png`

use super::{wheel_config, ConfigArg};
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    config: ConfigArg,
    /// Where to write the PNG picture.
    #[arg(long, default_value = "preview.png")]
    out: PathBuf,
}

pub fn run(args: Args) -> anyhow::Result<()> {
    let cfg = wheel_config(args.config.config.as_deref())?;
    xnav::preview::draw(&cfg, &args.out)?;
    println!("wrote {}", args.out.display());
    Ok(())
}
