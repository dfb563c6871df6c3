//! PPO as a whole: it learns a small task within a bounded number of iterations, and its
//! checkpoints load back to the same actions and resume to the same next update.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use xnav::config::{ActivationKind, NetConfig, WheelConfig};
use xnav::env::TrainEnv;
use xnav::nn::{device, matrix, sample_component, train_device, values, ActorCritic};
use xnav::policy::{Embodiment, Expert, Policy};
use xnav::rl::ppo::Ppo;
use xnav::rl::runner::{resume_trainer, save_checkpoint};
use xnav::rl::storage::Rollout;
use xnav::rl::Trainer;

fn net(hidden: Vec<usize>) -> NetConfig {
    NetConfig {
        actor_hidden: hidden.clone(),
        critic_hidden: hidden,
        activation: ActivationKind::Relu,
        init_std: 0.5,
        action_deadband: 0.0,
        reverse_share: 1.0,
    }
}

/// A contextual bandit: observe x ∈ [−1, 1]², earn −‖a − (x₀, −x₁)‖², one step per episode.
/// Fills `rollout` by sampling the current policy and returns the mean squared error of its
/// mean action.
fn bandit_rollout(ppo: &Ppo, rollout: &mut Rollout, rng: &mut ChaCha8Rng) -> f32 {
    let n = rollout.len();
    let obs: Vec<f32> = (0..2 * n).map(|_| rng.random_range(-1.0..1.0)).collect();
    let model = ppo.inference();
    let t = matrix(obs.clone(), n, 2, &device());
    let means = values(model.policy(t.clone()).mean);
    let vals = values(model.value(t));
    let log_std: Vec<f32> = model.std().iter().map(|s| s.ln()).collect();
    let mut err = 0.0;
    for i in 0..n {
        let target = [obs[2 * i], -obs[2 * i + 1]];
        let mut lp = 0.0;
        let mut reward = 0.0;
        for k in 0..2 {
            let (a, term) = sample_component(means[2 * i + k], log_std[k], rng);
            lp += term;
            rollout.actions[2 * i + k] = a;
            rollout.means[2 * i + k] = means[2 * i + k];
            reward -= (a - target[k]).powi(2);
            err += (means[2 * i + k] - target[k]).powi(2);
        }
        rollout.log_probs[i] = lp;
        rollout.values[i] = vals[i];
        rollout.rewards[i] = reward;
        rollout.dones[i] = true;
    }
    rollout.obs.copy_from_slice(&obs);
    rollout.log_std = log_std;
    rollout.compute_returns(&vec![0.0; n], 0.99, 0.95);
    err / n as f32
}

/// A warm start's critic warm-up (`ppo.critic_warmup`): updates without the actor fit the
/// critic to the new returns and leave the policy it took over, its noise and the learning
/// rate as they were.
#[test]
fn a_critic_only_update_leaves_the_actor_and_fits_the_value() {
    let cfg = WheelConfig::shipped().ppo;
    let dev = train_device();
    dev.seed(5);
    let model = ActorCritic::new(2, 2, &net(vec![32, 32]), &dev);
    let mut ppo = Ppo::new(model, cfg, dev);
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let mut rollout = Rollout::new(1, 512, 2, 2);
    bandit_rollout(&ppo, &mut rollout, &mut rng);
    let probe = matrix(rollout.obs[..64].to_vec(), 32, 2, &device());
    let before = ppo.inference();
    let (means, std) = (values(before.policy(probe.clone()).mean), before.std());
    let value_error = |ppo: &Ppo, rollout: &Rollout| {
        let obs = matrix(rollout.obs.clone(), 512, 2, &device());
        let v = values(ppo.inference().value(obs));
        v.iter()
            .zip(&rollout.returns)
            .map(|(v, r)| (v - r).powi(2))
            .sum::<f32>()
            / 512.0
    };
    let (first, lr) = (value_error(&ppo, &rollout), ppo.learning_rate);
    // The learning curve still shows the policy's entropy, Σ (ln σ + ½(1 + ln 2π)).
    let entropy: f32 = std
        .iter()
        .map(|s| s.ln() + 0.5 * (1.0 + (2.0 * std::f32::consts::PI).ln()))
        .sum();
    for _ in 0..30 {
        let stats = ppo.update(&rollout, &mut rng, false);
        assert!(
            (stats.entropy - entropy).abs() < 1e-4,
            "{} against {entropy}",
            stats.entropy
        );
        bandit_rollout(&ppo, &mut rollout, &mut rng);
    }
    let after = ppo.inference();
    assert_eq!(values(after.policy(probe).mean), means);
    assert_eq!(after.std(), std);
    assert_eq!(ppo.learning_rate, lr);
    let last = value_error(&ppo, &rollout);
    // The returns' own variance given x is about 0.9 of the first error's 1.6.
    assert!(last < 0.7 * first, "value error {first} -> {last}");
}

