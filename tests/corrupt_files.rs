//! Corrupt and foreign files: a truncated or random `.safetensors`, metadata that does not match
//! its weights (other sizes, another format's file, no checkpoint's metadata at all), and a
//! checkpoint of another observation layout get exit status 2 and one line naming the file and
//! what is wrong, from `eval --policy`, `distill` (its experts) and `--resume`; never a panic.

mod common;

use common::{tiny_expert_config, xnav};
use serde_json::Value;
use std::path::{Path, PathBuf};

const ROOT: &str = env!("CARGO_MANIFEST_DIR");

fn scratch(name: &str) -> PathBuf {
    common::scratch("corrupt", name)
}

fn shipped(file: &str) -> Vec<u8> {
    std::fs::read(Path::new(ROOT).join("assets/policies").join(file)).unwrap()
}

fn shipped_meta(file: &str) -> Value {
    serde_json::from_slice(&shipped(file)).unwrap()
}

/// Writes the checkpoint `dir/NAME.safetensors` with `weights` and, when given, `NAME.json`.
fn checkpoint(dir: &Path, name: &str, weights: &[u8], meta: Option<Vec<u8>>) -> PathBuf {
    let path = dir.join(format!("{name}.safetensors"));
    std::fs::write(&path, weights).unwrap();
    if let Some(meta) = meta {
        std::fs::write(path.with_extension("json"), meta).unwrap();
    }
    path
}

fn text(v: &Value) -> Option<Vec<u8>> {
    Some(v.to_string().into_bytes())
}

/// Bytes from a fixed linear congruential stream: random-looking, the same every run.
fn noise(n: usize) -> Vec<u8> {
    let mut x: u64 = 0x9E37_79B9_7F4A_7C15;
    (0..n)
        .map(|_| {
            x = x
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            (x >> 56) as u8
        })
        .collect()
}

/// Words of which a message must hold one.
type Words = &'static [&'static str];

/// A checkpoint's name, weights, metadata (when it has one) and the words of its message.
type Case<'a> = (&'a str, &'a [u8], Option<Vec<u8>>, Words);

/// The corrupt and foreign checkpoints, each with words of which its message must contain one,
/// besides the file's name.
fn bad_checkpoints(dir: &Path) -> Vec<(PathBuf, Words)> {
    let weights = shipped("wheel_expert.safetensors");
    let meta = shipped_meta("wheel_expert.json");
    let mut wider = meta.clone();
    wider["config"]["policy"]["actor_hidden"] = serde_json::json!([64, 32, 64]);
    let mut short_normaliser = meta.clone();
    let mean = short_normaliser["normalizer"]["mean"]
        .as_array()
        .unwrap()
        .clone();
    short_normaliser["normalizer"]["mean"] = Value::Array(mean[..mean.len() - 3].to_vec());
    let mut other_scan = meta.clone();
    other_scan["config"]["sensors"]["height_scan"]["length"] = serde_json::json!(2.0);
    let run_config = shipped_meta("wheel_expert.json")["config"].clone();
    let w = &weights[..];
    let cases: [Case; 10] = [
        ("truncated", &w[..w.len() / 2], text(&meta), &["weights"]),
        ("random", &noise(4096), text(&meta), &["weights"]),
        ("empty", &[], text(&meta), &["weights"]),
        ("wider", w, text(&wider), &["shape"]),
        (
            "short_normaliser",
            w,
            text(&short_normaliser),
            &["normaliser"],
        ),
        ("other_scan", w, text(&other_scan), &["layout"]),
        // Nav-ACT's metadata: eval reads it as Nav-ACT's and finds no Nav-ACT weights in an
        // expert's file; distill wants an expert's metadata.
        (
            "navact_meta",
            w,
            text(&shipped_meta("xnav.json")),
            &["weights", "metadata"],
        ),
        ("run_config", w, text(&run_config), &["metadata"]),
        ("no_meta", w, None, &["metadata"]),
        ("json_garbage", w, Some(noise(300)), &["UTF-8"]),
    ];
    cases
        .into_iter()
        .map(|(name, w, m, word)| (checkpoint(dir, name, w, m), word))
        .collect()
}

