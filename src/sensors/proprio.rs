//! Wheeled proprioception: (v, ω) in the base frame with uniform noise (legged_gym's
//! `noise_scales` convention: ±scale).

use rand::Rng;

/// A draw from `U(−scale, scale)`, or 0 without noise.
pub fn jitter(rng: &mut impl Rng, scale: f32) -> f32 {
    if scale > 0.0 {
        rng.random_range(-scale..=scale)
    } else {
        0.0
    }
}

/// Writes `[v + n_v, ω + n_ω]` into `out`.
pub fn wheeled_proprio(v: f32, w: f32, noise: (f32, f32), rng: &mut impl Rng, out: &mut [f32]) {
    out[0] = v + jitter(rng, noise.0);
    out[1] = w + jitter(rng, noise.1);
}
