//! Rollout storage (rsl_rl's `RolloutStorage`): one iteration's transitions, step-major
//! (`t · envs + env`), and the returns and advantages computed from them by GAE.

/// One iteration's transitions of `envs` environments over `steps` control steps.
pub struct Rollout {
    pub steps: usize,
    pub envs: usize,
    pub obs_dim: usize,
    pub act_dim: usize,
    /// Normalised observations.
    pub obs: Vec<f32>,
    /// Sampled (unclipped) actions.
    pub actions: Vec<f32>,
    pub log_probs: Vec<f32>,
    pub values: Vec<f32>,
    /// The policy's means, for the KL of the adaptive learning rate.
    pub means: Vec<f32>,
    /// Rewards, with γ·V(s_t) added on time-outs (the episode was cut short, not failed).
    pub rewards: Vec<f32>,
    /// The episode ended after this step (terminated or timed out).
    pub dones: Vec<bool>,
    pub returns: Vec<f32>,
    pub advantages: Vec<f32>,
    /// log σ of the policy that collected the rollout.
    pub log_std: Vec<f32>,
}

impl Rollout {
    pub fn new(steps: usize, envs: usize, obs_dim: usize, act_dim: usize) -> Self {
        let n = steps * envs;
        Rollout {
            steps,
            envs,
            obs_dim,
            act_dim,
            obs: vec![0.0; n * obs_dim],
            actions: vec![0.0; n * act_dim],
            log_probs: vec![0.0; n],
            values: vec![0.0; n],
            means: vec![0.0; n * act_dim],
            rewards: vec![0.0; n],
            dones: vec![false; n],
            returns: vec![0.0; n],
            advantages: vec![0.0; n],
            log_std: vec![0.0; act_dim],
        }
    }

    pub fn len(&self) -> usize {
        self.steps * self.envs
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Returns and advantages by GAE from the values of the observations after the last step;
    /// the advantages are then normalised over the whole rollout (rsl_rl).
    pub fn compute_returns(&mut self, last_values: &[f32], gamma: f32, lambda: f32) {
        gae(
            &self.rewards,
            &self.values,
            &self.dones,
            last_values,
            gamma,
            lambda,
            &mut self.advantages,
        );
        for ((r, &a), &v) in self
            .returns
            .iter_mut()
            .zip(&self.advantages)
            .zip(&self.values)
        {
            *r = a + v;
        }
        let n = self.advantages.len() as f32;
        let mean = self.advantages.iter().sum::<f32>() / n;
        let var = self
            .advantages
            .iter()
            .map(|a| (a - mean).powi(2))
            .sum::<f32>()
            / n;
        let std = var.sqrt() + 1e-8;
        self.advantages
            .iter_mut()
            .for_each(|a| *a = (*a - mean) / std);
    }
}

/// Generalised advantage estimation (Schulman et al. 2016, eq. 16), step-major arrays of
/// `last_values.len()` envs: δ_t = r_t + γ V(s_{t+1}) (1 − d_t) − V(s_t),
/// A_t = δ_t + γλ (1 − d_t) A_{t+1}.
pub fn gae(
    rewards: &[f32],
    values: &[f32],
    dones: &[bool],
    last_values: &[f32],
    gamma: f32,
    lambda: f32,
    advantages: &mut [f32],
) {
    let envs = last_values.len();
    let steps = rewards.len() / envs;
    let mut next_adv = vec![0.0f32; envs];
    for t in (0..steps).rev() {
        for e in 0..envs {
            let i = t * envs + e;
            let next_value = if t + 1 == steps {
                last_values[e]
            } else {
                values[i + envs]
            };
            let live = if dones[i] { 0.0 } else { 1.0 };
            let delta = rewards[i] + gamma * next_value * live - values[i];
            next_adv[e] = delta + gamma * lambda * live * next_adv[e];
            advantages[i] = next_adv[e];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gae_matches_a_hand_computed_trajectory() {
        // One env, three steps, the episode ending after the second.
        let (g, l) = (0.9f32, 0.5f32);
        let rewards = [1.0, 2.0, 3.0];
        let values = [0.5, 1.0, 1.5];
        let dones = [false, true, false];
        let mut adv = [0.0; 3];
        gae(&rewards, &values, &dones, &[2.0], g, l, &mut adv);
        let d2 = 3.0 + g * 2.0 - 1.5;
        let d1 = 2.0 - 1.0;
        let d0 = 1.0 + g * 1.0 - 0.5;
        let a1 = d1;
        let a0 = d0 + g * l * a1;
        assert!((adv[2] - d2).abs() < 1e-6);
        assert!((adv[1] - a1).abs() < 1e-6);
        assert!((adv[0] - a0).abs() < 1e-6);
    }

    #[test]
    fn envs_do_not_mix() {
        let rewards = [1.0, 0.0, 1.0, 0.0];
        let values = [0.0; 4];
        let mut adv = [0.0; 4];
        gae(
            &rewards,
            &values,
            &[false; 4],
            &[0.0, 0.0],
            1.0,
            1.0,
            &mut adv,
        );
        assert_eq!(adv, [2.0, 0.0, 1.0, 0.0]);
    }
}
