//! `xnav distill` end to end on a tiny configuration (the run folder, resuming, evaluating its
//! checkpoint, one-line errors for bad inputs), and Nav-ACT's save → load.

mod common;

use common::xnav;
use std::path::{Path, PathBuf};
use xnav::config::DistillConfig;
use xnav::embodiment::named;
use xnav::nn::{device, NavAct, Normalizer};
use xnav::obs::{SensorLayout, UnifiedLayout};
use xnav::policy::nav_act::{NavActMeta, FORMAT};
use xnav::policy::{Embodiment, NavActPolicy, Policy};
use xnav::run::checkpoint::{save_json, save_weights};

fn scratch(name: &str) -> PathBuf {
    common::scratch("distill", name)
}

/// The shipped configuration with a tiny Nav-ACT, few envs and small batches; `edit` may
/// replace more keys.
fn tiny_config(dir: &Path, edit: &[(&str, &str)]) -> String {
    let shipped =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/configs/distill.toml"))
            .unwrap();
    let mut keys = vec![
        ("d_model", "16"),
        ("d_ff", "32"),
        ("heads", "2"),
        ("layers", "1"),
        ("num_envs", "6"),
        ("steps_per_iteration", "8"),
        ("batch", "16"),
        ("updates_per_iteration", "2"),
        ("buffer", "500"),
        ("beta_iterations", "2"),
        ("checkpoint_every", "2"),
    ];
    keys.extend_from_slice(edit);
    let mut text = String::new();
    for line in shipped.lines() {
        let key = line.split('=').next().unwrap_or("").trim();
        match keys.iter().rev().find(|(k, _)| *k == key) {
            Some((k, v)) => text.push_str(&format!("{k} = {v}")),
            None => text.push_str(line),
        }
        text.push('\n');
    }
    let path = dir.join("tiny.toml");
    std::fs::write(&path, text).unwrap();
    path.to_string_lossy().into_owned()
}

/// `xnav distill --config cfg --out out --iterations n` and `more`: exit code, stdout, stderr.
fn distill(cfg: &str, out: &Path, iterations: &str, more: &[&str]) -> (i32, String, String) {
    let out = out.to_string_lossy();
    let mut args = vec![
        "distill",
        "--config",
        cfg,
        "--out",
        &out,
        "--iterations",
        iterations,
    ];
    args.extend_from_slice(more);
    xnav(&args)
}

#[test]
fn a_run_writes_its_folder_resumes_and_its_checkpoint_drives() {
    let dir = scratch("run");
    let cfg = tiny_config(&dir, &[]);
    let run = dir.join("run");
    let (code, out, err) = distill(&cfg, &run, "2", &[]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("done after 2 iterations"), "{out}");
    for f in [
        "metrics.csv",
        "config.json",
        "learning_curve.png",
        "provenance.json",
        "checkpoints/iter_000002.safetensors",
        "checkpoints/iter_000002.json",
        "checkpoints/latest.state.bpk",
        "checkpoints/latest.optim.bpk",
        "checkpoints/latest.train.json",
    ] {
        assert!(run.join(f).exists(), "{f} is missing");
    }
    let ckpt = run.join("checkpoints/latest.safetensors");
    let ckpt_s = ckpt.to_string_lossy().into_owned();
    let (code, out, err) = distill(&cfg, &run, "3", &["--resume", &ckpt_s]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("done after 3 iterations"), "{out}");
    let rows = std::fs::read_to_string(run.join("metrics.csv")).unwrap();
    let firsts: Vec<&str> = rows
        .lines()
        .skip(1)
        .map(|l| l.split(',').next().unwrap())
        .collect();
    assert_eq!(firsts, vec!["1", "2", "3"]);

    for inference in ["te", "first", "chunk"] {
        let (code, out, err) = xnav(&[
            "eval",
            "--robot",
            "jackal",
            "--policy",
            &ckpt_s,
            "--trials",
            "2",
            "--rays",
            "fast",
            "--inference",
            inference,
        ]);
        assert_eq!(code, 0, "{err}");
        assert!(out.contains("latest on jackal: 2 trials, SR"), "{out}");
    }
}

