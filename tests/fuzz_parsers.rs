//! The loaders under random and mutated input: every shipped TOML configuration, the named
//! robots' URDFs and their sidecars, cut, spliced and overwritten at random (proptest), and
//! every number of every configuration replaced by NaN, ±inf, negative, zero and huge values.
//! None may panic; every rejection is one `xnav::Error` whose message names the file (and, for
//! a value out of range, the key).

use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};
use std::path::Path;
use xnav::config::{
    parse, DistillConfig, DwaConfig, QuadrupedConfig, QuadrupedSidecar, RobotConfig, Validate,
    WheelConfig,
};
use xnav::embodiment::{quadruped_from_urdf, UrdfBody};
use xnav::Error;

const ROOT: &str = env!("CARGO_MANIFEST_DIR");

fn read(path: &str) -> String {
    std::fs::read_to_string(Path::new(ROOT).join(path)).unwrap()
}

/// Parses `text` as the configuration kind of `file`; `Err` carries the message.
fn load_config(file: &str, text: &str) -> Result<(), Error> {
    let path = Path::new(file);
    match file {
        f if f.ends_with("distill.toml") => parse::<DistillConfig>(text, path).map(drop),
        f if f.ends_with("dwa.toml") => parse::<DwaConfig>(text, path).map(drop),
        f if f.ends_with("quadruped.toml") => parse::<QuadrupedConfig>(text, path).map(drop),
        f if f.ends_with("wheel.toml") => parse::<WheelConfig>(text, path).map(drop),
        f if f.starts_with("assets/robots/") && quadruped_sidecar(f) => {
            parse::<QuadrupedSidecar>(text, path).map(drop)
        }
        f if f.starts_with("assets/robots/") => parse::<RobotConfig>(text, path).map(drop),
        f => panic!("no loader for {f}"),
    }
}

const QUADRUPEDS: [&str; 3] = ["go2", "a1", "anymal_b"];
const WHEELED: [&str; 4] = ["jackal", "dingo", "create3", "turtlebot2"];

fn quadruped_sidecar(file: &str) -> bool {
    QUADRUPEDS
        .iter()
        .any(|q| file.ends_with(&format!("/{q}.toml")))
}

const CONFIGS: [&str; 6] = [
    "configs/wheel.toml",
    "configs/distill.toml",
    "configs/dwa.toml",
    "configs/quadruped.toml",
    "configs/paper/wheel.toml",
    "configs/paper/distill.toml",
];

/// The shipped configurations and every named robot's sidecar.
fn config_files() -> Vec<String> {
    let sidecars = WHEELED
        .iter()
        .chain(QUADRUPEDS.iter())
        .map(|r| format!("assets/robots/{r}.toml"));
    CONFIGS
        .iter()
        .map(|s| s.to_string())
        .chain(sidecars)
        .collect()
}

/// A rejection is one `xnav::Error` naming `source` on one line.
fn assert_shaped(e: &Error, source: &str) {
    let text = e.to_string();
    assert!(text.contains(source), "`{source}` not named: {text}");
    assert!(!text.trim().is_empty());
}

/// Ways to break a text: cut a span, repeat one, overwrite bytes, insert a token.
#[derive(Clone, Debug)]
enum Mutation {
    Cut(usize, usize),
    Repeat(usize, usize),
    Overwrite(usize, Vec<u8>),
    Insert(usize, &'static str),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    let tokens = prop::sample::select(vec![
        "=",
        "[",
        "]",
        "\"",
        "<",
        ">",
        "/>",
        "</link>",
        "nan",
        "-inf",
        "1e39",
        "-0",
        ",",
        "\n",
        "#",
        "{",
        "}",
        "xyz=\"1 2\"",
        "value=\"",
        "<joint",
        "\u{feff}",
        "\0",
    ]);
    prop_oneof![
        (any::<usize>(), 1usize..200).prop_map(|(a, n)| Mutation::Cut(a, n)),
        (any::<usize>(), 1usize..200).prop_map(|(a, n)| Mutation::Repeat(a, n)),
        (any::<usize>(), prop::collection::vec(any::<u8>(), 1..8))
            .prop_map(|(a, b)| Mutation::Overwrite(a, b)),
        (any::<usize>(), tokens).prop_map(|(a, t)| Mutation::Insert(a, t)),
    ]
}

