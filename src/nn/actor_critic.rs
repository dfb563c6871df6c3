//! The PPO actor-critic (rsl_rl's `ActorCritic`): an actor MLP giving the mean of a diagonal
//! Gaussian whose log standard deviation is a learned, state-independent parameter, and a
//! critic MLP giving the state value.

use super::Mlp;
use crate::config::NetConfig;
use burn::module::{Module, Param};
use burn::tensor::{Device, Tensor};

/// ½·ln(2π).
const HALF_LN_2PI: f32 = 0.918_938_5;

/// Draws one action component from N(mean, σ²) with σ = exp(log_std), by Box–Muller (rand 0.9
/// has no normal distribution of its own); returns it with its term of log π.
pub fn sample_component(mean: f32, log_std: f32, rng: &mut impl rand::Rng) -> (f32, f32) {
    let u1: f32 = rng.random_range(f32::EPSILON..1.0);
    let u2: f32 = rng.random();
    let z = (-2.0 * u1.ln()).sqrt() * (std::f32::consts::TAU * u2).cos();
    (
        mean + log_std.exp() * z,
        -0.5 * z * z - log_std - HALF_LN_2PI,
    )
}

#[derive(Module, Debug)]
pub struct ActorCritic {
    actor: Mlp,
    critic: Mlp,
    log_std: Param<Tensor<1>>,
}

/// The learned log σ, ln `std` on each of `actions` components.
fn log_std(actions: usize, std: f32, device: &Device) -> Param<Tensor<1>> {
    Param::from_tensor(Tensor::full([actions], std.ln(), device))
}

/// The policy's distribution over a batch: means `[n, a]` and log standard deviations `[1, a]`.
pub struct Gaussian {
    pub mean: Tensor<2>,
    pub log_std: Tensor<2>,
}

impl ActorCritic {
    pub fn new(observations: usize, actions: usize, cfg: &NetConfig, device: &Device) -> Self {
        ActorCritic {
            actor: Mlp::new(
                observations,
                &cfg.actor_hidden,
                actions,
                cfg.activation,
                device,
            ),
            critic: Mlp::new(observations, &cfg.critic_hidden, 1, cfg.activation, device),
            log_std: log_std(actions, cfg.init_std, device),
        }
    }

    /// This actor and critic inside `into`'s wider ones (more observations after its own, wider
    /// hidden layers; `Mlp::embed`), its action noise kept: a warm start that acts and values as
    /// this policy did. `None` where the networks do not nest.
    pub fn embed(self, into: ActorCritic) -> Option<Self> {
        Some(ActorCritic {
            actor: self.actor.embed(into.actor)?,
            critic: self.critic.embed(into.critic)?,
            log_std: self.log_std,
        })
    }

    /// The same policy for actions measured in units `factor` times the size of its own: the
    /// mean and the standard deviation scaled by `factor`, the critic unchanged (a warm start
    /// across a change of action scale: joint target = default + scale × action).
    pub fn scale_actions(self, factor: f32) -> Self {
        ActorCritic {
            actor: self.actor.scale_output(factor),
            critic: self.critic,
            log_std: Param::from_tensor((self.log_std.val() + factor.ln()).detach()),
        }
    }

    /// The same networks with σ = `std` on every action component.
    pub fn with_std(self, std: f32) -> Self {
        let actions = self.log_std.val().dims()[0];
        let device = self.log_std.val().device();
        ActorCritic {
            log_std: log_std(actions, std, &device),
            ..self
        }
    }

    /// π(·|o) for a batch of normalised observations `[n, obs]`.
    pub fn policy(&self, obs: Tensor<2>) -> Gaussian {
        Gaussian {
            mean: self.actor.forward(obs),
            log_std: self.log_std.val().unsqueeze::<2>(),
        }
    }

    /// The actor network, whose output is the Gaussian's mean (for `export`).
    pub fn actor(&self) -> &Mlp {
        &self.actor
    }

    /// V(o), `[n, 1]`.
    pub fn value(&self, obs: Tensor<2>) -> Tensor<2> {
        self.critic.forward(obs)
    }

    /// The current standard deviations.
    pub fn std(&self) -> Vec<f32> {
        super::values(self.log_std.val().exp())
    }
}

impl Gaussian {
    /// log π(a|o) summed over the action's components, `[n, 1]`.
    pub fn log_prob(&self, actions: Tensor<2>) -> Tensor<2> {
        let z = (actions - self.mean.clone()) / self.log_std.clone().exp();
        (z.powi_scalar(2) * (-0.5) - self.log_std.clone() - HALF_LN_2PI).sum_dim(1)
    }

    /// Entropy Σ (log σ + ½(1 + ln 2π)), the same for every row, `[1, 1]`.
    pub fn entropy(&self) -> Tensor<2> {
        (self.log_std.clone() + 0.5 + HALF_LN_2PI).sum_dim(1)
    }
}
