//! The procedural quadruped generator (paper §IV-A2, after GenLoco's randomised A1): a global
//! scale, per-axis base extents, calf length and thigh/calf ratio, link masses, then motors
//! scaled with the body. Beyond GenLoco it also draws what the real robots' URDFs differ in
//! from boxes and rods: hip abduction in the default pose, the base's centre of mass and
//! moments, and where along the thigh and calf their mass sits. Draws that cannot stand
//! (`QuadrupedBody::standing_problem`) or fall outside the size class's total mass are
//! redrawn.

use super::quadruped::{
    is_front, side, stance_angles, Inertial, Leg, LegLayout, QuadrupedBody, JOINTS, LEGS,
};
use super::uniform;
use crate::config::QuadrupedRanges;
use rand::Rng;
use rapier3d::math::Vector;
use std::f32::consts::FRAC_PI_3;

/// Draws before the generator gives up on a class's ranges.
const MAX_DRAWS: usize = 1000;

/// Joint limits of the procedural bodies around a knee-backward default, rad: hip ±46°,
/// thigh −60°…240°, calf −154.5°…−52.5° (A1, `quadrupeds.md` §2c). A forward knee mirrors the
/// thigh and calf ranges.
const HIP_LIMIT: f32 = 0.8029;
const THIGH_LIMITS: [f32; 2] = [-FRAC_PI_3, 4.0 * FRAC_PI_3];
const CALF_LIMITS: [f32; 2] = [-2.6965, -0.9163];

/// A random body of the class `r` with leg layout `layout`, or why none could be drawn.
pub fn sample(
    r: &QuadrupedRanges,
    layout: LegLayout,
    rng: &mut impl Rng,
) -> Result<QuadrupedBody, String> {
    let mut last = String::new();
    for _ in 0..MAX_DRAWS {
        let body = draw(r, layout, rng);
        let m = body.mass();
        if !(r.total_mass[0]..=r.total_mass[1]).contains(&m) {
            last = format!("total mass {m:.1} kg is outside {:?}", r.total_mass);
            continue;
        }
        match body.standing_problem() {
            None => return Ok(body),
            Some(p) => last = p,
        }
    }
    Err(format!(
        "no body drawn from these ranges in {MAX_DRAWS} tries could stand; the last: {last}"
    ))
}

/// Where a default stance puts leg `leg`'s foot ahead of its thigh joint, in leg lengths:
/// Unitree's default has the front feet under the hips and the hind feet 0.18 leg lengths
/// behind; ANYmal's has every foot 0.2 leg lengths outward (`quadrupeds.md` §1d, §3d).
fn splay(layout: LegLayout, leg: usize) -> f32 {
    match (layout, is_front(leg)) {
        (LegLayout::Fe, true) => 0.0,
        (LegLayout::Fe, false) => -0.18,
        (LegLayout::Febk, true) => 0.2,
        (LegLayout::Febk, false) => -0.2,
    }
}

