//! `xnav export --policy NAME|CHECKPOINT --out DIR`: the policy's network as ONNX with its
//! JSON contract (`export`), for ONNX runtimes on a robot.

use std::path::PathBuf;

#[derive(clap::Args)]
pub struct Args {
    /// The policy: xnav (Nav-ACT), wheel-expert, or a checkpoint's .safetensors (Nav-ACT, a
    /// wheeled expert or a quadruped policy).
    #[arg(long, default_value = "xnav")]
    policy: String,
    /// The folder to write NAME.onnx and NAME.contract.json into.
    #[arg(long, value_name = "DIR", default_value = "export")]
    out: PathBuf,
}

pub fn run(args: Args) -> anyhow::Result<()> {
    let done = xnav::export::export(&args.policy, &args.out)?;
    println!(
        "wrote {} ({:.1} MB) and {}",
        done.onnx.display(),
        done.bytes as f64 / 1e6,
        done.contract.display()
    );
    Ok(())
}