/// Multi-expert DAgger over wheels and the small quadrupeds: the student drives both kinds,
/// and a resumed run keeps every env of both (a run resumed with other env counts is refused).
#[test]
fn a_run_with_quadrupeds_distils_both_kinds_and_resumes() {
    let dir = scratch("legs");
    let cfg = tiny_config(
        &dir,
        &[
            ("quadruped_small", "\"quad-expert\""),
            ("quadruped_envs", "3"),
        ],
    );
    let run = dir.join("run");
    let (code, out, err) = distill(&cfg, &run, "2", &[]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("done after 2 iterations"), "{out}");
    let state = std::fs::read_to_string(run.join("checkpoints/latest.train.json")).unwrap();
    let state: serde_json::Value = serde_json::from_str(&state).unwrap();
    assert_eq!(state["levels"].as_array().unwrap().len(), 6 + 3);
    let prov = std::fs::read_to_string(run.join("provenance.json")).unwrap();
    assert!(
        prov.contains("\"quadruped_small\": \"quad-expert\""),
        "{prov}"
    );

    let ckpt = run.join("checkpoints/latest.safetensors");
    let (code, out, err) = distill(&cfg, &run, "3", &["--resume", &ckpt.to_string_lossy()]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("done after 3 iterations"), "{out}");
    let state = std::fs::read_to_string(run.join("checkpoints/latest.train.json")).unwrap();
    let state: serde_json::Value = serde_json::from_str(&state).unwrap();
    assert_eq!(state["iteration"], 3);
    assert_eq!(state["levels"].as_array().unwrap().len(), 6 + 3);

    let fewer = tiny_config(
        &dir,
        &[
            ("quadruped_small", "\"quad-expert\""),
            ("quadruped_envs", "2"),
        ],
    );
    let (code, _, err) = distill(&fewer, &run, "4", &["--resume", &ckpt.to_string_lossy()]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("it saved 9 envs, this configuration drives 8"),
        "{err}"
    );
}

/// Quadrupeds alone (`wheeled = ""`): their labels fill the dataset and the chunk loss.
#[test]
fn a_run_of_quadrupeds_alone_learns_from_their_expert() {
    let dir = scratch("legs_alone");
    let cfg = tiny_config(
        &dir,
        &[
            ("quadruped_small", "\"quad-expert\""),
            ("quadruped_envs", "4"),
        ],
    );
    let text = std::fs::read_to_string(&cfg).unwrap();
    let text = text.replacen("wheeled = \"wheel-expert\"", "wheeled = \"\"", 1);
    std::fs::write(&cfg, text).unwrap();
    let run = dir.join("run");
    let (code, out, err) = distill(&cfg, &run, "2", &[]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("done after 2 iterations"), "{out}");
    let rows = std::fs::read_to_string(run.join("metrics.csv")).unwrap();
    let second: Vec<&str> = rows.lines().nth(2).unwrap().split(',').collect();
    let (loss, samples): (f32, usize) = (second[3].parse().unwrap(), second[8].parse().unwrap());
    // 4 envs x 2 iterations of 8 steps, less the chunks of 6 still open at the end.
    assert!(samples >= 4 * (16 - 6), "{samples}");
    assert!(loss.is_finite() && loss > 0.0, "{loss}");
}

#[test]
fn a_quadruped_expert_of_the_wrong_class_is_refused() {
    let dir = scratch("wrong_class");
    let large = xnav::policy::expert_path(xnav::config::SizeClass::Large);
    let cfg = tiny_config(
        &dir,
        &[
            ("quadruped_small", &format!("{:?}", large.to_string_lossy())),
            ("quadruped_envs", "2"),
        ],
    );
    let (code, _, err) = distill(&cfg, &dir.join("run"), "1", &[]);
    assert_eq!(code, 2, "{err}");
    assert_eq!(err.trim().lines().count(), 1, "{err}");
    assert!(err.contains("experts.quadruped_small"), "{err}");
}

#[test]
fn offline_bc_runs_with_the_expert_driving() {
    let dir = scratch("bc");
    let cfg = tiny_config(&dir, &[]);
    let (code, out, err) = distill(&cfg, &dir.join("run"), "1", &["--mode", "offline-bc"]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("done after 1 iterations"), "{out}");
    let prov = std::fs::read_to_string(dir.join("run/provenance.json")).unwrap();
    assert!(prov.contains("\"mode\": \"offline-bc\""), "{prov}");
}

