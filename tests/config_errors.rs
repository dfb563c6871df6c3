//! A bad configuration gets one line naming the file, the key, the value and what is allowed,
//! and exit status 2, never a panic.

use std::path::PathBuf;
use std::process::Command;

fn shipped() -> String {
    std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/configs/wheel.toml")).unwrap()
}

/// Writes `text` to a scratch file named `name` and runs `xnav preview` on it.
fn preview_with(name: &str, text: Option<&str>) -> (i32, String, PathBuf) {
    let dir = std::env::temp_dir().join(format!("xnav-config-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    if let Some(t) = text {
        std::fs::write(&path, t).unwrap();
    }
    let out = Command::new(env!("CARGO_BIN_EXE_xnav"))
        .args(["preview", "--config"])
        .arg(&path)
        .arg("--out")
        .arg(dir.join("never.png"))
        .output()
        .unwrap();
    let stderr = String::from_utf8(out.stderr).unwrap();
    (out.status.code().unwrap_or(-1), stderr, path)
}

fn assert_one_line(name: &str, text: Option<&str>, must_name: &[&str]) {
    let (code, stderr, path) = preview_with(name, text);
    assert_eq!(code, 2, "{name}: status {code}, stderr {stderr}");
    assert_eq!(
        stderr.trim_end().lines().count(),
        1,
        "{name}: not one line: {stderr}"
    );
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert!(
        stderr.contains(&*path.to_string_lossy()),
        "{name}: the file is not named: {stderr}"
    );
    for word in must_name {
        assert!(
            stderr.contains(word),
            "{name}: `{word}` missing from: {stderr}"
        );
    }
}

#[test]
fn a_missing_file() {
    assert_one_line("missing.toml", None, &["cannot read"]);
}

#[test]
fn an_unknown_key() {
    let text = shipped().replace("num_envs = 1024", "num_envs = 1024\nnum_robots = 3");
    assert_one_line(
        "unknown.toml",
        Some(&text),
        &["num_robots", "unknown field", "line"],
    );
}

#[test]
fn a_negative_mass() {
    let text = shipped().replace("mass = [1.5, 30.0]", "mass = [-1.5, 30.0]");
    assert_one_line(
        "negative.toml",
        Some(&text),
        &["embodiment.mass", "-1.5", "0.1"],
    );
}

#[test]
fn an_out_of_range_value() {
    let text = shipped().replace("num_envs = 1024", "num_envs = 0");
    assert_one_line("zero.toml", Some(&text), &["env.num_envs", "0", "65536"]);
}

#[test]
fn a_reversed_range() {
    let text = shipped().replace("goal_distance = [1.5, 6.0]", "goal_distance = [6.0, 1.5]");
    assert_one_line(
        "reversed.toml",
        Some(&text),
        &["task.goal_distance", "min <= max"],
    );
}

#[test]
fn a_value_of_the_wrong_type() {
    let text = shipped().replace("episode_s = 30.0", "episode_s = \"long\"");
    assert_one_line("type.toml", Some(&text), &["episode_s", "line"]);
}

#[test]
fn an_unknown_substep_mode() {
    let text = shipped().replace("substep_mode = \"solver\"", "substep_mode = \"fast\"");
    assert_one_line(
        "mode.toml",
        Some(&text),
        &["substep_mode", "steps", "solver"],
    );
}

#[test]
fn a_missing_key() {
    let text = shipped().replace(
        "seed = 0                 # seed of the layouts",
        "# removed",
    );
    assert_one_line("missing-key.toml", Some(&text), &["seed"]);
}

#[test]
fn a_level_beyond_the_grid() {
    let text = shipped().replace("initial_level_max = 2", "initial_level_max = 6");
    assert_one_line(
        "level.toml",
        Some(&text),
        &["terrain.initial_level_max", "6"],
    );
}

#[test]
fn the_shipped_file_is_valid() {
    let dir = std::env::temp_dir();
    let out = Command::new(env!("CARGO_BIN_EXE_xnav"))
        .args([
            "preview",
            "--config",
            concat!(env!("CARGO_MANIFEST_DIR"), "/configs/wheel.toml"),
        ])
        .arg("--out")
        .arg(dir.join(format!("xnav-preview-{}.png", std::process::id())))
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}