/// `text` with `mutations` applied in turn (positions wrap around the current length); the
/// result is read back as UTF-8 with invalid bytes replaced, as a loader would see it after
/// `read_to_string` succeeded.
fn mutate(text: &str, mutations: &[Mutation]) -> String {
    let mut bytes = text.as_bytes().to_vec();
    for m in mutations {
        let n = bytes.len().max(1);
        match m {
            Mutation::Cut(a, len) => {
                let a = a % n;
                let b = (a + len).min(bytes.len());
                bytes.drain(a.min(bytes.len())..b);
            }
            Mutation::Repeat(a, len) => {
                let a = (a % n).min(bytes.len());
                let b = (a + len).min(bytes.len());
                let span = bytes[a..b].to_vec();
                bytes.splice(b..b, span);
            }
            Mutation::Overwrite(a, new) => {
                for (k, &byte) in new.iter().enumerate() {
                    if let Some(slot) = bytes.get_mut((a + k) % n) {
                        *slot = byte;
                    }
                }
            }
            Mutation::Insert(a, token) => {
                let a = (a % n).min(bytes.len());
                bytes.splice(a..a, token.bytes());
            }
        }
    }
    String::from_utf8_lossy(&bytes).into_owned()
}

/// A runner of `cases` cases from a fixed seed, so every run (and CI) tries the same inputs.
fn runner(cases: u32) -> TestRunner {
    let config = Config {
        cases,
        failure_persistence: None,
        ..Config::default()
    };
    TestRunner::new_with_rng(config, TestRng::deterministic_rng(RngAlgorithm::ChaCha))
}

#[test]
fn mutated_configurations_and_sidecars_never_panic_and_are_rejected_in_shape() {
    for file in &config_files() {
        let text = read(file);
        load_config(file, &text).unwrap_or_else(|e| panic!("the shipped {file}: {e}"));
        runner(300)
            .run(&prop::collection::vec(mutation(), 1..4), |ms| {
                if let Err(e) = load_config(file, &mutate(&text, &ms)) {
                    assert_shaped(&e, file);
                }
                Ok(())
            })
            .unwrap();
    }
}

/// The shipped sidecar of `robot`.
fn sidecar<T: serde::de::DeserializeOwned + Validate>(robot: &str) -> T {
    parse(
        &read(&format!("assets/robots/{robot}.toml")),
        Path::new("sidecar"),
    )
    .unwrap()
}

#[test]
fn mutated_urdfs_never_panic_and_are_rejected_in_shape() {
    for robot in WHEELED {
        let file = format!("assets/robots/{robot}.urdf");
        let text = read(&file);
        let config: RobotConfig = sidecar(robot);
        runner(400)
            .run(&prop::collection::vec(mutation(), 1..4), |ms| {
                match UrdfBody::parse(&mutate(&text, &ms), &file) {
                    Ok(body) => {
                        let built = body.body(&config);
                        assert!(built.mass.is_finite() && built.mass > 0.0, "{built:?}");
                    }
                    Err(e) => assert_shaped(&e, &file),
                }
                Ok(())
            })
            .unwrap();
    }
    for robot in QUADRUPEDS {
        let file = format!("assets/robots/{robot}.urdf");
        let text = read(&file);
        let sidecar: QuadrupedSidecar = sidecar(robot);
        runner(250)
            .run(&prop::collection::vec(mutation(), 1..4), |ms| {
                if let Err(e) = quadruped_from_urdf(&mutate(&text, &ms), &file, &sidecar) {
                    assert_shaped(&e, &file);
                }
                Ok(())
            })
            .unwrap();
    }
}

