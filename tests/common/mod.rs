//! What the command-line tests share.

use std::path::{Path, PathBuf};
use std::process::Command;

/// Runs the `xnav` binary with `args`: its exit status, stdout and stderr.
#[allow(dead_code)] // used by the command-line tests, not by every test crate
pub fn xnav(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_xnav"))
        .args(args)
        .output()
        .unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8(out.stdout).unwrap(),
        String::from_utf8(out.stderr).unwrap(),
    )
}

/// The shipped configuration shrunk to a few small envs and a tiny network.
#[allow(dead_code)] // used by the train-expert tests, not by every test crate
pub fn tiny_expert_config(dir: &Path) -> String {
    let shipped =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/configs/wheel.toml"))
            .unwrap();
    let mut text = String::new();
    for line in shipped.lines() {
        let key = line.split('=').next().unwrap_or("").trim();
        let replaced = match key {
            "num_envs" => "num_envs = 8",
            "cols" => "cols = 2",
            "steps_per_env" => "steps_per_env = 8",
            "minibatches" => "minibatches = 2",
            "epochs" => "epochs = 1",
            "actor_hidden" => "actor_hidden = [16]",
            "critic_hidden" => "critic_hidden = [16]",
            "checkpoint_every" => "checkpoint_every = 2",
            _ => line,
        };
        text.push_str(replaced);
        text.push('\n');
    }
    let path = dir.join("tiny.toml");
    std::fs::write(&path, text).unwrap();
    path.to_string_lossy().into_owned()
}

/// A fresh scratch folder `xnav-KIND-PID-NAME` under the temporary directory.
#[allow(dead_code)] // used by the tests that write files, not by every test crate
pub fn scratch(kind: &str, name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("xnav-{kind}-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}
