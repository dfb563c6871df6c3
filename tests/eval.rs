//! The evaluation: geodesic path lengths, the protocol's trials, reproducible figures, the
//! oracle's ceiling, trial classes, and the command line's answers to unknown robots and broken
//! URDFs.

mod common;

use common::xnav;
use xnav::config::{DwaConfig, WheelConfig};
use xnav::embodiment::{named, UrdfBody, WheeledShape};
use xnav::env::RaySource;
use xnav::eval::{evaluate, CameraChoice, FreeMap, Oracle, Protocol, RobotChoice, TrialClass};
use xnav::policy::Dwa;
use xnav::terrain::{Obstacle, ObstacleShape, Raster};

fn protocol(trials: usize) -> Protocol {
    Protocol::new(trials, 0, CameraChoice::Sim)
}

#[test]
fn geodesic_length_is_the_straight_line_in_free_space_and_never_shorter() {
    let empty = Raster::build(&[], 10.0, 0.05, 0.05);
    let free = FreeMap::new(&empty, 0.3);
    let d = free.shortest_path((1.0, 1.0), (8.0, 6.5)).unwrap();
    assert!((d - 7.0f32.hypot(5.5)).abs() < 1e-5, "{d}");

    // A wall between start and goal: the path goes round it, and is longer than the line.
    let wall = Obstacle {
        shape: ObstacleShape::Box { hx: 0.2, hy: 2.0 },
        x: 5.0,
        y: 5.0,
        yaw: 0.0,
        height: 0.5,
    };
    let raster = Raster::build(&[wall], 10.0, 0.05, 0.05);
    let map = FreeMap::new(&raster, 0.3);
    let round = map.shortest_path((2.0, 5.0), (8.0, 5.0)).unwrap();
    // Round the wall's end with 0.3 m clearance: at least 2 × √(3² + 2.3²).
    assert!(round >= 2.0 * 3.0f32.hypot(2.3) - 0.05, "{round}");
    assert!(round <= 2.0 * 3.0f32.hypot(2.3) + 0.25, "{round}");

    let cfg = WheelConfig::shipped();
    let grid = protocol(1).layouts(&protocol(1).sim_config(&cfg));
    for field in &grid.subfields {
        let map = FreeMap::new(&field.raster, 0.25);
        for (a, b) in [
            ((5.0, 5.0), (1.0, 9.0)),
            ((5.2, 4.8), (9.0, 1.5)),
            ((4.5, 5.5), (8.5, 8.5)),
        ] {
            if let Some(l) = map.shortest_path(a, b) {
                assert!(l >= (b.0 - a.0).hypot(b.1 - a.1) - 1e-4);
            }
        }
    }
}

#[test]
fn protocol_trials_spread_over_levels_with_goals_clear_and_reachable() {
    let cfg = WheelConfig::shipped();
    let p = protocol(300);
    let sim = p.sim_config(&cfg);
    let grid = p.layouts(&sim);
    let jackal = named("jackal").unwrap();
    let radius = jackal.body.radius();
    let (trials, infeasible) = p.trials(&sim, &grid, &RobotChoice::Named(jackal));
    assert_eq!(trials.len() + infeasible, 300);
    assert!(infeasible <= 3, "{infeasible} trials without a path");
    let mut per_level = vec![0; cfg.terrain.rows];
    for t in &trials {
        let field = &grid.subfields[t.subfield];
        per_level[field.level] += 1;
        let goal = t.episode.goal;
        let c = field.raster.cell_of(goal.0, goal.1).unwrap();
        assert_eq!(field.raster.height[c], 0.0, "a goal on an obstacle");
        assert!(FreeMap::new(&field.raster, radius)
            .shortest_path(t.episode.start, goal)
            .is_some());
    }
    let (lo, hi) = (
        per_level.iter().min().unwrap(),
        per_level.iter().max().unwrap(),
    );
    assert!(hi - lo <= 6, "levels are not drawn evenly: {per_level:?}");
    // Evaluation layouts are never training layouts.
    let training = xnav::terrain::TerrainGrid::generate(&cfg.terrain, cfg.sensors.ground_threshold);
    for held in &grid.subfields {
        assert!(training
            .subfields
            .iter()
            .all(|t| t.obstacles != held.obstacles));
    }
}

