//! The quadruped navigation task: its rows carry the goal, the route hint and the route
//! command; a navigation expert warm-starts from a locomotion checkpoint and then walks as
//! that policy did, as a warm start onto another action scale asks for the same joint targets;
//! a configuration that names the task needs its table.

mod common;

use rand::{Rng, SeedableRng};
use xnav::config::{load, parse, LocoConfig};
use xnav::env::{QuadrupedEnv, TrainEnv};
use xnav::nn::{matrix, train_device, values};
use xnav::obs::QUAD_NAV;
use xnav::rl::runner::{save_checkpoint, warm_trainer};
use xnav::rl::Trainer;
use xnav::task::quad_nav::route_command;

fn shipped(name: &str) -> LocoConfig {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("configs")
        .join(name);
    load(&path).unwrap()
}

/// A shipped file with a few envs, small terrain and tiny networks.
fn tiny(name: &str) -> LocoConfig {
    let mut cfg = shipped(name);
    cfg.sim.env.num_envs = 6;
    cfg.sim.terrain.rows = 3;
    cfg.sim.terrain.initial_level_max = cfg.sim.terrain.initial_level_max.min(2);
    cfg.ppo.steps_per_env = 8;
    cfg.ppo.epochs = 1;
    cfg.ppo.minibatches = 2;
    cfg.policy.actor_hidden = vec![16];
    cfg.policy.critic_hidden = vec![16];
    cfg
}

/// Each env's row holds its goal 1.5–6 m from the start in the base frame, v_ref, the time
/// left and the route hint (its direction fading out at the goal), and its command slot holds
/// the route command of that hint.
#[test]
fn navigation_rows_carry_the_goal_the_route_hint_and_its_command() {
    let cfg = tiny("quad_small.toml");
    let nav = cfg.navigation.clone().unwrap();
    let mut env = QuadrupedEnv::training(&cfg, false).unwrap();
    let l = env.layout().clone();
    assert_eq!(l.nav.len(), QUAD_NAV);
    assert_eq!(l.nav.start, l.height_scan.end);
    let check = |env: &QuadrupedEnv| {
        for row in env.obs().chunks_exact(l.len) {
            let n = &row[l.nav.clone()];
            let (goal, v_ref, time_left, remaining) = ((n[0], n[1]), n[2], n[3], n[4]);
            let direction = (n[5], n[6]);
            let straight = goal.0.hypot(goal.1);
            assert!(straight <= nav.task.goal_distance[1] + 0.5, "{n:?}");
            assert!((nav.task.ref_speed[0]..=nav.task.ref_speed[1]).contains(&v_ref));
            assert!((0.0..=1.0).contains(&time_left));
            assert!(
                remaining >= straight - 0.1,
                "a route shorter than the line: {n:?}"
            );
            // A unit vector, fading to zero over the last goal tolerance of the route.
            let length = direction.0.hypot(direction.1);
            let fade = (remaining / nav.task.goal_tolerance).min(1.0);
            assert!((length - fade).abs() < 1e-3 || length == 0.0, "{n:?}");
            let c = &cfg.command;
            let expected = route_command(
                remaining,
                direction,
                v_ref,
                nav.task.goal_tolerance,
                c.ang_vel_z[1],
                c.zero_below,
            );
            assert_eq!(&row[l.command.clone()], &expected[..]);
        }
    };
    check(&env);
    // At the start the goal lies the drawn distance away.
    for row in env.obs().chunks_exact(l.len) {
        let g = &row[l.nav.start..l.nav.start + 2];
        let d = g[0].hypot(g[1]);
        assert!(d >= nav.task.goal_distance[0] - 0.05, "{g:?}");
    }
    let zero = vec![0.0; 12 * env.num_envs()];
    for _ in 0..30 {
        TrainEnv::step(&mut env, &zero);
        check(&env);
    }
}

