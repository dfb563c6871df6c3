//! `xnav train-expert` end to end on a tiny configuration: the run folder it writes, resuming
//! from its checkpoint, and one-line errors for bad inputs.

mod common;

use common::xnav;
use std::path::{Path, PathBuf};

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("xnav-train-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The shipped configuration shrunk to a few small envs and a tiny network.
fn tiny_config(dir: &Path) -> String {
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

fn metric_rows(run: &Path) -> Vec<String> {
    let text = std::fs::read_to_string(run.join("metrics.csv")).unwrap();
    text.lines().skip(1).map(str::to_string).collect()
}

#[test]
fn a_run_writes_its_folder_and_resumes_from_its_checkpoint() {
    let dir = scratch("run");
    let cfg = tiny_config(&dir);
    let run = dir.join("run");
    let run_s = run.to_string_lossy().into_owned();
    let (code, out, err) = xnav(&[
        "train-expert",
        "--config",
        &cfg,
        "--out",
        &run_s,
        "--iterations",
        "2",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("done after 2 iterations"), "{out}");
    for f in [
        "metrics.csv",
        "config.json",
        "learning_curve.png",
        "checkpoints/iter_000002.safetensors",
        "checkpoints/iter_000002.json",
        "checkpoints/latest.safetensors",
        "provenance.json",
    ] {
        assert!(run.join(f).exists(), "{f} missing");
    }
    assert_eq!(metric_rows(&run).len(), 2);
    assert!(!dir.join("run/checkpoints/latest.safetensors.tmp").exists());

    let ckpt = run.join("checkpoints/iter_000002.safetensors");
    let (code, out, err) = xnav(&[
        "train-expert",
        "--config",
        &cfg,
        "--out",
        &run_s,
        "--iterations",
        "3",
        "--resume",
        &ckpt.to_string_lossy(),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("done after 3 iterations"), "{out}");
    let rows = metric_rows(&run);
    assert_eq!(rows.len(), 3, "{rows:?}");
    assert!(rows[2].starts_with("3,"), "{rows:?}");

    // The checkpoint drives `xnav eval`.
    let (code, out, err) = xnav(&[
        "eval",
        "--config",
        &cfg,
        "--policy",
        &run.join("checkpoints/latest.safetensors").to_string_lossy(),
        "--trials",
        "4",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("on jackal: 4 trials"), "{out}");
}

#[test]
fn bad_inputs_get_one_line_and_status_2() {
    let dir = scratch("bad");
    let cfg = tiny_config(&dir);
    let not_ckpt = dir.join("notes.safetensors");
    std::fs::write(&not_ckpt, "not weights").unwrap();
    std::fs::write(dir.join("notes.json"), "{}").unwrap();
    let lone = dir.join("lone.safetensors");
    std::fs::write(&lone, "not weights").unwrap();
    let cases: Vec<(Vec<String>, String)> = vec![
        (
            vec![
                "train-expert".into(),
                "--config".into(),
                cfg.clone(),
                "--out".into(),
                dir.join("never").to_string_lossy().into(),
                "--resume".into(),
                "no/such.safetensors".into(),
            ],
            "no/such.safetensors".into(),
        ),
        (
            vec![
                "train-expert".into(),
                "--config".into(),
                "no/such.toml".into(),
                "--out".into(),
                dir.join("never").to_string_lossy().into(),
            ],
            "no/such.toml".into(),
        ),
        (
            vec![
                "eval".into(),
                "--policy".into(),
                not_ckpt.to_string_lossy().into(),
                "--trials".into(),
                "1".into(),
            ],
            "notes.json".into(),
        ),
        (
            vec![
                "eval".into(),
                "--policy".into(),
                lone.to_string_lossy().into(),
                "--trials".into(),
                "1".into(),
            ],
            "lone".into(),
        ),
    ];
    for (args, named) in cases {
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let (code, _, err) = xnav(&args);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert_eq!(err.trim_end().lines().count(), 1, "{args:?}: {err}");
        assert!(
            err.contains(&named) && !err.contains("panicked"),
            "{args:?}: {err}"
        );
    }
}
