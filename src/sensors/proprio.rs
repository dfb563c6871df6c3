//! Proprioception, wheeled (v, ω) and quadruped (30-D), with uniform noise (legged_gym's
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

/// Noise scales of the quadruped proprioception, ±each.
#[derive(Clone, Copy, Debug)]
pub struct QuadNoise {
    pub lin_vel: f32,
    pub gravity: f32,
    pub joint_pos: f32,
    pub joint_vel: f32,
}

/// Quadruped proprioception, 30 numbers (§IV-A1): the base's linear velocity in its own frame
/// (3), gravity projected into the base frame (3), the joint angles off the default pose (12)
/// and the joint velocities (12), each with uniform noise (legged_gym's observation).
pub fn quadruped_proprio(
    [lin_vel, gravity]: [[f32; 3]; 2],
    q_offset: &[f32; 12],
    qd: &[f32; 12],
    noise: &QuadNoise,
    rng: &mut impl Rng,
    out: &mut [f32],
) {
    let parts = [
        (&lin_vel[..], noise.lin_vel),
        (&gravity[..], noise.gravity),
        (&q_offset[..], noise.joint_pos),
        (&qd[..], noise.joint_vel),
    ];
    let mut at = 0;
    for (values, scale) in parts {
        for &v in values {
            out[at] = v + jitter(rng, scale);
            at += 1;
        }
    }
}
