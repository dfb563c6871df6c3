//! `xnav train-expert` end to end on a tiny configuration: the run folder it writes, resuming
//! from its checkpoint, and one-line errors for bad inputs.

mod common;

use common::{tiny_expert_config as tiny_config, xnav};
use std::path::{Path, PathBuf};

fn scratch(name: &str) -> PathBuf {
    common::scratch("train", name)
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

    // A warm-started run, resumed, still names the policy it started from.
    let warm = dir.join("warm");
    let warm_s = warm.to_string_lossy().into_owned();
    let ckpt_s = ckpt.to_string_lossy().into_owned();
    let mut args = vec!["train-expert", "--config", &cfg, "--out", &warm_s];
    let (code, _, err) = xnav(&[&args[..], &["--iterations", "1", "--init", &ckpt_s]].concat());
    assert_eq!(code, 0, "{err}");
    let first = warm.join("checkpoints/iter_000001.safetensors");
    let first = first.to_string_lossy().into_owned();
    args.extend(["--iterations", "2", "--resume", &first]);
    let (code, _, err) = xnav(&args);
    assert_eq!(code, 0, "{err}");
    let text = std::fs::read_to_string(warm.join("provenance.json")).unwrap();
    let provenance: serde_json::Value = serde_json::from_str(&text).unwrap();
    assert_eq!(
        provenance["warm_start"]["from"].as_str(),
        Some(ckpt_s.as_str()),
        "{text}"
    );
    assert_eq!(provenance["warm_start"]["iteration"], 2, "{text}");
}

/// The rows of a run's `metrics.csv`, each checked whole: as many cells as the header, every
/// cell a number.
fn whole_rows(run: &Path) -> Vec<Vec<f64>> {
    let text = std::fs::read_to_string(run.join("metrics.csv")).unwrap();
    assert!(text.is_empty() || text.ends_with('\n'), "a torn last row");
    let mut lines = text.lines();
    let columns = lines.next().map_or(0, |h| h.split(',').count());
    lines
        .map(|l| {
            let cells: Vec<f64> = l.split(',').map(|c| c.parse().unwrap()).collect();
            assert_eq!(cells.len(), columns, "a torn row: {l}");
            cells
        })
        .collect()
}

/// `kill -9` at random moments of a real run, several times: every checkpoint a manifest seals
/// is complete (one cut off while written is left unsealed, and `--resume latest` finds a
/// complete one once any was written), and `metrics.csv` holds whole rows numbered 1, 2, …
/// without gaps; each leg resumes from the newest complete checkpoint, and a last leg finishes.
#[test]
fn kill_9_leaves_complete_checkpoints_and_whole_rows_and_resume_latest_carries_on() {
    use rand::{Rng, SeedableRng};
    use std::process::{Command, Stdio};
    use xnav::run::checkpoint::{newest_complete, verify};
    let dir = scratch("kill");
    let text = std::fs::read_to_string(tiny_config(&dir))
        .unwrap()
        .replace("checkpoint_every = 2", "checkpoint_every = 1");
    let cfg = dir.join("kill.toml");
    std::fs::write(&cfg, text).unwrap();
    let run = dir.join("run");
    let checkpoints = run.join("checkpoints");
    let leg = |resume: bool, iterations: &str| {
        let mut args = vec![
            "train-expert".to_string(),
            "--config".into(),
            cfg.to_string_lossy().into(),
            "--out".into(),
            run.to_string_lossy().into(),
            "--iterations".into(),
            iterations.into(),
        ];
        if resume {
            args.extend(["--resume".into(), "latest".into()]);
        }
        Command::new(env!("CARGO_BIN_EXE_xnav"))
            .args(&args)
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap()
    };
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(17);
    let mut kills_after_a_checkpoint = 0;
    for _ in 0..6 {
        let resume = newest_complete(&checkpoints).is_some();
        let mut child = leg(resume, "100000");
        std::thread::sleep(std::time::Duration::from_millis(
            rng.random_range(400..2500),
        ));
        child.kill().unwrap();
        child.wait().unwrap();
        let sealed: Vec<_> = std::fs::read_dir(&checkpoints)
            .map(|d| d.filter_map(|e| e.ok()).collect())
            .unwrap_or_default();
        for e in &sealed {
            let name = e.file_name().to_string_lossy().into_owned();
            if let Some(stem) = name.strip_suffix(".manifest.json") {
                verify(&checkpoints.join(stem)).unwrap();
            }
        }
        let rows = whole_rows(&run);
        for (k, r) in rows.iter().enumerate() {
            assert_eq!(r[0] as usize, k + 1, "rows out of order");
        }
        kills_after_a_checkpoint += newest_complete(&checkpoints).is_some() as usize;
    }
    assert!(
        kills_after_a_checkpoint >= 3,
        "too few kills after a checkpoint"
    );
    let newest = newest_complete(&checkpoints).unwrap();
    let done = verify(&newest.with_extension("")).unwrap();
    let target = (done + 2).to_string();
    let out = leg(true, &target).wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{err}");
    let rows = whole_rows(&run);
    assert_eq!(
        rows.len(),
        done + 2,
        "the last leg went on from iteration {done}"
    );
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