#[test]
fn ppo_learns_a_contextual_bandit_in_a_few_dozen_iterations() {
    let cfg = WheelConfig::shipped().ppo;
    let dev = train_device();
    dev.seed(3);
    let model = ActorCritic::new(2, 2, &net(vec![32, 32]), &dev);
    let mut ppo = Ppo::new(model, cfg, dev);
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let mut rollout = Rollout::new(1, 512, 2, 2);
    let first = bandit_rollout(&ppo, &mut rollout, &mut rng);
    let mut last = first;
    for _ in 0..60 {
        ppo.update(&rollout, &mut rng, true);
        last = bandit_rollout(&ppo, &mut rollout, &mut rng);
    }
    // The untrained mean action is about 0, so its error is about E‖x‖² = 2/3.
    assert!(first > 0.3, "{first}");
    assert!(
        last < 0.05,
        "error of the mean action after 60 iterations: {last} (from {first})"
    );
}

fn tiny_config() -> WheelConfig {
    let mut cfg = WheelConfig::shipped();
    cfg.env.num_envs = 8;
    cfg.terrain.cols = 2;
    cfg.ppo.steps_per_env = 8;
    cfg.ppo.minibatches = 2;
    cfg.ppo.epochs = 2;
    cfg.policy = net(vec![16]);
    cfg
}

fn scratch(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("xnav-ppo-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn a_saved_expert_loads_back_to_the_same_actions() {
    let cfg = tiny_config();
    let mut trainer = Trainer::new(&cfg).unwrap();
    let stats = trainer.iteration();
    let stem = scratch("save").join("expert");
    let weights = save_checkpoint(&trainer, &stem, &stats, 1.0, "test").unwrap();

    let mut loaded = Expert::load(&weights).unwrap();
    let mut original = Expert::new(
        trainer.ppo.inference(),
        trainer.meta("test".into(), serde_json::Value::Null),
        "original".into(),
    );
    let env = &mut trainer.env.env;
    let n = env.num_envs();
    let robots: Vec<Embodiment> = (0..n)
        .map(|i| Embodiment {
            body: env.body(i).clone(),
            ray_origin: (0.0, 0.0),
            walked: false,
        })
        .collect();
    let live = vec![true; n];
    let (mut a, mut b) = (vec![0.0; 2 * n], vec![0.0; 2 * n]);
    for _ in 0..3 {
        loaded.reset(&robots, cfg.env.control_dt);
        original.reset(&robots, cfg.env.control_dt);
        loaded.act(env.layout(), env.obs(), &live, &mut a);
        original.act(env.layout(), env.obs(), &live, &mut b);
        assert_eq!(a, b);
        env.step(&a);
    }
    assert!(a.iter().any(|&x| x != 0.0));
}

#[test]
fn a_resumed_run_makes_the_same_next_update() {
    let cfg = tiny_config();
    let mut run = Trainer::new(&cfg).unwrap();
    let mut stats = run.iteration();
    stats = {
        let s = run.iteration();
        assert_eq!(s.iteration, stats.iteration + 1);
        s
    };
    let stem = scratch("resume").join("iter_2");
    let weights = save_checkpoint(&run, &stem, &stats, 2.0, "test").unwrap();
    xnav::run::checkpoint::seal(&stem, 2).unwrap();
    let (mut resumed, state) = resume_trainer(&cfg, &weights).unwrap();
    assert_eq!(state.iteration, 2);
    assert_eq!(resumed.iteration, run.iteration);
    assert_eq!(resumed.ppo.learning_rate, run.ppo.learning_rate);
    assert_eq!(resumed.normalizer, run.normalizer);
    assert_eq!(resumed.env.exploration(), run.env.exploration());

    // The same rollout and minibatch order give bit-identical updates: weights, Adam's moments
    // and the schedule all came back.
    let mut rng = ChaCha8Rng::seed_from_u64(9);
    let mut rollout = Rollout::new(4, 16, run.layout.len, 2);
    for x in rollout.obs.iter_mut().chain(rollout.actions.iter_mut()) {
        *x = rng.random_range(-1.0..1.0);
    }
    for i in 0..rollout.len() {
        rollout.rewards[i] = rng.random_range(-1.0..1.0);
        rollout.log_probs[i] = -2.0;
    }
    rollout.log_std = run.ppo.model.std().iter().map(|s| s.ln()).collect();
    rollout.compute_returns(&[0.0; 16], 0.99, 0.95);
    let a = run
        .ppo
        .update(&rollout, &mut ChaCha8Rng::seed_from_u64(1), true);
    let b = resumed
        .ppo
        .update(&rollout, &mut ChaCha8Rng::seed_from_u64(1), true);
    assert_eq!(a, b);
    let probe = matrix(
        rollout.obs[..run.layout.len * 4].to_vec(),
        4,
        run.layout.len,
        &device(),
    );
    let pa = values(run.ppo.inference().policy(probe.clone()).mean);
    let pb = values(resumed.ppo.inference().policy(probe).mean);
    assert_eq!(pa, pb);
}