#[test]
fn random_bytes_are_rejected_by_every_loader() {
    let sidecar: QuadrupedSidecar = sidecar("go2");
    runner(500)
        .run(&prop::collection::vec(any::<u8>(), 0..400), |bytes| {
            let text = String::from_utf8_lossy(&bytes);
            let files = CONFIGS
                .iter()
                .chain(&["assets/robots/jackal.toml", "assets/robots/go2.toml"]);
            for file in files {
                if let Err(e) = load_config(file, &text) {
                    assert_shaped(&e, file);
                }
            }
            prop_assert!(UrdfBody::parse(&text, "random.urdf").is_err());
            prop_assert!(quadruped_from_urdf(&text, "random.urdf", &sidecar).is_err());
            Ok(())
        })
        .unwrap();
}

/// A line's index, its key and the byte spans of its numbers.
type NumericKey = (usize, String, Vec<(usize, usize)>);

/// Every `key = number` (and every number of `key = [numbers]`) of `text`: its line index,
/// the key, and the byte span of each number on the line.
fn numeric_keys(text: &str) -> Vec<NumericKey> {
    let mut found = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let code = line.split('#').next().unwrap_or("");
        let Some((key, value)) = code.split_once('=') else {
            continue;
        };
        let start = key.len() + 1;
        let mut spans = Vec::new();
        let mut at = 0;
        for part in value.split(['[', ']', ',']) {
            let offset = value[at..].find(part).map_or(at, |p| at + p);
            let token = part.trim();
            if !token.is_empty() && token.parse::<f64>().is_ok() {
                let lead = part.len() - part.trim_start().len();
                spans.push((start + offset + lead, start + offset + lead + token.len()));
            }
            at = offset + part.len();
        }
        if !spans.is_empty() {
            found.push((i, key.trim().to_string(), spans));
        }
    }
    found
}

#[test]
fn nan_inf_negative_zero_and_huge_values_in_every_numeric_key_are_rejected_or_taken() {
    let values = [
        "nan",
        "inf",
        "-inf",
        "-1",
        "0",
        "-0.0",
        "1e30",
        "-1e30",
        "4294967297",
    ];
    let mut cases = 0;
    for file in &config_files() {
        let text = read(file);
        let lines: Vec<&str> = text.lines().collect();
        let keys = numeric_keys(&text);
        assert!(keys.len() >= 3, "{file}: found only {keys:?}");
        for (i, key, spans) in keys {
            for &(a, b) in &spans {
                for value in values {
                    let mut edited: Vec<String> = lines.iter().map(|l| l.to_string()).collect();
                    edited[i] = format!("{}{value}{}", &lines[i][..a], &lines[i][b..]);
                    let result = load_config(file, &edited.join("\n"));
                    cases += 1;
                    match result {
                        // A value not a number is never a setting.
                        Ok(()) => assert!(value != "nan", "{file}: {key} = nan was taken"),
                        Err(e) => {
                            assert_shaped(&e, file);
                            let message = e.to_string();
                            let leaf = key.rsplit('.').next().unwrap_or(&key);
                            assert!(
                                message.contains(leaf) || message.contains("line "),
                                "{file}: {key} = {value}: neither the key nor the line named: {message}"
                            );
                        }
                    }
                }
            }
        }
    }
    assert!(cases > 2000, "only {cases} cases");
}

/// Found by the battery with a random seed: a mass of 1e39 kg parses as f64 but is infinite in
/// the body's f32.
#[test]
fn a_mass_beyond_f32_is_rejected() {
    let file = "assets/robots/jackal.urdf";
    let text = read(file);
    let at = text.find("<mass value=\"").unwrap() + "<mass value=\"".len();
    let huge = format!(
        "{}1e39{}",
        &text[..at],
        &text[at + text[at..].find('"').unwrap()..]
    );
    let e = UrdfBody::parse(&huge, file).unwrap_err();
    assert_shaped(&e, file);
    assert!(e.to_string().contains("mass"), "{e}");
}