/// With `navigation.regoal`, a body that stands within the tolerance of its goal through the
/// rest window (1 s, as an evaluation's trial ends) is paid at once the goal reward the rest
/// of its episode would pay there, and draws a new goal and reference speed; without it, it
/// stands at its one goal.
#[test]
fn a_rest_at_the_goal_pays_the_rest_of_its_reward_and_draws_the_next_goal() {
    let mut cfg = tiny("quad_small.toml");
    cfg.sim.hard_terrain.kinds = vec![xnav::config::TerrainKind::Flat];
    cfg.sim.terrain.initial_level_max = 0;
    // Bodies that stand on their default pose: full gains, no pushes.
    cfg.sim.domain_rand.gain_factor = [1.0, 1.0];
    cfg.sim.domain_rand.push_velocity = 0.0;
    let nav = cfg.navigation.as_mut().unwrap();
    nav.task.goal_distance = [0.5, 0.5];
    nav.task.goal_tolerance = 1.0;
    let run = |regoal: bool| {
        let mut cfg = cfg.clone();
        cfg.navigation.as_mut().unwrap().regoal = regoal;
        let mut env = QuadrupedEnv::training(&cfg, false).unwrap();
        let l = env.layout().clone();
        let v_ref = |env: &QuadrupedEnv| -> Vec<f32> {
            let at = l.nav.start + 2;
            env.obs().chunks_exact(l.len).map(|r| r[at]).collect()
        };
        let zero = vec![0.0; 12 * env.num_envs()];
        // Per env: the steps whose reward held the rest of the goal reward, and whether each
        // drew a new reference speed.
        let mut paid = vec![Vec::new(); env.num_envs()];
        let mut drew = vec![Vec::new(); env.num_envs()];
        for step in 1..=80 {
            let before = v_ref(&env);
            TrainEnv::step(&mut env, &zero);
            let after = v_ref(&env);
            for (i, info) in env.infos().iter().enumerate() {
                assert!(
                    !info.reset,
                    "env {i} ended its episode at step {step}: {info:?}"
                );
                if info.reward > 2.0 {
                    paid[i].push(step);
                }
                if before[i] != after[i] {
                    drew[i].push(step);
                }
            }
        }
        (paid, drew)
    };
    let (paid, drew) = run(true);
    for (i, (p, d)) in paid.iter().zip(&drew).enumerate() {
        assert!(
            p.len() == 1 && p[0] >= 50 && p == d,
            "env {i}: paid at steps {p:?}, new goals at {d:?}"
        );
    }
    let (paid, drew) = run(false);
    assert!(
        paid.iter().chain(&drew).all(|s| s.is_empty()),
        "{paid:?} {drew:?}"
    );
}

/// Near the goal the route's direction fades with the route left, remaining / tolerance, so
/// that it does not swing round as the base sways over the goal: full 2 m out, 0.6 of it
/// 0.3 m out (tolerance 0.5 m), zero on the goal.
#[test]
fn the_route_direction_fades_out_over_the_last_tolerance() {
    use std::sync::Arc;
    use xnav::config::TerrainKind;
    use xnav::embodiment::named_quadruped;
    use xnav::env::QuadStart;
    use xnav::terrain::HardGrid;
    let cfg = tiny("quad_small.toml");
    let tolerance = cfg.navigation.as_ref().unwrap().task.goal_tolerance;
    let sim = &cfg.sim;
    let grid = Arc::new(HardGrid::of_kind(
        &sim.terrain,
        &sim.hard_terrain,
        TerrainKind::Flat,
    ));
    let body = Arc::new(named_quadruped("a1").unwrap().body);
    let c = 0.5 * sim.terrain.subfield_size;
    let ahead = [2.0, 0.3, 0.0];
    let starts: Vec<QuadStart> = ahead
        .iter()
        .enumerate()
        .map(|(k, &d)| QuadStart {
            body: body.clone(),
            field: 0,
            pose: (c, c, 0.0),
            stream: k as u64,
            goal: (c + d, c),
            v_ref: 0.5,
        })
        .collect();
    let env = QuadrupedEnv::trials(sim, grid, &starts, false, Some(&cfg)).unwrap();
    let l = env.layout().clone();
    for (row, &d) in env.obs().chunks_exact(l.len).zip(&ahead) {
        let n = &row[l.nav.clone()];
        let (remaining, length) = (n[4], n[5].hypot(n[6]));
        let fade = (remaining / tolerance).min(1.0);
        assert!((remaining - d).abs() < 0.1, "{d} m ahead: {n:?}");
        assert!((length - fade).abs() < 1e-3, "{d} m ahead: {n:?}");
        assert!(
            n[5] >= 0.0 && n[6].abs() < 0.2 * fade.max(1e-3),
            "{d} m ahead: {n:?}"
        );
    }
}

/// A locomotion trainer on `cfg` after one iteration, and its checkpoint in scratch `dir`.
fn loco_checkpoint(cfg: &LocoConfig, dir: &str) -> (Trainer<LocoConfig>, std::path::PathBuf) {
    let mut loco = Trainer::new(cfg).unwrap();
    let s = loco.iteration();
    let stem = common::scratch("quad-nav", dir).join("iter_1");
    let weights = save_checkpoint(&loco, &stem, &s, 1.0, "test").unwrap();
    xnav::run::checkpoint::seal(&stem, 1).unwrap();
    (loco, weights)
}

