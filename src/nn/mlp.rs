//! A multilayer perceptron: linear layers with an activation between them, none after the last.

use crate::config::ActivationKind;
use burn::module::{Module, Param};
use burn::nn::activation::{Activation, ActivationConfig};
use burn::nn::{EluConfig, Linear, LinearConfig};
use burn::tensor::{Device, Tensor};

#[derive(Module, Debug)]
pub struct Mlp {
    layers: Vec<Linear>,
    activation: Activation,
}

impl Mlp {
    /// `input → hidden[0] → … → output`, PyTorch's default initialisation (burn's
    /// `KaimingUniform` with gain 1/√3), as rsl_rl uses.
    pub fn new(
        input: usize,
        hidden: &[usize],
        output: usize,
        activation: ActivationKind,
        device: &Device,
    ) -> Self {
        let widths: Vec<usize> = std::iter::once(input)
            .chain(hidden.iter().copied())
            .chain(std::iter::once(output))
            .collect();
        let layers = widths
            .windows(2)
            .map(|w| LinearConfig::new(w[0], w[1]).init(device))
            .collect();
        let activation = match activation {
            ActivationKind::Relu => ActivationConfig::Relu,
            ActivationKind::Elu => EluConfig::new().into(),
        }
        .init(device);
        Mlp { layers, activation }
    }

    /// The same network reading `extra` more inputs after its own, their weights zero: on the
    /// inputs it had it computes what it computed before.
    pub fn widen(mut self, extra: usize) -> Self {
        let first = &mut self.layers[0];
        let w = first.weight.val();
        let [_, out] = w.dims();
        let zeros = Tensor::zeros([extra, out], &w.device());
        first.weight = Param::from_tensor(Tensor::cat(vec![w, zeros], 0).detach());
        self
    }

    /// The same network with its output multiplied by `factor` (its last layer's weights and
    /// bias scaled).
    pub fn scale_output(mut self, factor: f32) -> Self {
        let last = self.layers.last_mut().expect("an MLP has a layer");
        last.weight = Param::from_tensor((last.weight.val() * factor).detach());
        last.bias = last
            .bias
            .take()
            .map(|b| Param::from_tensor((b.val() * factor).detach()));
        self
    }

    /// Its linear layers, first to last, and the activation between them (for `export`).
    pub fn parts(&self) -> (&[Linear], &Activation) {
        (&self.layers, &self.activation)
    }

    pub fn forward(&self, mut x: Tensor<2>) -> Tensor<2> {
        let last = self.layers.len() - 1;
        for (i, layer) in self.layers.iter().enumerate() {
            x = layer.forward(x);
            if i < last {
                x = self.activation.forward(x);
            }
        }
        x
    }
}
