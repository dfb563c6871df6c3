//! The vectorised environment: reproducible whatever the thread count, episodes that end and
//! reset themselves, and goals that can be reached.

use std::sync::Arc;
use xnav::bench::goal_seeking_actions;
use xnav::config::WheelConfig;
use xnav::env::{RaySource, VecEnv};
use xnav::task::Outcome;
use xnav::terrain::{Obstacle, ObstacleShape, Subfield, TerrainGrid};

fn config(n: usize) -> WheelConfig {
    let mut cfg = WheelConfig::shipped();
    cfg.env.num_envs = n;
    cfg.terrain.cols = 8;
    cfg.terrain.initial_level_max = cfg.terrain.rows - 1;
    cfg
}

/// Observations and step infos of `steps` goal-seeking steps, on a pool of `threads` threads.
fn rollout(cfg: &WheelConfig, threads: usize, steps: usize, rays: RaySource) -> Vec<u32> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| {
        let mut env = VecEnv::new(cfg, rays);
        let mut actions = vec![0.0; 2 * env.num_envs()];
        let mut trace: Vec<u32> = env.obs().iter().map(|x| x.to_bits()).collect();
        for _ in 0..steps {
            goal_seeking_actions(env.layout(), env.obs(), &mut actions);
            env.step(&actions);
            trace.extend(env.obs().iter().map(|x| x.to_bits()));
            trace.extend(
                env.infos()
                    .iter()
                    .map(|i| i.success as u32 + 2 * i.collided as u32),
            );
        }
        trace
    })
}

#[test]
fn the_same_seed_gives_bit_identical_observations_on_one_and_two_threads() {
    let mut cfg = config(48);
    cfg.env.episode_s = 1.0;
    let one = rollout(&cfg, 1, 120, RaySource::Fast);
    let two = rollout(&cfg, 2, 120, RaySource::Fast);
    assert!(one == two, "the thread count changed the observations");
    let camera_one = rollout(&config(8), 1, 10, RaySource::Camera);
    let camera_two = rollout(&config(8), 2, 10, RaySource::Camera);
    assert!(
        camera_one == camera_two,
        "the thread count changed the camera rays"
    );
    cfg.env.seed += 1;
    assert!(
        rollout(&cfg, 2, 120, RaySource::Fast) != two,
        "another seed, other numbers"
    );
}

#[test]
fn episodes_end_at_the_time_limit_and_reset() {
    let mut cfg = config(16);
    cfg.env.episode_s = 0.5;
    let mut env = VecEnv::new(&cfg, RaySource::Fast);
    let steps = cfg.episode_steps() as usize;
    let first: Vec<_> = (0..16).map(|i| *env.episode(i)).collect();
    let actions = vec![0.0; 32];
    for k in 1..=steps {
        env.step(&actions);
        let done = env
            .infos()
            .iter()
            .filter(|i| i.outcome == Outcome::TimeOut)
            .count();
        assert_eq!(done, if k == steps { 16 } else { 0 }, "step {k}");
    }
    let l = env.layout().clone();
    for (i, was) in first.iter().enumerate() {
        assert_eq!(
            env.obs()[i * l.len + l.time_left],
            1.0,
            "env {i} restarted its clock"
        );
        assert_eq!(env.episode(i).step, 0);
        // Commanded to stand still, each body ended its episode where it started.
        let d0 = was.distance_to_goal(was.start);
        assert!((env.infos()[i].final_distance - d0).abs() < 0.01, "env {i}");
        assert!(!env.infos()[i].success);
        assert_ne!(env.episode(i).goal, was.goal, "env {i} drew a new goal");
    }
}

#[test]
fn sampled_goals_are_reachable_clear_of_obstacles_and_at_the_configured_distance() {
    let cfg = config(1);
    let grid = TerrainGrid::generate(&cfg.terrain, cfg.sensors.ground_threshold);
    let mut rng = <rand_chacha::ChaCha8Rng as rand::SeedableRng>::seed_from_u64(3);
    let mut in_range = 0;
    let mut total = 0;
    for field in &grid.subfields {
        for _ in 0..50 {
            let start = field.sample_start(0.3, &mut rng);
            let goal = field.sample_goal(start, cfg.task.goal_distance, &mut rng);
            let c = field
                .raster
                .cell_of(goal.0, goal.1)
                .expect("goal on the subfield");
            assert!(
                field.raster.clearance(c) > cfg.terrain.clearance,
                "goal next to an obstacle"
            );
            assert!(field.is_reachable(goal.0, goal.1));
            let d = (goal.0 - start.0).hypot(goal.1 - start.1);
            total += 1;
            if d >= cfg.task.goal_distance[0] && d <= cfg.task.goal_distance[1] {
                in_range += 1;
            }
        }
    }
    assert!(
        in_range as f32 >= 0.99 * total as f32,
        "{in_range} of {total} at the distance"
    );
}

