//! The locomotion task on the quadruped envs: one trainer drives wheels and legs alike, falls
//! end episodes and count as failures, a standing body is paid and stays up, commands reach
//! the observation.

mod common;

use rand::{Rng, SeedableRng};
use std::sync::Arc;
use xnav::config::{load, LocoConfig, QuadrupedConfig, SizeClass, TerrainKind, WheelConfig};
use xnav::embodiment::{named_quadruped, JOINTS};
use xnav::env::{Bodies, QuadStart, QuadrupedEnv, TrainEnv};
use xnav::rl::runner::{resume_trainer, save_checkpoint, warm_trainer};
use xnav::rl::Trainer;
use xnav::task::Fall;
use xnav::terrain::HardGrid;

/// The shipped small-class locomotion file with a few envs, small terrain and tiny networks.
fn tiny_loco() -> LocoConfig {
    let path = std::path::Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/configs/quad_loco_small.toml"
    ));
    let mut cfg: LocoConfig = load(path).unwrap();
    cfg.sim.env.num_envs = 6;
    cfg.sim.terrain.rows = 3;
    cfg.sim.terrain.cols = 5;
    cfg.ppo.steps_per_env = 8;
    cfg.ppo.epochs = 1;
    cfg.ppo.minibatches = 2;
    cfg.policy.actor_hidden = vec![16];
    cfg.policy.critic_hidden = vec![16];
    cfg
}

fn go2_env(kind: TerrainKind, n: usize) -> QuadrupedEnv {
    let mut cfg = QuadrupedConfig::shipped();
    cfg.env.num_envs = n;
    let go2 = Arc::new(named_quadruped("go2").unwrap().body);
    let grid = Arc::new(HardGrid::of_kind(&cfg.terrain, &cfg.hard_terrain, kind));
    QuadrupedEnv::new(&cfg, grid, Bodies::Named(go2), false).unwrap()
}

/// The same trainer, checkpoint and resume code runs a wheeled and a quadruped task: each
/// iteration steps every env `steps_per_env` times, and a resumed quadruped run continues its
/// count and its normaliser; a warm start takes its weights into a fresh run.
#[test]
fn one_trainer_runs_wheels_and_legs_and_resumes_both() {
    let loco = tiny_loco();
    let mut legs = Trainer::new(&loco).unwrap();
    assert_eq!(legs.layout.len, 30 + 3 + 4 + 12 + 12 + 17 * 11);
    let a = legs.iteration();
    let b = legs.iteration();
    assert_eq!(b.env_steps, 2 * 6 * 8);
    assert!(a.mean_return.is_nan() || a.mean_return >= 0.0);
    let stem = common::scratch("loco", "resume").join("iter_2");
    let weights = save_checkpoint(&legs, &stem, &b, 1.0, "test").unwrap();
    xnav::run::checkpoint::seal(&stem, 2).unwrap();
    let (resumed, state) = resume_trainer(&loco, &weights).unwrap();
    assert_eq!(state.iteration, 2);
    assert_eq!(resumed.normalizer, legs.normalizer);
    assert_eq!(resumed.layout, legs.layout);
    // A warm start takes the weights, and nothing else, into a fresh run of the other class,
    // its action noise rescaled onto that class's action scale.
    let mut large = loco.clone();
    large.sim.bodies.class = SizeClass::Large;
    let warm = warm_trainer(&large, &weights).unwrap();
    assert_eq!(warm.iteration, 0);
    assert_ne!(legs.ppo.model.std(), vec![loco.policy.init_std; JOINTS]);
    let ratio = loco.sim.small.action_scale / loco.sim.large.action_scale;
    for (w, l) in warm.ppo.model.std().iter().zip(legs.ppo.model.std()) {
        assert!((w - ratio * l).abs() < 1e-6, "{w} against {ratio} x {l}");
    }
    assert_eq!(warm.normalizer.count, 0);

    let mut wheels = WheelConfig::shipped();
    wheels.env.num_envs = 4;
    wheels.terrain.cols = 2;
    wheels.ppo.steps_per_env = 4;
    wheels.policy.actor_hidden = vec![8];
    wheels.policy.critic_hidden = vec![8];
    let mut w = Trainer::new(&wheels).unwrap();
    assert_eq!(w.iteration().env_steps, 16);
    // A wheeled checkpoint is not a quadruped one.
    let wstem = common::scratch("loco", "foreign").join("iter_1");
    let s = w.iteration();
    let wweights = save_checkpoint(&w, &wstem, &s, 1.0, "test").unwrap();
    xnav::run::checkpoint::seal(&wstem, 1).unwrap();
    let err = resume_trainer(&loco, &wweights)
        .err()
        .expect("a foreign checkpoint");
    assert!(err.to_string().contains("iter_1"), "{err}");
}

