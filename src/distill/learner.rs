//! Nav-ACT's learner: the chunk loss of eq. 5 over the valid entries of each chunk, AdamW and
//! global gradient-norm clipping.

use super::buffer::Batch;
use crate::config::{DistillConfig, LossKind};
use crate::nn::{clip_global_norm, NavAct, Normalizer};
use crate::obs::UNIFIED_ACTION;
use burn::module::Module;
use burn::optim::{AdamWConfig, GradientsParams, ModuleOptimizer};
use burn::tensor::{Device, Tensor, TensorData};

/// Eq. 5: the mean squared (or absolute) error between predicted and expert chunks over the
/// entries whose `mask` is 1 (steps inside the episode, action dims the body reads).
pub fn chunk_loss(
    pred: Tensor<3>,
    labels: Tensor<3>,
    mask: Tensor<3>,
    kind: LossKind,
) -> Tensor<1> {
    let err = pred - labels;
    let err = match kind {
        LossKind::L2 => err.powi_scalar(2),
        LossKind::L1 => err.abs(),
    };
    (err * mask.clone()).sum() / mask.sum().clamp_min(1.0)
}

pub struct Learner {
    /// Nav-ACT on the autodiff device.
    pub model: NavAct,
    pub optim: ModuleOptimizer,
    cfg: DistillConfig,
    obs: usize,
    device: Device,
}

impl Learner {
    pub fn new(model: NavAct, cfg: &DistillConfig, obs: usize, device: Device) -> Self {
        Learner {
            model,
            optim: AdamWConfig::new()
                .with_weight_decay(cfg.dagger.weight_decay)
                .init(),
            cfg: cfg.clone(),
            obs,
            device,
        }
    }

    /// The model without autodiff, for driving.
    pub fn inference_model(&self) -> NavAct {
        self.model.valid()
    }

    /// One gradient step at `learning_rate` on `batch` (raw windows, normalised here);
    /// returns the loss.
    pub fn step(&mut self, batch: Batch, normalizer: &Normalizer, learning_rate: f64) -> f32 {
        let n = &self.cfg.nav_act;
        let Batch {
            mut windows,
            labels,
            masks,
            n: b,
        } = batch;
        normalizer.apply(&mut windows);
        let t = |v: Vec<f32>, shape: [usize; 3]| {
            Tensor::<3>::from_data(TensorData::new(v, shape), &self.device)
        };
        let window = t(windows, [b, n.obs_frames, self.obs]);
        let labels = t(labels, [b, n.chunk, UNIFIED_ACTION]);
        let masks = t(masks, [b, n.chunk, UNIFIED_ACTION]);
        let loss = chunk_loss(
            self.model.forward(window),
            labels,
            masks,
            self.cfg.dagger.loss,
        );
        let mut grads = GradientsParams::from_grads(loss.backward(), &self.model);
        clip_global_norm(&self.model, &mut grads, self.cfg.dagger.max_grad_norm);
        self.model = self.optim.step(learning_rate, self.model.clone(), grads);
        loss.into_scalar::<f32>()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::nn::device;

    #[test]
    fn the_loss_counts_only_masked_in_entries() {
        let dev = device();
        let t = |v: Vec<f32>| Tensor::<3>::from_data(TensorData::new(v, [1, 2, 2]), &dev);
        let pred = t(vec![1.0, 2.0, 3.0, 100.0]);
        let labels = t(vec![0.0, 0.0, 0.0, 0.0]);
        let mask = t(vec![1.0, 1.0, 1.0, 0.0]);
        let l2 = chunk_loss(pred.clone(), labels.clone(), mask.clone(), LossKind::L2);
        assert!((l2.into_scalar::<f32>() - 14.0 / 3.0).abs() < 1e-5);
        let l1 = chunk_loss(pred, labels, mask, LossKind::L1);
        assert!((l1.into_scalar::<f32>() - 2.0).abs() < 1e-5);
    }
}