#[test]
fn a_goal_is_never_placed_where_no_path_leads() {
    // A closed ring of boxes around (8, 8): the inside is free but cut off from the start zone.
    let cfg = config(1);
    let ring: Vec<Obstacle> = (0..4)
        .map(|k| {
            let (dx, dy, hx, hy) = [
                (1.0, 0.0, 0.1, 1.1),
                (-1.0, 0.0, 0.1, 1.1),
                (0.0, 1.0, 1.1, 0.1),
                (0.0, -1.0, 1.1, 0.1),
            ][k];
            Obstacle {
                shape: ObstacleShape::Box { hx, hy },
                x: 8.0 + dx,
                y: 8.0 + dy,
                yaw: 0.0,
                height: 0.5,
            }
        })
        .collect();
    let field = Subfield::from_obstacles(&cfg.terrain, 0, ring, cfg.sensors.ground_threshold);
    assert!(!field.is_reachable(8.0, 8.0));
    let mut rng = <rand_chacha::ChaCha8Rng as rand::SeedableRng>::seed_from_u64(0);
    for _ in 0..2000 {
        let g = field.sample_goal((5.0, 5.0), [0.5, 8.0], &mut rng);
        let inside = (g.0 - 8.0).abs() < 1.0 && (g.1 - 8.0).abs() < 1.0;
        assert!(!inside, "goal {g:?} inside the closed ring");
    }
}

#[test]
fn envs_share_a_terrain_and_spread_over_its_levels() {
    let cfg = config(48);
    let terrain = Arc::new(TerrainGrid::generate(
        &cfg.terrain,
        cfg.sensors.ground_threshold,
    ));
    let env = VecEnv::with_terrain(&cfg, terrain, RaySource::Fast);
    let mut per_level = vec![0; cfg.terrain.rows];
    for i in 0..env.num_envs() {
        per_level[env.subfield(i).level] += 1;
    }
    assert!(
        per_level.iter().all(|&n| n == 48 / cfg.terrain.rows),
        "{per_level:?}"
    );
}

/// Distillation's camera diversity: each training episode sees through a camera drawn from the
/// ranges, so a 40° camera leaves every bearing beyond its view at the far clamp, through the
/// episodes that follow, while a 90° one sees obstacles at the edges of the unified view.
#[test]
fn training_envs_see_each_episode_through_the_camera_they_drew() {
    use xnav::env::CameraDraw;
    use xnav::obs::{ray_bearing, RAYS, RAY_MAX};
    let mut cfg = config(32);
    cfg.env.episode_s = 0.5;
    let outer = |env: &VecEnv| {
        let l = env.layout();
        let mut seen = 0;
        for row in env.obs().chunks_exact(l.len) {
            let rays = &row[l.rays.clone()];
            seen += (0..RAYS)
                .filter(|&i| ray_bearing(i).abs() > 25f32.to_radians() && rays[i] < RAY_MAX)
                .count();
        }
        seen
    };
    for (hfov, narrow) in [(40f32, true), (90f32, false)] {
        let draw = CameraDraw {
            hfov: [hfov.to_radians(); 2],
            height: Some([0.1, 0.3]),
            pitch: Some([0.0, 0.3]),
        };
        let mut env = VecEnv::training_with_cameras(&cfg, draw);
        let mut actions = vec![0.0; 2 * env.num_envs()];
        let mut seen = outer(&env);
        for _ in 0..60 {
            goal_seeking_actions(env.layout(), env.obs(), &mut actions);
            env.step(&actions);
            seen += outer(&env);
        }
        assert_eq!(
            seen == 0,
            narrow,
            "{hfov}°: {seen} outer rays saw an obstacle"
        );
    }
}
