//! burn modules: the MLP, the PPO actor-critic built from it, and Nav-ACT. The device is chosen here
//! and nowhere else: the flex CPU backend by default, a GPU one with the `wgpu` or `cuda`
//! cargo feature.

mod actor_critic;
mod clip;
mod mlp;
mod nav_act;
mod normalizer;

pub use actor_critic::{sample_component, ActorCritic, Gaussian};
pub use clip::clip_global_norm;
pub use mlp::Mlp;
pub use nav_act::NavAct;
pub use normalizer::Normalizer;

use burn::tensor::{Device, Tensor, TensorData};

/// The device every network lives on, without autodiff (rollouts, evaluation): flex on the CPU.
#[cfg(not(any(feature = "wgpu", feature = "cuda")))]
pub fn device() -> Device {
    Device::flex()
}

/// The device every network lives on, without autodiff: the first CUDA GPU.
#[cfg(feature = "cuda")]
pub fn device() -> Device {
    Device::cuda(0)
}

/// The device every network lives on, without autodiff: wgpu's default adapter.
#[cfg(all(feature = "wgpu", not(feature = "cuda")))]
pub fn device() -> Device {
    Device::wgpu(burn::tensor::DeviceKind::DefaultDevice)
}

/// The same device with autodiff (learning).
pub fn train_device() -> Device {
    device().autodiff()
}

/// A `rows × cols` tensor from row-major values.
pub fn matrix(values: Vec<f32>, rows: usize, cols: usize, device: &Device) -> Tensor<2> {
    Tensor::from_data(TensorData::new(values, [rows, cols]), device)
}

/// A tensor's values, row-major.
pub fn values<const D: usize>(t: Tensor<D>) -> Vec<f32> {
    t.into_data()
        .try_into_vec::<f32>()
        .expect("float tensors hold f32")
}