/// `--init` from a locomotion checkpoint widens its networks onto the navigation rows and
/// wider hidden layers: on any row the expert's action means and values are the locomotion
/// policy's on the row's locomotion part, whatever the navigation inputs after it say. Into
/// narrower hidden layers it does not go.
#[test]
fn a_navigation_expert_warm_starts_from_locomotion_and_acts_as_it_did() {
    let loco_cfg = tiny("quad_loco_small.toml");
    let (loco, weights) = loco_checkpoint(&loco_cfg, "warm");

    // Onto wider hidden layers too (`--init` into a file whose [policy] is wider).
    let mut nav_cfg = tiny("quad_small.toml");
    nav_cfg.policy.actor_hidden = vec![24];
    nav_cfg.policy.critic_hidden = vec![20];
    let expert = warm_trainer(&nav_cfg, &weights).unwrap();
    assert!(expert.layout.extends(&loco.layout));
    assert_eq!(expert.layout.len, loco.layout.len + QUAD_NAV);
    assert_eq!(expert.warm_start.as_ref().map(|w| w.1), Some(1));
    let (d, wide) = (loco.layout.len, expert.layout.len);
    let dev = train_device();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
    let n = 7;
    let narrow: Vec<f32> = (0..n * d).map(|_| rng.random_range(-2.0..2.0)).collect();
    let mut rows = Vec::new();
    for r in narrow.chunks_exact(d) {
        rows.extend_from_slice(r);
        rows.extend((0..wide - d).map(|_| rng.random_range(-5.0..5.0f32)));
    }
    let before = loco
        .ppo
        .model
        .policy(matrix(narrow.clone(), n, d, &dev))
        .mean;
    let after = expert
        .ppo
        .model
        .policy(matrix(rows.clone(), n, wide, &dev))
        .mean;
    let v_before = values(loco.ppo.model.value(matrix(narrow, n, d, &dev)));
    let v_after = values(expert.ppo.model.value(matrix(rows, n, wide, &dev)));
    for (a, b) in values(before)
        .iter()
        .zip(values(after))
        .chain(v_before.iter().zip(v_after))
    {
        assert!((a - b).abs() < 1e-5, "{a} against {b}");
    }
    assert_eq!(expert.ppo.model.std(), loco.ppo.model.std());
    let mut narrow_cfg = tiny("quad_small.toml");
    narrow_cfg.policy.actor_hidden = vec![8];
    let err = warm_trainer(&narrow_cfg, &weights)
        .err()
        .expect("narrower hidden layers");
    assert!(err.to_string().contains("[policy]"), "{err}");

    // The other way round, a navigation checkpoint's rows are not a locomotion file's.
    let nav_stem = common::scratch("quad-nav", "narrow").join("iter_0");
    let mut expert = expert;
    let s = expert.iteration();
    let nav_weights = save_checkpoint(&expert, &nav_stem, &s, 1.0, "test").unwrap();
    xnav::run::checkpoint::seal(&nav_stem, 1).unwrap();
    let err = warm_trainer(&loco_cfg, &nav_weights)
        .err()
        .expect("narrower rows");
    assert!(err.to_string().contains("observation layout"), "{err}");
}

/// With `train.keep_normalizer` a warm start's iterations leave the locomotion policy's
/// moments on its inputs as they were and standardise the navigation inputs over the run.
#[test]
fn a_kept_normaliser_reads_the_policy_inputs_as_it_learned_them() {
    let (loco, weights) = loco_checkpoint(&tiny("quad_loco_small.toml"), "keep");
    let mut nav_cfg = tiny("quad_small.toml");
    nav_cfg.train.keep_normalizer = true;
    let mut expert = warm_trainer(&nav_cfg, &weights).unwrap();
    expert.iteration();
    let (d, n) = (loco.layout.len, &expert.normalizer);
    assert_eq!(n.frozen, d);
    assert_eq!(
        (&n.mean[..d], &n.var[..d]),
        (&loco.normalizer.mean[..], &loco.normalizer.var[..])
    );
    assert!(n.mean[d..].iter().any(|m| *m != 0.0), "{:?}", &n.mean[d..]);
}

