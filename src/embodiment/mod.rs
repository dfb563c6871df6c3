//! Robot bodies: their parameter types, the random samplers of the training distribution, URDF
//! import, and the registry of named robots.

mod genloco;
mod named;
mod quadruped;
mod quadruped_urdf;
mod urdf;
mod wheeled;

pub use genloco::sample as sample_quadruped;
pub use named::{
    from_urdf, named, named_quadruped, names, quadruped_from_files, quadruped_names,
    NamedQuadruped, NamedRobot, RANDOM_WHEELED,
};
pub use quadruped::{
    is_front, side, stance_angles, Inertial, Leg, LegLayout, QuadrupedBody, JOINTS, LEGS,
};
pub use quadruped_urdf::quadruped_from_urdf;
pub use urdf::UrdfBody;
pub use wheeled::{WheeledBody, WheeledShape};

use rand::Rng;

/// A draw from `[lo, hi]`, uniform in the logarithm: the right prior for scale parameters such
/// as mass and acceleration that span more than an order of magnitude.
pub fn log_uniform(rng: &mut impl Rng, [lo, hi]: [f32; 2]) -> f32 {
    if lo >= hi {
        return lo;
    }
    (rng.random_range(lo.ln()..=hi.ln())).exp()
}

/// A uniform draw from `[lo, hi]` (a degenerate range gives `lo`).
pub fn uniform(rng: &mut impl Rng, [lo, hi]: [f32; 2]) -> f32 {
    if lo >= hi {
        return lo;
    }
    rng.random_range(lo..=hi)
}