fn assert_one_line(what: &str, (code, _, err): (i32, String, String), file: &Path, words: &[&str]) {
    assert_eq!(code, 2, "{what}: status {code}: {err}");
    assert_eq!(
        err.trim_end().lines().count(),
        1,
        "{what}: not one line: {err}"
    );
    assert!(!err.contains("panicked"), "{what}: {err}");
    assert!(err.len() < 300, "{what}: a line too long to read: {err}");
    let stem = file.file_stem().unwrap().to_string_lossy();
    assert!(err.contains(&*stem), "{what}: the file is not named: {err}");
    assert!(
        words.iter().any(|w| err.contains(w)),
        "{what}: none of {words:?} in: {err}"
    );
}

#[test]
fn eval_refuses_corrupt_and_foreign_checkpoints_in_one_line() {
    let dir = scratch("eval");
    for (path, word) in bad_checkpoints(&dir) {
        let out = xnav(&["eval", "--policy", &path.to_string_lossy(), "--trials", "1"]);
        assert_one_line("eval", out, &path, word);
    }
}

#[test]
fn distill_refuses_corrupt_and_foreign_experts_in_one_line() {
    let dir = scratch("distill");
    let shipped_cfg =
        std::fs::read_to_string(Path::new(ROOT).join("configs/distill.toml")).unwrap();
    for (path, word) in bad_checkpoints(&dir) {
        let cfg = dir.join("distill.toml");
        let text =
            shipped_cfg.replace("\"wheel-expert\"", &format!("{:?}", path.to_string_lossy()));
        assert_ne!(
            text, shipped_cfg,
            "the shipped config names the expert `wheel-expert`"
        );
        std::fs::write(&cfg, text).unwrap();
        let out = xnav(&[
            "distill",
            "--config",
            &cfg.to_string_lossy(),
            "--out",
            &dir.join("never").to_string_lossy(),
        ]);
        assert_one_line("distill", out, &path, word);
    }
}

#[test]
fn resume_refuses_a_corrupt_checkpoint_and_one_of_another_layout_in_one_line() {
    let dir = scratch("resume");
    let cfg = tiny_expert_config(&dir);
    let run = dir.join("run");
    let run_arg = run.to_string_lossy().into_owned();
    let train = |cfg: &str, resume: &Path| {
        xnav(&[
            "train-expert",
            "--config",
            cfg,
            "--out",
            &run_arg,
            "--iterations",
            "4",
            "--resume",
            &resume.to_string_lossy(),
        ])
    };
    let (code, _, err) = xnav(&[
        "train-expert",
        "--config",
        &cfg,
        "--out",
        &run_arg,
        "--iterations",
        "2",
    ]);
    assert_eq!(code, 0, "{err}");
    let latest = run.join("checkpoints/latest.safetensors");

    // Another observation layout: the same run resumed with a smaller height scan.
    let text = std::fs::read_to_string(&cfg).unwrap();
    let smaller = dir.join("smaller_scan.toml");
    let edited = text.replacen("length = 4.0", "length = 2.0", 1);
    assert_ne!(edited, text, "the tiny config's height scan is 4 m long");
    std::fs::write(&smaller, edited).unwrap();
    assert_one_line(
        "resume, other layout",
        train(&smaller.to_string_lossy(), &latest),
        &latest,
        &["layout"],
    );

    // Torn: the weights cut short after the checkpoint was sealed.
    let weights = std::fs::read(&latest).unwrap();
    std::fs::write(&latest, &weights[..weights.len() / 2]).unwrap();
    assert_one_line(
        "resume, truncated",
        train(&cfg, &latest),
        &latest,
        &["torn"],
    );

    // Random bytes in place of the optimiser's state, the manifest rewritten to match them,
    // as a copy from another tool might arrive.
    std::fs::write(&latest, &weights).unwrap();
    let optim = latest.with_extension("optim.bpk");
    std::fs::write(&optim, noise(2048)).unwrap();
    let manifest = latest.with_extension("manifest.json");
    std::fs::remove_file(&manifest).unwrap();
    xnav::run::checkpoint::seal(&latest.with_extension(""), 2).unwrap();
    assert_one_line(
        "resume, random optimiser",
        train(&cfg, &latest),
        &optim,
        &["resume"],
    );
}