fn draw(r: &QuadrupedRanges, layout: LegLayout, rng: &mut impl Rng) -> QuadrupedBody {
    let s = uniform(rng, r.scale);
    let f = [(); 3].map(|_| uniform(rng, r.base_extent_factor));
    let half = Vector::new(
        r.base_half_extents[0] * s * f[0],
        r.base_half_extents[1] * s * f[1],
        r.base_half_extents[2] * s * f[2],
    );
    let calf = uniform(rng, r.calf);
    let thigh = calf * uniform(rng, r.thigh_ratio);
    let [base_mass, hip_m, thigh_m, calf_m] = r
        .masses
        .map(|m| m * uniform(rng, r.mass_factor) * s.powi(3));
    let foot_radius = r.foot_radius * s;
    let hx = r.hip[0] * s * f[0] * uniform(rng, r.hip_x_factor);
    let (hy, lat) = (r.hip[1] * s * f[1], r.lateral * s);
    let depth = uniform(rng, r.stance_depth) * (thigh + calf);
    let gain = uniform(rng, r.gain_factor);
    let abduction = uniform(rng, r.hip_abduction);
    let size = 2.0 * half;
    let base_com = Vector::from(std::array::from_fn(|a| {
        r.base_com[a] * size[a] * rng.random_range(-1.0f32..=1.0)
    }));
    let base_inertia = Vector::from(std::array::from_fn(|_| uniform(rng, r.base_inertia_factor)));
    let thigh_along = uniform(rng, r.thigh_com);
    let thigh_lateral = r.thigh_com_lateral * thigh * rng.random_range(-1.0f32..=1.0);
    let calf_along = uniform(rng, r.calf_com);

    let legs: [Leg; LEGS] = std::array::from_fn(|i| {
        let (sx, sy) = (if is_front(i) { 1.0 } else { -1.0 }, side(i));
        let knee = Vector::new(0.0, 0.0, -thigh);
        let foot = Vector::new(0.0, 0.0, -calf);
        Leg {
            hip: Vector::new(sx * hx, sy * hy, 0.0),
            thigh: Vector::new(0.0, sy * lat, 0.0),
            knee,
            foot,
            links: [
                Inertial::sphere(hip_m, 0.4 * lat.max(0.03)),
                Inertial::rod(thigh_m, knee)
                    .with_com(thigh_along * knee + Vector::new(0.0, sy * thigh_lateral, 0.0)),
                Inertial::rod(calf_m, foot).with_com(calf_along * foot),
            ],
        }
    });
    let mut default_pose = [0.0; JOINTS];
    let mut limits = [[0.0; 2]; JOINTS];
    for i in 0..LEGS {
        let k = layout.knee_sign(i);
        let (t, c) = stance_angles(thigh, calf, splay(layout, i) * (thigh + calf), depth, k);
        default_pose[3 * i..3 * i + 3].copy_from_slice(&[side(i) * abduction, t, c]);
        let mirror = |[lo, hi]: [f32; 2]| if k > 0.0 { [lo, hi] } else { [-hi, -lo] };
        limits[3 * i] = [-HIP_LIMIT, HIP_LIMIT];
        limits[3 * i + 1] = mirror(THIGH_LIMITS);
        limits[3 * i + 2] = mirror(CALF_LIMITS);
    }
    let body_mass = base_mass + 4.0 * (hip_m + thigh_m + calf_m);
    let mass_ratio = body_mass / r.template_mass();
    // Eq. 3 scales the gains with mass, K = K_temp · (m / m_temp) · v. Here they, and the
    // torque limits, scale with the gravity torque, mass × leg length, so that every body
    // sags as far as the template under its own weight: with mass alone, long-legged bodies
    // sag and tip (30 % of the small FE draws in `tests/quadruped.rs`'s standing check).
    // Speeds scale with 1/√length (equal Froude number). The template's leg has thigh and
    // calf both at the middle of the calf range.
    let length_ratio = (thigh + calf) / (r.calf[0] + r.calf[1]);
    let torque: [f32; JOINTS] =
        std::array::from_fn(|j| r.torque[j % 3] * mass_ratio * length_ratio);
    let velocity: [f32; JOINTS] = std::array::from_fn(|j| r.velocity[j % 3] / length_ratio.sqrt());
    QuadrupedBody {
        name: "random-quadruped".into(),
        layout,
        base_center: Vector::ZERO,
        base_size: size,
        base: Inertial {
            com: base_com,
            inertia: base_inertia * Inertial::cuboid(base_mass, size).inertia,
            mass: base_mass,
        },
        legs,
        foot_radius,
        limits,
        torque_limit: torque,
        velocity_limit: velocity,
        kp: r.kp * mass_ratio * length_ratio * gain,
        kd: r.kd * mass_ratio * length_ratio * gain,
        default_pose,
        action_scale: r.action_scale,
        // On the front edge of the base's top.
        camera: Vector::new(half.x, 0.0, half.z),
    }
}