/// Sampled FE bodies standing still (zero actions) under a zero command and their nominal
/// gains stay up for 5 s and are paid for every step of it (tracking in full, all feet in
/// stance); flailing at the action clip makes bodies fall, and each fall ends its episode as
/// a failure.
#[test]
fn standing_is_paid_and_falls_end_episodes_as_failures() {
    let mut cfg = tiny_loco();
    cfg.sim.bodies.layouts = vec![xnav::embodiment::LegLayout::Fe];
    cfg.command.lin_vel_x = [0.0, 0.0];
    cfg.command.lin_vel_y = [0.0, 0.0];
    cfg.command.ang_vel_z = [0.0, 0.0];
    cfg.sim.domain_rand.push_velocity = 0.0;
    cfg.sim.domain_rand.gain_factor = [1.0, 1.0];
    cfg.sim.hard_terrain.kinds = vec![TerrainKind::Flat];
    let mut env = QuadrupedEnv::training(&cfg, false).unwrap();
    let n = env.num_envs();
    let zero = vec![0.0; JOINTS * n];
    let mut paid = 0;
    for _ in 0..250 {
        TrainEnv::step(&mut env, &zero);
        for t in env.transitions() {
            assert!(!t.done || t.success, "a standing body fell");
            paid += (t.reward > 0.0) as usize;
        }
    }
    assert!(paid > 240 * n, "{paid} of {} steps paid", 250 * n);

    let mut falls = 0;
    flail(&mut env, 200, 3, |env| {
        for (t, i) in env.transitions().iter().zip(env.infos()) {
            assert_eq!(i.fell() || i.blew_up, t.done && !t.success);
            if i.fell() {
                assert!(i.reset && t.done);
                falls += 1;
            }
        }
    });
    assert!(falls > 0, "no fall in 200 steps at the action clip");
}

/// `steps` steps of `env` flailing at the action clip (actions uniform in ±4 from `seed`),
/// `after` called after each.
fn flail(env: &mut QuadrupedEnv, steps: usize, seed: u64, mut after: impl FnMut(&QuadrupedEnv)) {
    let n = env.num_envs();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    for _ in 0..steps {
        let wild: Vec<f32> = (0..JOINTS * n)
            .map(|_| rng.random_range(-4.0..4.0))
            .collect();
        TrainEnv::step(env, &wild);
        after(env);
    }
}

/// Knee falls seen in `steps` steps of `env` flailing.
fn knee_falls(env: &mut QuadrupedEnv, steps: usize) -> usize {
    let mut falls = 0;
    flail(env, steps, 5, |env| {
        falls += env
            .infos()
            .iter()
            .filter(|i| i.fall == Some(Fall::Knee))
            .count();
    });
    falls
}

/// A knee on the ground ends a training episode unless the file's `[termination]` lets it
/// be, and ends an evaluation's trial whatever the file says.
#[test]
fn knees_end_training_episodes_where_the_file_says_and_trials_always() {
    let mut cfg = tiny_loco();
    cfg.sim.domain_rand.push_velocity = 0.0;
    cfg.sim.hard_terrain.kinds = vec![TerrainKind::Flat];
    let ended = knee_falls(&mut QuadrupedEnv::training(&cfg, false).unwrap(), 300);
    assert!(
        ended > 0,
        "no knee on the ground in 300 steps at the action clip"
    );
    cfg.termination.knee = false;
    assert_eq!(
        knee_falls(&mut QuadrupedEnv::training(&cfg, false).unwrap(), 300),
        0
    );

    let go2 = Arc::new(named_quadruped("go2").unwrap().body);
    let grid = Arc::new(HardGrid::of_kind(
        &cfg.sim.terrain,
        &cfg.sim.hard_terrain,
        TerrainKind::Flat,
    ));
    let c = 0.5 * cfg.sim.terrain.subfield_size;
    let starts: Vec<QuadStart> = (0..12)
        .map(|k| QuadStart {
            body: go2.clone(),
            field: 0,
            pose: (c, c, 0.0),
            stream: k,
            goal: (c + 2.0, c),
            v_ref: 0.5,
        })
        .collect();
    let mut trials = QuadrupedEnv::trials(&cfg.sim, grid, &starts, false, Some(&cfg)).unwrap();
    assert!(knee_falls(&mut trials, 300) > 0, "no trial ended on a knee");
}