/// A warm start keeps the policy's action σ, and `train.warm_std` replaces it on every joint,
/// the means untouched: a fine-tune that explores again from the same gait.
#[test]
fn a_warm_std_sets_the_warm_starts_action_noise_afresh() {
    let (loco, weights) = loco_checkpoint(&tiny("quad_loco_small.toml"), "std");
    let mut nav_cfg = tiny("quad_small.toml");
    let kept = warm_trainer(&nav_cfg, &weights).unwrap();
    assert_eq!(kept.ppo.model.std(), loco.ppo.model.std());
    nav_cfg.train.warm_std = Some(0.4);
    let reset = warm_trainer(&nav_cfg, &weights).unwrap();
    let std = reset.ppo.model.std();
    assert_eq!(std.len(), 12);
    assert!(std.iter().all(|s| (s - 0.4).abs() < 1e-6), "{std:?}");
    let d = kept.layout.len;
    let rows = matrix(vec![0.3; 2 * d], 2, d, &train_device());
    assert_eq!(
        values(kept.ppo.model.policy(rows.clone()).mean),
        values(reset.ppo.model.policy(rows).mean)
    );
}

/// `--init` from the small class (0.25 rad per unit of action) into the large class's file
/// (0.5 rad) halves the actions' means and standard deviations: the policy asks for the joint
/// targets it asked for before.
#[test]
fn a_warm_start_onto_another_action_scale_asks_for_the_same_joint_targets() {
    let small_cfg = tiny("quad_loco_small.toml");
    let large_cfg = tiny("quad_loco_large.toml");
    let ratio = {
        use xnav::obs::ExpertSpec;
        small_cfg.action_scale() / large_cfg.action_scale()
    };
    assert_eq!(ratio, 0.5, "the shipped files' scales changed");
    let mut small = Trainer::new(&small_cfg).unwrap();
    let s = small.iteration();
    let stem = common::scratch("quad-nav", "scale").join("iter_1");
    let weights = save_checkpoint(&small, &stem, &s, 1.0, "test").unwrap();
    xnav::run::checkpoint::seal(&stem, 1).unwrap();
    let large = warm_trainer(&large_cfg, &weights).unwrap();

    let d = small.layout.len;
    assert_eq!(large.layout.len, d);
    let dev = train_device();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(9);
    let n = 5;
    let rows: Vec<f32> = (0..n * d).map(|_| rng.random_range(-2.0..2.0)).collect();
    let before = values(
        small
            .ppo
            .model
            .policy(matrix(rows.clone(), n, d, &dev))
            .mean,
    );
    let after = values(large.ppo.model.policy(matrix(rows, n, d, &dev)).mean);
    for (a, b) in before.iter().zip(&after) {
        assert!((ratio * a - b).abs() < 1e-5, "{a} x {ratio} against {b}");
    }
    for (a, b) in small.ppo.model.std().iter().zip(large.ppo.model.std()) {
        assert!(
            (ratio * a - b).abs() < 1e-5,
            "std {a} x {ratio} against {b}"
        );
    }
}

/// `expert = "quadruped-navigation"` needs its `[navigation]` table, and a locomotion file
/// may not have one: one line naming the table.
#[test]
fn the_navigation_table_goes_with_the_navigation_expert_only() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/quad_small.toml");
    let text = std::fs::read_to_string(&path).unwrap();
    let start = text.find("[navigation]").unwrap();
    let end = text.find("[command]").unwrap();
    let without = format!("{}{}", &text[..start], &text[end..]);
    let err = parse::<LocoConfig>(&without, &path)
        .unwrap_err()
        .to_string();
    assert!(err.contains("navigation") && !err.contains('\n'), "{err}");
    let loco = text.replace(
        "expert = \"quadruped-navigation\"",
        "expert = \"locomotion\"",
    );
    let err = parse::<LocoConfig>(&loco, &path).unwrap_err().to_string();
    assert!(err.contains("navigation") && !err.contains('\n'), "{err}");
}

