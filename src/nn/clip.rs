//! Gradient-norm clipping over all of a module's parameters at once.

use burn::module::{Module, ModuleVisitor, Param};
use burn::optim::GradientsParams;
use burn::tensor::Tensor;

/// Sums the squares of every gradient of a module.
struct SquaredNorm<'a> {
    grads: &'a GradientsParams,
    total: f32,
}

impl ModuleVisitor for SquaredNorm<'_> {
    fn visit_float<const D: usize>(&mut self, param: &Param<Tensor<D>>) {
        if let Some(g) = self.grads.get::<D>(param.id) {
            self.total += g.powi_scalar(2).sum().into_scalar::<f32>();
        }
    }
}

/// Multiplies every gradient of a module by `factor`.
struct Scale<'a> {
    grads: &'a mut GradientsParams,
    factor: f32,
}

impl ModuleVisitor for Scale<'_> {
    fn visit_float<const D: usize>(&mut self, param: &Param<Tensor<D>>) {
        if let Some(g) = self.grads.remove::<D>(param.id) {
            self.grads.register::<D>(param.id, g * self.factor);
        }
    }
}

/// Rescales the gradients so that their global norm over all parameters is at most `max`
/// (PyTorch's `clip_grad_norm_`, as rsl_rl uses; burn's own clipping is per tensor).
pub fn clip_global_norm<M: Module>(model: &M, grads: &mut GradientsParams, max: f32) -> f32 {
    let mut norm = SquaredNorm { grads, total: 0.0 };
    model.visit(&mut norm);
    let total = norm.total.sqrt();
    if max > 0.0 && total > max {
        model.visit(&mut Scale {
            grads,
            factor: max / (total + 1e-6),
        });
    }
    total
}