#[test]
fn bad_inputs_exit_2_with_one_line() {
    let dir = scratch("bad");
    let heads = tiny_config(&scratch("bad-heads"), &[("heads", "3")]);
    let expert = tiny_config(&dir, &[]);
    let text = std::fs::read_to_string(&expert).unwrap();
    std::fs::write(
        &expert,
        text.replace("\"wheel-expert\"", "\"/no/such.safetensors\""),
    )
    .unwrap();
    let cases = [
        (heads, "nav_act.heads"),
        (expert, "no such checkpoint"),
        ("/no/such/distill.toml".to_string(), "/no/such/distill.toml"),
    ];
    for (cfg, expected) in cases {
        let (code, _, err) = xnav(&["distill", "--config", &cfg, "--out", "/tmp/unused"]);
        assert_eq!(code, 2, "{err}");
        assert_eq!(err.trim().lines().count(), 1, "{err}");
        assert!(err.contains(expected), "{err}");
    }
    let cfg = tiny_config(&dir, &[]);
    let (code, _, err) = xnav(&[
        "distill",
        "--config",
        &cfg,
        "--resume",
        "/no/such.safetensors",
        "--out",
        "/tmp/unused",
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("no such checkpoint"), "{err}");
}

#[test]
fn save_then_load_gives_identical_actions() {
    let dir = scratch("save");
    let mut cfg = DistillConfig::shipped();
    cfg.nav_act.d_model = 32;
    cfg.nav_act.d_ff = 64;
    let layout = UnifiedLayout::new(cfg.nav_act.history);
    let mut normalizer = Normalizer::new(layout.len);
    normalizer.update(
        &(0..3 * layout.len)
            .map(|i| (i % 17) as f32)
            .collect::<Vec<_>>(),
    );
    let meta = NavActMeta {
        format: FORMAT.into(),
        config: cfg.clone(),
        layout: layout.clone(),
        normalizer,
        iteration: 1,
        commit: "test".into(),
        metrics: serde_json::Value::Null,
    };
    let model = NavAct::new(layout.len, &cfg.nav_act, &device());
    let path = dir.join("student.safetensors");
    save_weights(&model, &path).unwrap();
    save_json(&meta, &path.with_extension("json")).unwrap();
    let mut a = NavActPolicy::new(model, meta, "a".into());
    let mut b = NavActPolicy::load(&path).unwrap();

    let robot = named("jackal").unwrap();
    let robots = vec![
        Embodiment {
            body: robot.body.clone(),
            ray_origin: (0.2, 0.0),
            walked: false,
        };
        2
    ];
    let sensors = SensorLayout::wheeled(4);
    a.reset(&robots, 0.02);
    b.reset(&robots, 0.02);
    for step in 0..8 {
        let obs: Vec<f32> = (0..2 * sensors.len)
            .map(|i| ((i + 7 * step) as f32 * 0.37).sin() + 1.0)
            .collect();
        let (mut x, mut y) = (vec![0.0; 4], vec![0.0; 4]);
        a.act(&sensors, &obs, &[true, true], &mut x);
        b.act(&sensors, &obs, &[true, true], &mut y);
        assert_eq!(x, y, "step {step}");
    }
}

#[test]
fn the_paper_configuration_keeps_the_paper_sizes() {
    let path = Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/configs/paper/distill.toml"
    ));
    let paper: DistillConfig = xnav::config::load(path).unwrap();
    let n = &paper.nav_act;
    assert_eq!(
        (
            n.d_model,
            n.heads,
            n.layers,
            n.obs_frames,
            n.chunk,
            n.history
        ),
        (256, 4, 2, 4, 6, 5)
    );
    assert_eq!(paper.dagger.learning_rate, 1e-4);
    assert_eq!(paper.dagger.weight_decay, 1e-3);
    let shipped = DistillConfig::shipped();
    assert_eq!(
        (
            shipped.nav_act.obs_frames,
            shipped.nav_act.chunk,
            shipped.nav_act.history
        ),
        (4, 6, 5)
    );
}
