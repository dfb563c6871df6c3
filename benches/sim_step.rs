//! The simulation step: env-steps per second of the vectorised wheeled environment, each a
//! 0.02 s control step of 4 physics substeps with the height scan and 128 unified rays; the
//! fast raster rays at N = 1, 64 and 1024, the depth-camera rays separately, and the physics
//! step alone. Then the same for quadrupeds trotting under PD on flat and on rough ground
//! (4 rapier steps of 0.005 s per control step), and one quadruped's physics step.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use std::sync::Arc;
use std::time::Duration;
use xnav::bench::{goal_seeking_actions, trot_actions};
use xnav::config::{QuadrupedConfig, TerrainKind, WheelConfig};
use xnav::embodiment::{named_quadruped, WheeledBody, JOINTS};
use xnav::env::{Bodies, QuadrupedEnv, RaySource, VecEnv};
use xnav::physics::{ground_colliders, Dynamics, QuadrupedSim, WheeledSim};
use xnav::terrain::{HardGrid, TerrainGrid};

fn step(c: &mut Criterion, name: &str, rays: RaySource, sizes: &[usize]) {
    let mut group = c.benchmark_group(name);
    group
        .sample_size(10)
        .measurement_time(Duration::from_secs(5));
    for &n in sizes {
        let mut cfg = WheelConfig::shipped();
        cfg.env.num_envs = n;
        let mut env = VecEnv::new(&cfg, rays);
        let mut actions = vec![0.0; 2 * n];
        group.throughput(Throughput::Elements(n as u64));
        group.bench_with_input(BenchmarkId::from_parameter(n), &n, |b, _| {
            b.iter(|| {
                goal_seeking_actions(env.layout(), env.obs(), &mut actions);
                env.step(&actions);
            })
        });
    }
    group.finish();
}

/// Physics alone, on one core: one body's control step among the obstacles of a subfield of
/// the hardest level, driving a circle through them.
fn physics_step(c: &mut Criterion) {
    let cfg = WheelConfig::shipped();
    let terrain = TerrainGrid::generate(&cfg.terrain, cfg.sensors.ground_threshold);
    let field = &terrain.subfields[terrain.index(cfg.terrain.rows - 1, 0)];
    let mut rng = <rand_chacha::ChaCha8Rng as rand::SeedableRng>::seed_from_u64(0);
    let body = WheeledBody::sample(&cfg.embodiment, &mut rng);
    let mut sim = WheeledSim::configured(&body, &cfg.env);
    sim.set_obstacles(&field.obstacles);
    let c0 = 0.5 * field.size();
    sim.place(c0, c0, 0.0);
    c.bench_function("physics_step", |b| b.iter(|| sim.step((1.0, 0.5))));
}

/// Quadrupeds of the small class trotting in place on `kind`, with the height scan and the
/// fast rays.
fn quadruped_step(c: &mut Criterion, name: &str, kind: TerrainKind, sizes: &[usize]) {
    let mut group = c.benchmark_group(name);
    group
        .sample_size(10)
        .measurement_time(Duration::from_secs(5));
    for &n in sizes {
        let mut cfg = QuadrupedConfig::shipped();
        cfg.env.num_envs = n;
        let grid = Arc::new(HardGrid::of_kind(&cfg.terrain, &cfg.hard_terrain, kind));
        let bodies = Bodies::Sampled(Box::new(cfg.small.clone()), cfg.bodies.layouts.clone());
        let mut env =
            QuadrupedEnv::new(&cfg, grid, bodies, true).expect("the shipped ranges stand");
        let mut actions = vec![0.0; JOINTS * n];
        group.throughput(Throughput::Elements(n as u64));
        group.bench_with_input(BenchmarkId::from_parameter(n), &n, |b, _| {
            b.iter(|| {
                trot_actions(env.layout(), env.obs(), &mut actions);
                env.step(&actions);
            })
        });
    }
    group.finish();
}

/// Physics alone, on one core: Go2 holding its default pose on flat ground, one control step.
fn quadruped_physics_step(c: &mut Criterion) {
    let cfg = QuadrupedConfig::shipped();
    let grid = HardGrid::of_kind(&cfg.terrain, &cfg.hard_terrain, TerrainKind::Flat);
    let go2 = named_quadruped("go2").expect("go2 is shipped").body;
    let z = go2.standing_height();
    let pose =
        rapier3d::prelude::Pose::from_translation(rapier3d::prelude::Vector::new(5.0, 5.0, z));
    let pose_q = go2.default_pose;
    let mut sim = QuadrupedSim::new(
        Arc::new(go2),
        &ground_colliders(&grid.fields[0]),
        &cfg.env,
        Dynamics::default(),
        pose,
        &pose_q,
    );
    c.bench_function("quadruped_physics_step", |b| b.iter(|| sim.step(&pose_q)));
}

fn sim_step(c: &mut Criterion) {
    physics_step(c);
    step(c, "sim_step_fast_rays", RaySource::Fast, &[1, 64, 1024]);
    step(c, "sim_step_camera_rays", RaySource::Camera, &[1, 64, 1024]);
    step(
        c,
        "sim_step_rendered_camera_rays",
        RaySource::RenderedCamera,
        &[1, 64],
    );
    quadruped_physics_step(c);
    quadruped_step(c, "quadruped_step_flat", TerrainKind::Flat, &[1, 64, 1024]);
    quadruped_step(
        c,
        "quadruped_step_rough",
        TerrainKind::Rough,
        &[1, 64, 1024],
    );
}

criterion_group!(benches, sim_step);
criterion_main!(benches);
