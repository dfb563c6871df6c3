//! The simulation step: env-steps per second of the vectorised wheeled environment, each a
//! 0.02 s control step of 4 physics substeps with the height scan and 128 unified rays; the
//! fast raster rays at N = 1, 64 and 1024, the depth-camera rays separately.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use std::time::Duration;
use xnav::bench::goal_seeking_actions;
use xnav::config::WheelConfig;
use xnav::env::{RaySource, VecEnv};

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

fn sim_step(c: &mut Criterion) {
    step(c, "sim_step_fast_rays", RaySource::Fast, &[1, 64, 1024]);
    step(c, "sim_step_camera_rays", RaySource::Camera, &[1, 64]);
}

criterion_group!(benches, sim_step);
criterion_main!(benches);
