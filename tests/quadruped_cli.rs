//! The quadruped commands: `xnav bench sim --robot quadruped`, `xnav preview --quadruped`,
//! `xnav preview --robot NAME --side`, `xnav robots` and `xnav eval --policy quad-expert`, and
//! their one-line errors.

mod common;

use common::xnav;
use std::path::PathBuf;

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("xnav-quad-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

fn one_line_error(stderr: &str, must: &[&str]) {
    assert_eq!(stderr.trim_end().lines().count(), 1, "{stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    for m in must {
        assert!(stderr.contains(m), "`{m}` missing from: {stderr}");
    }
}

#[test]
fn bench_sim_steps_quadrupeds_on_rough_ground_and_reports_json() {
    let (code, out, err) = xnav(&[
        "bench",
        "sim",
        "--robot",
        "quadruped",
        "--terrain",
        "rough",
        "--envs",
        "8",
        "--steps",
        "5",
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let r: serde_json::Value = serde_json::from_str(out.trim()).unwrap();
    assert_eq!(r["terrain"], "rough");
    assert_eq!(r["robot"], "random-quadruped-small");
    assert_eq!(r["env_steps"], 40);
    assert_eq!(r["physics_substeps"], 4);
    assert_eq!(r["rays"], "fast");
    assert_eq!(r["height_scan_points"], 187);
    assert_eq!(r["blowups"], 0);
    assert!(r["env_steps_per_s"].as_f64().unwrap() > 0.0);
}

#[test]
fn bench_sim_flags_for_one_robot_kind_are_refused_for_the_other() {
    let (code, _, err) = xnav(&["bench", "sim", "--terrain", "rough", "--envs", "1"]);
    assert_eq!(code, 2);
    one_line_error(&err, &["--terrain", "--robot quadruped"]);
    let (code, _, err) = xnav(&["bench", "sim", "--robot", "quadruped", "--camera"]);
    assert_eq!(code, 2);
    one_line_error(&err, &["--camera"]);
}

#[test]
fn preview_draws_the_terrains_and_a_named_body_from_the_side() {
    for args in [
        vec!["preview", "--quadruped"],
        vec!["preview", "--robot", "anymal_b", "--side"],
    ] {
        let out = scratch(&format!("{}.png", args.len()));
        let mut full = args.clone();
        full.extend(["--out", out.to_str().unwrap()]);
        let (code, _, err) = xnav(&full);
        assert_eq!(code, 0, "{args:?}: {err}");
        let png = std::fs::read(&out).unwrap();
        assert_eq!(&png[1..4], b"PNG", "{args:?}");
    }
    let (code, _, err) = xnav(&["preview", "--robot", "spot", "--side"]);
    assert_eq!(code, 2);
    one_line_error(&err, &["spot", "go2, a1, anymal_b"]);
}

#[test]
fn a_bad_quadruped_config_names_its_file_and_key() {
    let shipped = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/configs/quadruped.toml"
    ))
    .unwrap();
    let bad = shipped.replacen("kp = 30.0", "kp = 0.0", 1);
    assert_ne!(bad, shipped);
    let path = scratch("bad.toml");
    std::fs::write(&path, bad).unwrap();
    let (code, _, err) = xnav(&["preview", "--quadruped", "--config", path.to_str().unwrap()]);
    assert_eq!(code, 2);
    one_line_error(&err, &[path.to_str().unwrap(), "small.kp = 0.0", "0.1"]);
}

/// A bad locomotion key is refused by its key before anything is written: the knees' margin,
/// which divides their clearance, at zero, and a heading range past ±π.
#[test]
fn bad_locomotion_keys_are_refused_by_their_key() {
    let shipped = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/configs/quad_loco_small.toml"
    ))
    .unwrap();
    for (name, from, to, must_name) in [
        (
            "knee",
            "\n[curriculum]",
            "\n[reward.knee_clearance]\nweight = -2.0\nheight = 0.0\n\n[curriculum]",
            ["reward.knee_clearance.height = 0.0", "0.01"],
        ),
        (
            "heading",
            "\nheading = [-3.14159, 3.14159]",
            "\nheading = [-4.0, 0.0]",
            ["command.heading = [-4.0, 0.0]", "3.14159"],
        ),
    ] {
        let bad = shipped.replacen(from, to, 1);
        assert_ne!(bad, shipped, "{name}");
        let path = scratch(&format!("{name}.toml"));
        std::fs::write(&path, bad).unwrap();
        let out = scratch(&format!("{name}_run"));
        let (code, _, err) = xnav(&[
            "train-expert",
            "--config",
            path.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--iterations",
            "1",
            "--num-envs",
            "2",
        ]);
        assert_eq!(code, 2, "{name}: {err}");
        one_line_error(&err, &must_name);
        assert!(!out.join("checkpoints").exists(), "{name}");
    }
}

#[test]
fn robots_lists_the_named_quadrupeds() {
    let (code, out, err) = xnav(&["robots"]);
    assert_eq!(code, 0, "{err}");
    for line in [
        "go2             quadruped FE     15.02",
        "a1              quadruped FE     12.45",
        "anymal_b        quadruped FEBK   30.62",
    ] {
        assert!(out.contains(line), "`{line}` missing from:\n{out}");
    }
}

/// `--policy quad-expert` runs the shipped expert of each robot's size class: the small one
/// on A1, the large one on ANYmal B, in one command.
#[test]
fn quad_expert_runs_the_shipped_expert_of_each_size_class() {
    let (code, out, err) = xnav(&[
        "eval",
        "--robot",
        "a1,anymal_b",
        "--policy",
        "quad-expert",
        "--trials",
        "2",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("quad-expert on a1: 2 trials"), "{out}");
    assert!(out.contains("quad-expert on anymal_b: 2 trials"), "{out}");
    assert!(out.contains("per terrain kind"), "{out}");
}

/// Random bodies of a class come with both leg layouts on both halves of the protocol
/// (obstacle fields and hard terrains), and each trial names its body's layout, mass and
/// standing height. (Alternated by the trial's parity, the layouts met one half each: the
/// protocol's layouts alternate the same way.) Its reference speed is within the gait's.
#[test]
fn random_bodies_meet_every_kind_of_layout_with_both_leg_layouts() {
    let json = scratch("random.json");
    let (code, _, err) = xnav(&[
        "eval",
        "--robot",
        "random-quadruped-small",
        "--policy",
        "quad-expert",
        "--trials",
        "24",
        "--json",
        json.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let trials = report["results"][0]["trial_results"].as_array().unwrap();
    assert_eq!(trials.len(), 24);
    let mut met = std::collections::BTreeSet::new();
    for t in trials {
        let body = &t["body"];
        let mass = body["mass"].as_f64().unwrap();
        assert!((3.0..=30.0).contains(&mass), "{t}");
        assert!(body["standing_height"].as_f64().unwrap() > 0.05, "{t}");
        let v_ref = t["v_ref"].as_f64().unwrap();
        assert!((0.3..=1.0).contains(&v_ref), "{t}");
        let obstacles = t["kind"] == "rough_obstacles";
        met.insert((body["legs"].as_str().unwrap().to_string(), obstacles));
    }
    assert_eq!(met.len(), 4, "{met:?}");
}