#[test]
fn the_same_settings_give_the_same_figures() {
    let cfg = WheelConfig::shipped();
    let robots = vec![
        (
            "create3".to_string(),
            RobotChoice::Named(named("create3").unwrap()),
        ),
        ("random-wheeled".to_string(), RobotChoice::RandomWheeled),
    ];
    let once = || {
        let mut dwa = Dwa::new(DwaConfig::shipped());
        let s = evaluate(
            &cfg,
            &protocol(12),
            &robots,
            &mut dwa,
            RaySource::Fast,
            None,
        )
        .unwrap();
        s.into_iter()
            .map(|mut s| {
                s.wall_s = 0.0;
                serde_json::to_string(&s).unwrap()
            })
            .collect::<Vec<_>>()
    };
    let first = once();
    assert_eq!(first, once());
    let one_thread = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    assert_eq!(first, one_thread.install(once));
}

#[test]
fn dwa_reaches_a_goal_in_the_open() {
    let cfg = WheelConfig::shipped();
    let mut sim = cfg.clone();
    sim.terrain.obstacles.count = [0, 0];
    let robots = vec![(
        "jackal".to_string(),
        RobotChoice::Named(named("jackal").unwrap()),
    )];
    let mut dwa = Dwa::new(DwaConfig::shipped());
    let s = evaluate(
        &sim,
        &protocol(10),
        &robots,
        &mut dwa,
        RaySource::Fast,
        None,
    )
    .unwrap();
    assert_eq!(s[0].sr, 1.0, "{:?}", s[0]);
    assert!(s[0].spl > 0.8, "{:?}", s[0]);
}

fn jackal_and_random() -> Vec<(String, RobotChoice)> {
    vec![
        (
            "jackal".to_string(),
            RobotChoice::Named(named("jackal").unwrap()),
        ),
        ("random-wheeled".to_string(), RobotChoice::RandomWheeled),
    ]
}

#[test]
fn the_oracle_reaches_and_rests_at_every_goal_in_the_open() {
    let mut open = WheelConfig::shipped();
    open.terrain.obstacles.count = [0, 0];
    let s = evaluate(
        &open,
        &protocol(20),
        &jackal_and_random(),
        &mut Oracle::new(),
        RaySource::Off,
        None,
    )
    .unwrap();
    for s in &s {
        assert_eq!(s.sr, 1.0, "{s:?}");
        // Every trial ended early, at rest inside the tolerance.
        assert_eq!(s.classes[&TrialClass::SuccessRested], 1.0, "{s:?}");
        // It stops short of the goal, so its path is at most the straight line: 1.000 when
        // written.
        assert!(s.spl > 0.98, "{s:?}");
        assert_eq!(s.collisions_per_trial, 0.0, "{s:?}");
    }
}

#[test]
fn the_oracle_succeeds_on_most_trials_of_the_densest_level() {
    let cfg = WheelConfig::shipped();
    let s = evaluate(
        &cfg,
        &protocol(100),
        &jackal_and_random(),
        &mut Oracle::new(),
        RaySource::Off,
        None,
    )
    .unwrap();
    let last = cfg.terrain.rows - 1;
    for s in &s {
        // When written: level 5 (16 of these trials) 0.94 on the Jackal and 0.88 on random
        // bodies, 0.99 and 0.95 over all levels.
        assert!(s.sr_per_level[&last] >= 0.7, "{s:?}");
        assert!(s.sr >= 0.85, "{s:?}");
        assert!(s.spl >= 0.8 * s.sr, "{s:?}");
    }
}

