//! Nav-ACT (paper §IV-B2): a linear encoder embeds each of the last S_o unified observations;
//! with learned positional embeddings they are the memory of a transformer decoder whose S_a
//! learned queries cross-attend to it; a linear head maps the last decoder layer's output to
//! one unified action per query, so the whole chunk comes out of one forward pass (ACT, Zhao
//! et al. 2023, without its CVAE: the expert is deterministic).

use crate::config::NavActConfig;
use crate::obs::UNIFIED_ACTION;
use burn::module::{Module, Param};
use burn::nn::activation::ActivationConfig;
use burn::nn::transformer::{
    TransformerDecoder, TransformerDecoderConfig, TransformerDecoderInput,
};
use burn::nn::{Linear, LinearConfig};
use burn::tensor::{Device, Distribution, Tensor};

/// The standard deviation of the learned embeddings at initialisation (DETR's and ACT's
/// `nn.Embedding` weights are then trained from a small normal draw).
const EMBEDDING_STD: f64 = 0.02;

#[derive(Module, Debug)]
pub struct NavAct {
    pub(crate) encoder: Linear,
    /// Positional embeddings of the memory, `[1, S_o, d]`.
    pub(crate) memory_pos: Param<Tensor<3>>,
    /// The action queries, `[1, S_a, d]`.
    pub(crate) queries: Param<Tensor<3>>,
    pub(crate) decoder: TransformerDecoder,
    pub(crate) head: Linear,
}

impl NavAct {
    /// A randomly initialised Nav-ACT reading unified observations of `obs` floats.
    pub fn new(obs: usize, cfg: &NavActConfig, device: &Device) -> Self {
        let d = cfg.d_model;
        let embedding = |n: usize| {
            Param::from_tensor(Tensor::random(
                [1, n, d],
                Distribution::Normal(0.0, EMBEDDING_STD),
                device,
            ))
        };
        NavAct {
            encoder: LinearConfig::new(obs, d).init(device),
            memory_pos: embedding(cfg.obs_frames),
            queries: embedding(cfg.chunk),
            decoder: TransformerDecoderConfig::new(d, cfg.d_ff, cfg.heads, cfg.layers)
                .with_dropout(0.0)
                .with_activation(ActivationConfig::Relu)
                .init(device),
            head: LinearConfig::new(d, UNIFIED_ACTION).init(device),
        }
    }

    /// Action chunks `[n, S_a, 14]` for normalised observation windows `[n, S_o, obs]`, the
    /// oldest observation first.
    pub fn forward(&self, window: Tensor<3>) -> Tensor<3> {
        let n = window.dims()[0];
        let memory = self.encoder.forward(window) + self.memory_pos.val();
        let target = self.queries.val().repeat_dim(0, n);
        let out = self
            .decoder
            .forward(TransformerDecoderInput::new(target, memory));
        self.head.forward(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::nn::{device, values};
    use burn::tensor::TensorData;

    fn cfg() -> NavActConfig {
        NavActConfig {
            d_model: 32,
            d_ff: 64,
            heads: 4,
            layers: 2,
            obs_frames: 4,
            chunk: 6,
            history: 5,
        }
    }

    fn window(n: usize, obs: usize, f: impl Fn(usize) -> f32) -> Tensor<3> {
        let v: Vec<f32> = (0..n * 4 * obs).map(f).collect();
        Tensor::from_data(TensorData::new(v, [n, 4, obs]), &device())
    }

    #[test]
    fn one_forward_pass_gives_a_chunk_per_window() {
        let net = NavAct::new(10, &cfg(), &device());
        let out = net.forward(window(3, 10, |i| (i as f32 * 0.1).sin()));
        assert_eq!(out.dims(), [3, 6, UNIFIED_ACTION]);
    }

    #[test]
    fn the_queries_attend_to_the_memory() {
        let net = NavAct::new(10, &cfg(), &device());
        let a = values(net.forward(window(1, 10, |i| (i as f32 * 0.1).sin())));
        let b = values(net.forward(window(1, 10, |i| (i as f32 * 0.3).cos())));
        let diff: f32 = a.iter().zip(&b).map(|(x, y)| (x - y).abs()).sum();
        assert!(diff > 1e-3, "the chunk ignores the memory: {diff}");
        // Only the oldest observation changes: the memory's every token reaches the output.
        let c = values(net.forward(window(1, 10, |i| {
            if i < 10 {
                1.0
            } else {
                (i as f32 * 0.1).sin()
            }
        })));
        let diff: f32 = a.iter().zip(&c).map(|(x, y)| (x - y).abs()).sum();
        assert!(diff > 1e-4, "the oldest memory token is ignored: {diff}");
    }
}
