//! The PPO update (Schulman et al. 2017, as in rsl_rl's `ppo.py`): clipped surrogate, clipped
//! value loss, entropy bonus, global gradient-norm clipping and the adaptive KL learning rate;
//! and rl_games' bounds loss on the Gaussian's mean (`bounds_loss`).

use super::storage::Rollout;
use crate::config::PpoConfig;
use crate::nn::{clip_global_norm, matrix, values, ActorCritic};
use burn::module::Module;
use burn::optim::{AdamConfig, GradientsParams, ModuleOptimizer};
use burn::tensor::{Device, Tensor};
use rand::seq::SliceRandom;
use rand::Rng;

/// The mean losses and statistics of one update.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct UpdateStats {
    pub surrogate_loss: f32,
    pub value_loss: f32,
    pub entropy: f32,
    pub bounds_loss: f32,
    pub kl: f32,
    pub learning_rate: f64,
}

/// The adaptive schedule (rsl_rl): divide by 1.5 when the KL exceeds twice its target,
/// multiply by 1.5 below half of it, within `bounds`; a zero target keeps the rate.
pub fn adapt_learning_rate(lr: f64, kl: f64, desired: f64, bounds: [f64; 2]) -> f64 {
    if desired <= 0.0 {
        lr
    } else if kl > 2.0 * desired {
        (lr / 1.5).max(bounds[0])
    } else if kl < 0.5 * desired && kl > 0.0 {
        (lr * 1.5).min(bounds[1])
    } else {
        lr
    }
}

/// Mean KL(π_old ‖ π_new) of diagonal Gaussians, rows of `means` against `old_means`.
pub fn gaussian_kl(old_means: &[f32], old_log_std: &[f32], means: &[f32], log_std: &[f32]) -> f64 {
    let a = old_log_std.len();
    let rows = old_means.len() / a;
    let mut total = 0.0f64;
    for (mo, mn) in old_means.chunks_exact(a).zip(means.chunks_exact(a)) {
        for k in 0..a {
            let (so, sn) = (old_log_std[k].exp() as f64, log_std[k].exp() as f64);
            let d = (mo[k] - mn[k]) as f64;
            total += (sn / so).ln() + (so * so + d * d) / (2.0 * sn * sn) - 0.5;
        }
    }
    total / rows as f64
}

/// The clipped surrogate loss (Schulman et al. 2017, eq. 7), negated for minimisation:
/// mean of max(−A·ρ, −A·clip(ρ, 1−ε, 1+ε)) with ρ = exp(log π − log π_old).
pub fn surrogate_loss(
    log_probs: Tensor<2>,
    old_log_probs: Tensor<2>,
    advantages: Tensor<2>,
    clip: f32,
) -> Tensor<1> {
    let ratio = (log_probs - old_log_probs).exp();
    let plain = -(advantages.clone() * ratio.clone());
    let clipped = -(advantages * ratio.clamp(1.0 - clip, 1.0 + clip));
    plain.max_pair(clipped).mean()
}

/// Where the bounds loss starts, in shares of the limits: rl_games' soft bound.
pub const SOFT_BOUND: f32 = 1.1;

/// The bounds loss of rl_games (`a2c_continuous.py`, used by IsaacGymEnvs' PPO): the mean over
/// rows of Σ_k max(μ_k − b, 0)² + min(μ_k + b, 0)², b = `SOFT_BOUND`. The env clips actions to
/// ±1, so where |μ| is well beyond 1 every sampled action commands the same limit and the
/// surrogate's gradient no longer reaches μ; this term pulls it back.
pub fn bounds_loss(means: Tensor<2>) -> Tensor<1> {
    let high = (means.clone() - SOFT_BOUND).clamp_min(0.0).powi_scalar(2);
    let low = (means + SOFT_BOUND).clamp_max(0.0).powi_scalar(2);
    (high + low).sum_dim(1).mean()
}