/// A navigation expert walks its trials from the goal in its own row: the shipped small
/// locomotion policy widened onto the navigation rows (iteration 0 of a warm start, which walks
/// the route command) takes A1 to some of its goals on the first layouts, each success ends
/// within the tolerance, the figures split by terrain kind, and the trials' paths draw as
/// `--plot` draws them; a large robot has no expert among those loaded.
#[test]
fn a_warm_started_expert_walks_a1_to_its_goals_in_the_quadruped_eval() {
    use std::sync::Arc;
    use xnav::config::{SizeClass, WheelConfig};
    use xnav::embodiment::named_quadruped;
    use xnav::eval::{evaluate_legs, CameraChoice, LegPolicy, LegRobot, PathPlot, Protocol};
    use xnav::policy::{shipped_path, LocoPolicy};
    let mut cfg = shipped("quad_small.toml");
    cfg.sim.env.num_envs = 4;
    let start = warm_trainer(&cfg, &shipped_path(SizeClass::Small)).unwrap();
    let stem = common::scratch("quad-nav", "eval").join("expert");
    let stats = xnav::rl::trainer::IterationStats::default();
    let weights = save_checkpoint(&start, &stem, &stats, 0.0, "test").unwrap();
    let mut experts = vec![LocoPolicy::load(&weights).unwrap()];
    assert!(experts[0].navigates());
    let protocol = Protocol {
        trials: 24,
        layouts: 100,
        max_steps: 1500,
        seed: 0,
        camera: CameraChoice::Sim,
    };
    let a1 = Arc::new(named_quadruped("a1").unwrap().body);
    let robots = vec![("a1".to_string(), LegRobot::Named(a1))];
    let task = WheelConfig::shipped().task;
    let policy = LegPolicy::Experts("expert".into());
    let mut plot = PathPlot::new(&WheelConfig::shipped());
    let s = &evaluate_legs(
        &task,
        &protocol,
        &robots,
        policy,
        &mut experts,
        Some(&mut plot),
    )
    .unwrap()[0];
    assert_eq!((s.policy.as_str(), s.trials + s.infeasible), ("expert", 24));
    assert!(s.sr > 0.0, "no goal reached: {s:?}");
    assert!(s.sr <= 1.0 - s.fall_rate + 1e-9);
    assert!(s.fell_after_arrival <= s.fall_rate, "{s:?}");
    // Even layouts are obstacle fields on rough ground, odd ones the hard terrains in turn.
    let kinds: usize = s.per_kind.values().map(|k| k.trials).sum();
    assert_eq!(kinds, s.trials, "{:?}", s.per_kind);
    assert!(
        s.per_kind.contains_key("rough_obstacles") && s.per_kind.len() >= 4,
        "{:?}",
        s.per_kind
    );
    let png = stem.with_extension("png");
    plot.draw(&png).unwrap();
    let bytes = std::fs::read(&png).unwrap();
    assert!(
        bytes.starts_with(b"\x89PNG") && bytes.len() > 20_000,
        "{} bytes",
        bytes.len()
    );
    let large = vec![("big".to_string(), LegRobot::Random(SizeClass::Large))];
    let policy = LegPolicy::Experts("expert".into());
    let err =
        evaluate_legs(&task, &protocol, &large, policy, &mut experts, None).expect_err("no expert");
    assert!(
        err.to_string()
            .contains("navigation expert of the Large class"),
        "{err}"
    );

    // Beside the shipped expert, trained on both groups of layouts, the warm start as a
    // terrain expert (its layouts the hard terrains alone) walks the hard-terrain trials,
    // each as it walked it alone above; the shipped expert walks the obstacle fields.
    use xnav::config::TerrainKind;
    use xnav::policy::expert_path;
    let alone = s.trial_results.clone();
    let mut terrain = LocoPolicy::load(&weights).unwrap();
    terrain.meta.config.sim.hard_terrain.kinds = vec![
        TerrainKind::StairsUp,
        TerrainKind::StairsDown,
        TerrainKind::Blocks,
        TerrainKind::Rough,
    ];
    let mut pair = vec![
        LocoPolicy::load(&expert_path(SizeClass::Small)).unwrap(),
        terrain,
    ];
    assert!(pair[1].share_of(TerrainKind::Blocks) > pair[0].share_of(TerrainKind::Blocks));
    let policy = LegPolicy::Experts("pair".into());
    let both = &evaluate_legs(&task, &protocol, &robots, policy, &mut pair, None).unwrap()[0];
    let (mut fields, mut differ) = (0, 0);
    for (a, b) in alone.iter().zip(&both.trial_results) {
        assert_eq!(a.trial, b.trial);
        if a.kind.is_some_and(|k| k.is_obstacle_field()) {
            fields += 1;
            differ += usize::from(a != b);
        } else {
            assert_eq!(
                a, b,
                "a hard-terrain trial not walked by the terrain expert"
            );
        }
    }
    assert!(
        fields > 0 && differ > 0,
        "{differ} of {fields} obstacle-field trials changed"
    );
}