/// A command set on an env is in its observation row, and a walking policy's row tells the
/// command apart from the gait clock.
#[test]
fn a_set_command_is_in_the_observation() {
    let mut env = go2_env(TerrainKind::Flat, 2);
    env.set_command(1, [0.7, -0.1, 0.3]);
    let l = env.layout().clone();
    let row = |e: &QuadrupedEnv, i: usize| e.obs()[i * l.len..(i + 1) * l.len].to_vec();
    assert_eq!(&row(&env, 1)[l.command.clone()], &[0.7, -0.1, 0.3]);
    env.step(&[0.0; 2 * JOINTS]);
    assert_eq!(&row(&env, 1)[l.command.clone()], &[0.7, -0.1, 0.3]);
    assert_eq!(&row(&env, 0)[l.command.clone()], &[0.0, 0.0, 0.0]);
    assert!(l.rays.is_empty());
}

/// The legs' evaluation end to end on a tiny case: DWA walked by a (barely trained)
/// locomotion checkpoint on Go2; every trial ends, each fall is a failed trial of class
/// `fell`, and the summary's fall rate counts them, as do its falls by cause.
#[test]
fn quadruped_eval_runs_dwa_through_a_locomotion_policy_and_counts_falls() {
    use xnav::config::{DwaConfig, SizeClass};
    use xnav::eval::{evaluate_legs, CameraChoice, LegPolicy, LegRobot, Protocol, TrialClass};
    use xnav::policy::{Dwa, LocoPolicy};
    let mut legs = Trainer::new(&tiny_loco()).unwrap();
    let stats = legs.iteration();
    let stem = common::scratch("loco", "eval").join("loco");
    let weights = save_checkpoint(&legs, &stem, &stats, 1.0, "test").unwrap();
    let mut locos = vec![LocoPolicy::load(&weights).unwrap()];
    assert_eq!(locos[0].class(), SizeClass::Small);
    let protocol = Protocol {
        trials: 6,
        layouts: 100,
        max_steps: 150,
        seed: 0,
        camera: CameraChoice::Sim,
    };
    let go2 = Arc::new(named_quadruped("go2").unwrap().body);
    let robots = vec![("go2".to_string(), LegRobot::Named(go2))];
    let task = WheelConfig::shipped().task;
    let mut dwa = Dwa::new(DwaConfig::shipped());
    let modular = LegPolicy::Modular(&mut dwa);
    let s = &evaluate_legs(&task, &protocol, &robots, modular, &mut locos, None).unwrap()[0];
    assert_eq!(s.trials + s.infeasible, 6);
    let fell = s.classes[&TrialClass::Fell];
    assert!(
        (s.fall_rate - fell).abs() < 1e-9,
        "{} vs {fell}",
        s.fall_rate
    );
    assert!(s.sr <= 1.0 - s.fall_rate + 1e-9);
    let by_cause: f64 = s.falls_by_cause.values().sum();
    assert!(
        (by_cause - s.fall_rate).abs() < 1e-9,
        "{:?} vs {}",
        s.falls_by_cause,
        s.fall_rate
    );
    // The large class has no policy among those loaded: one line saying so.
    let large = vec![("big".to_string(), LegRobot::Random(SizeClass::Large))];
    let modular = LegPolicy::Modular(&mut dwa);
    let err = evaluate_legs(&task, &protocol, &large, modular, &mut locos, None)
        .expect_err("no large policy");
    assert!(err.to_string().contains("Large"), "{err}");
}

/// The shipped locomotion policies walk Go2 (issue 15's check) and ANYmal B as built: on
/// flat ground, commanded 0.5 m/s forward, neither falls within 6 s, the mean forward
/// speed of the last 5 s is within 20 % of the command and the base walks at 0.8–1.1 of its
/// standing height over the ground (Go2 0.89, ANYmal B 0.95: not crouched). (A1 walks 21.6 % fast at this step
/// of the evaluation's physics, 4 × 0.005 s, and 17.7 % at the 2 × 0.01 s its policy trained
/// at: README, "One physics for every policy".)
#[test]
fn the_shipped_locomotion_policies_walk_the_named_robots_at_half_a_metre_per_second() {
    use xnav::eval::tracking::{track, TrackingSpec};
    use xnav::policy::LocoPolicy;
    let spec = TrackingSpec {
        ground: TerrainKind::Flat,
        episodes: 8,
        speeds: [0.5, 0.5],
        settle_s: 1.0,
        measure_s: 5.0,
        seed: 0,
    };
    for (class, robots) in [
        (SizeClass::Small, &["go2"][..]),
        (SizeClass::Large, &["anymal_b"][..]),
    ] {
        let mut policy = LocoPolicy::shipped(class).unwrap();
        for &name in robots {
            let body = Arc::new(named_quadruped(name).unwrap().body);
            let t = track(&mut policy, name, body, &spec).unwrap();
            assert_eq!(t.falls, 0, "{name}: {t:?}");
            assert!(t.mean_speed_error < 0.2, "{name}: {t:?}");
            assert!((0.8..=1.1).contains(&t.mean_height_ratio), "{name}: {t:?}");
        }
    }
}
