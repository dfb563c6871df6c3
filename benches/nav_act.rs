//! Nav-ACT's cost: inference latency at batch 1 on one core (a 50 Hz loop has 20 ms), inference
//! throughput at batch 1024, and one training step (forward, backward, AdamW) at the configured
//! batch, for the shipped configs/distill.toml and the paper's sizes (configs/paper).

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use rand::SeedableRng;
use std::time::Duration;
use xnav::config::DistillConfig;
use xnav::distill::{Batch, Learner};
use xnav::nn::{device, train_device, NavAct, Normalizer};
use xnav::obs::{UnifiedLayout, UNIFIED_ACTION};

fn configs() -> Vec<(&'static str, DistillConfig)> {
    let paper: DistillConfig = xnav::config::parse(
        include_str!("../configs/paper/distill.toml"),
        std::path::Path::new("configs/paper/distill.toml"),
    )
    .expect("the paper's distill.toml is valid");
    vec![("shipped", DistillConfig::shipped()), ("paper", paper)]
}

fn windows(n: usize, cfg: &DistillConfig, obs: usize) -> Vec<f32> {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(0);
    (0..n * cfg.nav_act.obs_frames * obs)
        .map(|_| rand::Rng::random_range(&mut rng, -1.0..1.0))
        .collect()
}

fn inference(c: &mut Criterion) {
    let one_core = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .expect("a one-thread pool");
    let mut group = c.benchmark_group("nav_act_inference");
    group
        .sample_size(20)
        .measurement_time(Duration::from_secs(4));
    for (name, cfg) in configs() {
        let obs = UnifiedLayout::new(cfg.nav_act.history).len;
        let net = NavAct::new(obs, &cfg.nav_act, &device());
        for n in [1usize, 1024] {
            let shape = [n, cfg.nav_act.obs_frames, obs];
            let data = windows(n, &cfg, obs);
            let run = || {
                let w = burn::tensor::Tensor::<3>::from_data(
                    burn::tensor::TensorData::new(data.clone(), shape),
                    &device(),
                );
                xnav::nn::values(net.forward(w))
            };
            group.throughput(Throughput::Elements(n as u64));
            let id = BenchmarkId::new(
                name,
                format!("batch{n}{}", if n == 1 { "_one_core" } else { "" }),
            );
            group.bench_function(id, |b| {
                if n == 1 {
                    b.iter(|| one_core.install(run))
                } else {
                    b.iter(run)
                }
            });
        }
    }
    group.finish();
}

fn training_step(c: &mut Criterion) {
    let mut group = c.benchmark_group("nav_act_train_step");
    group
        .sample_size(10)
        .measurement_time(Duration::from_secs(8));
    for (name, cfg) in configs() {
        let obs = UnifiedLayout::new(cfg.nav_act.history).len;
        let dev = train_device();
        let mut learner = Learner::new(NavAct::new(obs, &cfg.nav_act, &dev), &cfg, obs, dev);
        let b = cfg.dagger.batch;
        let chunk = cfg.nav_act.chunk * UNIFIED_ACTION;
        let norm = Normalizer::new(obs);
        let data = windows(b, &cfg, obs);
        group.throughput(Throughput::Elements(b as u64));
        group.bench_function(BenchmarkId::new(name, format!("batch{b}")), |bench| {
            bench.iter(|| {
                learner.step(
                    Batch {
                        windows: data.clone(),
                        labels: vec![0.5; b * chunk],
                        masks: vec![1.0; b * chunk],
                        n: b,
                    },
                    &norm,
                    cfg.dagger.learning_rate,
                )
            })
        });
    }
    group.finish();
}

criterion_group!(benches, inference, training_step);
criterion_main!(benches);