/// The clipped value loss (rsl_rl): mean of max((V − R)², (V_old + clip(V − V_old, ±ε) − R)²).
pub fn value_loss(
    values: Tensor<2>,
    old_values: Tensor<2>,
    returns: Tensor<2>,
    clip: f32,
) -> Tensor<1> {
    let clipped = old_values.clone() + (values.clone() - old_values).clamp(-clip, clip);
    let plain = (values - returns.clone()).powi_scalar(2);
    let clipped = (clipped - returns).powi_scalar(2);
    plain.max_pair(clipped).mean()
}

/// The learner: the actor-critic on the autodiff device, Adam, and the current learning rate.
pub struct Ppo {
    pub model: ActorCritic,
    pub optim: ModuleOptimizer,
    pub learning_rate: f64,
    pub cfg: PpoConfig,
    device: Device,
}

impl Ppo {
    pub fn new(model: ActorCritic, cfg: PpoConfig, device: Device) -> Self {
        Ppo {
            model,
            optim: AdamConfig::new().init(),
            learning_rate: cfg.learning_rate,
            cfg,
            device,
        }
    }

    /// The model without autodiff, for rollouts.
    pub fn inference(&self) -> ActorCritic {
        self.model.valid()
    }

    /// `epochs` passes over the rollout in `minibatches` shuffled minibatches. Without
    /// `actor` only the value loss is minimised and the actor runs without autodiff, for the
    /// entropy and bounds statistics (a graph of it would never be consumed): the actor and its
    /// noise stay as they are, and so does the learning rate, which a KL of zero would raise
    /// at every step.
    pub fn update(&mut self, rollout: &Rollout, rng: &mut impl Rng, actor: bool) -> UpdateStats {
        let n = rollout.len();
        let batch = n / self.cfg.minibatches;
        let (d, a) = (rollout.obs_dim, rollout.act_dim);
        let mut order: Vec<usize> = (0..n).collect();
        let mut stats = UpdateStats::default();
        let mut count = 0;
        for _ in 0..self.cfg.epochs {
            order.shuffle(rng);
            for chunk in order.chunks_exact(batch) {
                let gather = |src: &[f32], w: usize| -> Vec<f32> {
                    let mut out = Vec::with_capacity(chunk.len() * w);
                    for &i in chunk {
                        out.extend_from_slice(&src[i * w..(i + 1) * w]);
                    }
                    out
                };
                let dev = &self.device;
                let m = chunk.len();
                let obs = matrix(gather(&rollout.obs, d), m, d, dev);
                let actions = matrix(gather(&rollout.actions, a), m, a, dev);
                let old_means = gather(&rollout.means, a);
                let col = |src: &[f32]| matrix(gather(src, 1), m, 1, dev);
                let (old_lp, adv) = (col(&rollout.log_probs), col(&rollout.advantages));
                let (old_v, ret) = (col(&rollout.values), col(&rollout.returns));

                let v = value_loss(self.model.value(obs.clone()), old_v, ret, self.cfg.clip);
                let loss = if actor {
                    let pi = self.model.policy(obs);
                    let new_means = values(pi.mean.clone().detach());
                    let log_std = self.model.std().iter().map(|s| s.ln()).collect::<Vec<_>>();
                    let kl = gaussian_kl(&old_means, &rollout.log_std, &new_means, &log_std);
                    self.learning_rate = adapt_learning_rate(
                        self.learning_rate,
                        kl,
                        self.cfg.desired_kl,
                        self.cfg.lr_bounds,
                    );
                    let bounds = bounds_loss(pi.mean.clone());
                    let surrogate =
                        surrogate_loss(pi.log_prob(actions), old_lp, adv, self.cfg.clip);
                    let entropy = pi.entropy().mean();
                    stats.surrogate_loss += surrogate.clone().into_scalar::<f32>();
                    stats.entropy += entropy.clone().into_scalar::<f32>();
                    stats.bounds_loss += bounds.clone().into_scalar::<f32>();
                    stats.kl += kl as f32;
                    surrogate + v.clone() * self.cfg.value_coef - entropy * self.cfg.entropy_coef
                        + bounds * self.cfg.bounds_coef
                } else {
                    let pi = self.model.valid().policy(obs);
                    stats.entropy += pi.entropy().mean().into_scalar::<f32>();
                    stats.bounds_loss += bounds_loss(pi.mean).into_scalar::<f32>();
                    v.clone() * self.cfg.value_coef
                };
                stats.value_loss += v.into_scalar::<f32>();

                let mut grads = GradientsParams::from_grads(loss.backward(), &self.model);
                clip_global_norm(&self.model, &mut grads, self.cfg.max_grad_norm);
                self.model = self
                    .optim
                    .step(self.learning_rate, self.model.clone(), grads);
                count += 1;
            }
        }
        let c = count.max(1) as f32;
        stats.surrogate_loss /= c;
        stats.value_loss /= c;
        stats.entropy /= c;
        stats.bounds_loss /= c;
        stats.kl /= c;
        stats.learning_rate = self.learning_rate;
        stats
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn kl_schedule_steps_by_one_and_a_half_within_bounds() {
        let b = [1e-5, 1e-2];
        assert!((adapt_learning_rate(1e-3, 0.05, 0.01, b) - 1e-3 / 1.5).abs() < 1e-12);
        assert!((adapt_learning_rate(1e-3, 0.001, 0.01, b) - 1.5e-3).abs() < 1e-12);
        assert_eq!(adapt_learning_rate(1e-3, 0.01, 0.01, b), 1e-3);
        assert_eq!(adapt_learning_rate(1e-2, 0.0001, 0.01, b), 1e-2);
        assert_eq!(adapt_learning_rate(1.2e-5, 0.5, 0.01, b), 1e-5);
        assert_eq!(adapt_learning_rate(1e-3, 0.5, 0.0, b), 1e-3);
    }

    #[test]
    fn clipped_losses_match_hand_computed_values() {
        let dev = crate::nn::device();
        let t = |v: Vec<f32>| matrix(v.clone(), v.len(), 1, &dev);
        // Ratios e^0.5 ≈ 1.65 (clipped to 1.2 for A > 0) and e^−0.5 ≈ 0.61 (clipped to 0.8 for
        // A < 0, where the unclipped term is the larger loss).
        let lp = t(vec![0.5, -0.5]);
        let old = t(vec![0.0, 0.0]);
        let adv = t(vec![1.0, -1.0]);
        let loss = surrogate_loss(lp, old, adv, 0.2).into_scalar::<f32>();
        let expected = 0.5 * (-1.2 + 0.8);
        assert!((loss - expected).abs() < 1e-6, "{loss} vs {expected}");

        let v = t(vec![2.0, 0.0]);
        let v_old = t(vec![1.0, 0.0]);
        let ret = t(vec![1.0, 1.0]);
        // Row 0: (2−1)² = 1 against (1.2−1)² = 0.04; row 1: (0−1)² both.
        let loss = value_loss(v, v_old, ret, 0.2).into_scalar::<f32>();
        assert!((loss - 1.0).abs() < 1e-6, "{loss}");
    }

    #[test]
    fn bounds_loss_is_zero_within_the_soft_bound_and_quadratic_beyond_it() {
        let dev = crate::nn::device();
        // Row 0 inside (0.9, −1.05); row 1: 3.1 is 2 past the bound, −1.6 is 0.5 past it.
        let means = matrix(vec![0.9, -1.05, 3.1, -1.6], 2, 2, &dev);
        let loss = bounds_loss(means).into_scalar::<f32>();
        let expected = 0.5 * (2.0f32.powi(2) + 0.5f32.powi(2));
        assert!((loss - expected).abs() < 1e-5, "{loss} vs {expected}");
    }

    #[test]
    fn kl_of_identical_gaussians_is_zero_and_grows_with_the_mean_gap() {
        let ls = [0.0f32, -0.5];
        assert!(gaussian_kl(&[0.1, 0.2], &ls, &[0.1, 0.2], &ls).abs() < 1e-12);
        let k = gaussian_kl(&[0.0, 0.0], &[0.0, 0.0], &[1.0, 0.0], &[0.0, 0.0]);
        assert!((k - 0.5).abs() < 1e-9);
    }
}
