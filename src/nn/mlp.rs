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

    /// This network inside `into`, a network of the same depth and outputs whose inputs and
    /// hidden layers are as wide or wider (Net2Net's function-preserving widening, Chen et al.
    /// 2016, with zero outgoing weights instead of split ones): each layer's old units keep
    /// their weights and bias and read none of the units this network lacks (new inputs or
    /// new hidden units, their weights zero), and the new units keep `into`'s initialisation.
    /// On the inputs it had it computes what it computed before. `None` where the shapes do
    /// not nest.
    pub fn embed(self, mut into: Mlp) -> Option<Self> {
        let depth = self.layers.len();
        if depth != into.layers.len() {
            return None;
        }
        for (k, (old, new)) in self.layers.into_iter().zip(&mut into.layers).enumerate() {
            let (w, v) = (old.weight.val(), new.weight.val());
            let ([i, o], [wide_i, wide_o]) = (w.dims(), v.dims());
            if i > wide_i || o > wide_o || (k + 1 == depth && o != wide_o) {
                return None;
            }
            let zeros = Tensor::zeros([wide_i - i, o], &v.device());
            let old_columns = Tensor::cat(vec![w, zeros], 0);
            new.weight =
                Param::from_tensor(v.slice_assign([0..wide_i, 0..o], old_columns).detach());
            // An old unit without a bias keeps none in effect: its share of `into`'s is zero.
            new.bias = match (old.bias, new.bias.take()) {
                (Some(b), Some(nb)) => Some(nb.val().slice_assign(0..o, b.val())),
                (None, Some(nb)) => Some(nb.val().slice_fill(0..o, 0.0)),
                (None, None) => None,
                (Some(_), None) => return None,
            }
            .map(|b| Param::from_tensor(b.detach()));
        }
        Some(into)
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::nn::{matrix, train_device, values};

    /// Embedded into wider inputs and hidden layers, a network gives the same outputs on its
    /// own inputs whatever the new inputs hold, and the new units are trainable (not all
    /// zero); a network of another depth or output size does not nest.
    #[test]
    fn an_embedded_network_computes_what_it_did() {
        let dev = train_device();
        let relu = ActivationKind::Relu;
        let small = Mlp::new(3, &[4, 2], 2, relu, &dev);
        let wide = Mlp::new(5, &[9, 6], 2, relu, &dev);
        let x: Vec<f32> = (0..4 * 3).map(|k| (k as f32 * 0.7).sin() * 2.0).collect();
        let mut padded = Vec::new();
        for (r, row) in x.chunks_exact(3).enumerate() {
            padded.extend_from_slice(row);
            padded.extend([3.0 + r as f32, -4.0]);
        }
        let before = values(small.forward(matrix(x, 4, 3, &dev)));
        let embedded = small.clone().embed(wide).unwrap();
        let after = values(embedded.forward(matrix(padded, 4, 5, &dev)));
        for (a, b) in before.iter().zip(&after) {
            assert!((a - b).abs() < 1e-5, "{a} against {b}");
        }
        let (layers, _) = embedded.parts();
        let new_units = values(layers[0].weight.val().slice([0..5, 4..9]));
        assert!(new_units.iter().any(|w| *w != 0.0));
        assert!(small
            .clone()
            .embed(Mlp::new(5, &[9], 2, relu, &dev))
            .is_none());
        assert!(small
            .clone()
            .embed(Mlp::new(5, &[9, 6], 3, relu, &dev))
            .is_none());
        assert!(small.embed(Mlp::new(3, &[3, 6], 2, relu, &dev)).is_none());
    }
}