#[test]
fn every_trial_has_a_class_and_the_report_lists_them_per_level() {
    let json = scratch("classes.json", "");
    let (code, out, err) = xnav(&[
        "eval",
        "--robot",
        "create3",
        "--policy",
        "oracle,dwa",
        "--trials",
        "12",
        "--rays",
        "fast",
        "--json",
        &json,
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("oracle on create3, per level"), "{out}");
    assert!(
        out.contains("success_rested") && out.contains("oscillating"),
        "{out}"
    );
    let doc: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert_eq!(doc["settings"]["rays"][0], "none");
    for r in doc["results"].as_array().unwrap() {
        let shares = |c: &serde_json::Value| -> f64 {
            let c = c.as_object().unwrap();
            assert_eq!(c.len(), TrialClass::ALL.len());
            c.values().map(|v| v.as_f64().unwrap()).sum()
        };
        assert!((shares(&r["classes"]) - 1.0).abs() < 1e-9, "{r}");
        for level in r["classes_per_level"].as_object().unwrap().values() {
            assert!((shares(level) - 1.0).abs() < 1e-9, "{r}");
        }
        let rested = r["classes"]["success_rested"].as_f64().unwrap();
        let unrested = r["classes"]["success_unrested"].as_f64().unwrap();
        assert!(
            (rested + unrested - r["sr"].as_f64().unwrap()).abs() < 1e-9,
            "{r}"
        );
    }
}

#[test]
fn named_robots_match_their_facts() {
    let j = named("jackal").unwrap();
    assert!((j.body.mass - 18.432).abs() < 0.01, "{}", j.body.mass);
    assert_eq!(j.body.shape, WheeledShape::Box);
    let c = named("create3").unwrap();
    assert_eq!(c.body.shape, WheeledShape::Cylinder);
    assert!((c.body.length - 0.328).abs() < 1e-3);
    assert!((c.body.mass - 2.8).abs() < 1e-3);
    assert_eq!(c.body.max_lin_vel, 0.46);
}

const TEST_URDF: &str = r#"<?xml version="1.0"?>
<robot name="test_cart">
  <link name="base">
    <inertial><mass value="7.5"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial>
    <collision><origin xyz="0 0 0.12"/><geometry><box size="0.5 0.36 0.16"/></geometry></collision>
  </link>
  <link name="wheel_l">
    <inertial><mass value="0.5"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/></inertial>
    <collision><origin rpy="1.5708 0 0"/><geometry><cylinder radius="0.06" length="0.04"/></geometry></collision>
  </link>
  <joint name="jl" type="continuous">
    <parent link="base"/><child link="wheel_l"/><origin xyz="0 0.2 0.06"/><axis xyz="0 1 0"/>
  </joint>
</robot>
"#;

#[test]
fn a_urdf_gives_mass_from_inertials_and_footprint_from_collisions() {
    let b = UrdfBody::parse(TEST_URDF, "test.urdf").unwrap();
    assert_eq!(b.mass, 8.0);
    assert_eq!(b.shape, WheeledShape::Box);
    assert!((b.length - 0.5).abs() < 1e-4, "{}", b.length);
    // The wheel sticks out: y from -0.18 to 0.22.
    assert!((b.width - 0.40).abs() < 1e-4, "{}", b.width);
    assert!((b.height - 0.20).abs() < 1e-4, "{}", b.height);
}

fn scratch(name: &str, text: &str) -> String {
    let dir = std::env::temp_dir().join(format!("xnav-eval-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p.to_string_lossy().into_owned()
}

#[test]
fn an_unknown_robot_lists_the_known_ones_and_exits_2() {
    let (code, _, err) = xnav(&["eval", "--robot", "jackal,r2d2", "--trials", "1"]);
    assert_eq!(code, 2, "{err}");
    assert_eq!(err.trim_end().lines().count(), 1, "{err}");
    for name in [
        "r2d2",
        "jackal",
        "dingo",
        "create3",
        "turtlebot2",
        "random-wheeled",
    ] {
        assert!(err.contains(name), "{err}");
    }
}

/// The mission's own `xnav eval --robot go2` says in one line what exists instead.
#[test]
fn a_quadruped_robot_says_what_to_run_instead_and_exits_2() {
    for robot in ["go2", "a1", "anymal_b"] {
        let (code, _, err) = xnav(&["eval", "--robot", robot, "--trials", "1"]);
        assert_eq!(code, 2, "{err}");
        assert_eq!(err.trim_end().lines().count(), 1, "{err}");
        assert!(err.contains("quadruped") && err.contains(robot), "{err}");
        assert!(err.contains("--policy dwa"), "{err}");
        assert!(!err.contains("unknown robot"), "{err}");
    }
}

#[test]
fn eval_runs_on_a_user_urdf_and_refuses_broken_ones() {
    let good = scratch("cart.urdf", TEST_URDF);
    let json = scratch("out.json", "");
    let (code, out, err) = xnav(&[
        "eval", "--urdf", &good, "--trials", "4", "--rays", "fast", "--json", &json,
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("test_cart"), "{out}");
    let doc: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let r = &doc["results"][0];
    assert_eq!(r["trials"], 4);
    assert!(r["sr"].as_f64().unwrap() >= 0.0 && r["sr"].as_f64().unwrap() <= 1.0);

    let cases = [
        ("truncated.urdf", &TEST_URDF[..300], "not a valid URDF"),
        (
            "mesh.urdf",
            &TEST_URDF.replace(
                r#"<box size="0.5 0.36 0.16"/>"#,
                r#"<mesh filename="base.stl"/>"#,
            ),
            "mesh",
        ),
        (
            "massless.urdf",
            &TEST_URDF
                .replace("7.5", "0")
                .replace("0.5\"/><inertia", "0\"/><inertia"),
            "mass",
        ),
        (
            "orphan.urdf",
            &TEST_URDF.replace(r#"<parent link="base"/>"#, r#"<parent link="chassis"/>"#),
            "chassis",
        ),
    ];
    for (name, text, word) in cases {
        let path = scratch(name, text);
        let (code, _, err) = xnav(&["eval", "--urdf", &path, "--trials", "1", "--rays", "fast"]);
        assert_eq!(code, 2, "{name}: {err}");
        assert_eq!(err.trim_end().lines().count(), 1, "{name}: {err}");
        assert!(err.contains(&path) && err.contains(word), "{name}: {err}");
    }
}

#[test]
fn robots_lists_every_named_robot() {
    let (code, out, _) = xnav(&["robots"]);
    assert_eq!(code, 0);
    for name in ["jackal", "dingo", "create3", "turtlebot2", "random-wheeled"] {
        assert!(out.contains(name), "{out}");
    }
}

#[test]
fn a_missing_checkpoint_is_a_user_error() {
    let (code, _, err) = xnav(&[
        "eval",
        "--policy",
        "no/such/policy.safetensors",
        "--trials",
        "1",
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("no/such/policy.safetensors"));
}

#[test]
fn the_shipped_nav_act_is_the_default_policy_and_drives_from_rays() {
    let dir = std::env::temp_dir().join(format!("xnav-eval-nav-act-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let json = dir.join("xnav.json").to_string_lossy().into_owned();
    let (code, out, err) = xnav(&[
        "eval", "--robot", "jackal", "--trials", "20", "--rays", "fast", "--json", &json,
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("xnav on jackal: 20 trials"), "{out}");
    let doc: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert_eq!(doc["settings"]["rays"][0], "fast");
    // When it was shipped these 20 trials gave SR 0.75 (README has 1000); they must not fall
    // to chance.
    assert!(doc["results"][0]["sr"].as_f64().unwrap() >= 0.6, "{out}");
}

#[test]
fn the_shipped_expert_drives() {
    let dir = std::env::temp_dir().join(format!("xnav-eval-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let json = dir.join("expert.json").to_string_lossy().into_owned();
    let (code, out, err) = xnav(&[
        "eval",
        "--robot",
        "jackal",
        "--policy",
        "wheel-expert",
        "--trials",
        "20",
        "--json",
        &json,
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("wheel-expert on jackal: 20 trials"), "{out}");
    let doc: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert_eq!(doc["settings"]["rays"][0], "none");
    // 1000 trials gave SR 0.699 (README); these 20 must not fall to chance.
    assert!(doc["results"][0]["sr"].as_f64().unwrap() >= 0.6, "{out}");
}
