//! 12-DOF quadrupeds: the body type that the procedural generator (paper §IV-A2, after GenLoco)
//! and the named robots' URDFs both produce, its forward kinematics, and the static checks that
//! a body can stand.
//!
//! Conventions follow the Unitree and ANYmal descriptions (`../shared/robot-facts/quadrupeds.md`):
//! base frame x forward, y left, z up; legs FL, FR, RL, RR; per leg a hip (abduction) joint about
//! x, then thigh and calf (knee) joints about y. A positive thigh angle swings the knee backward;
//! a knee that points backward has a negative calf angle.

use rapier3d::math::{Rotation, Vector};

/// Legs per body and actuated joints per body.
pub const LEGS: usize = 4;
pub const JOINTS: usize = 12;

/// The largest static knee sag under PD that a body may have to count as standing, rad.
pub const SAG: f32 = 0.35;

/// The narrowest stance, as half its width over the standing height, that a body may have:
/// Go2, A1 and ANYmal B stand at about 0.5 in their default poses; tall bodies on narrower
/// stances tip sideways under PD within 5 s.
pub const MIN_WIDTH: f32 = 0.3;

/// The shortest stance, as half its length over the standing height: Go2 and A1 stand at
/// about 0.75; short-hipped bodies under 0.4 tip forward or back within 5 s.
pub const MIN_LENGTH: f32 = 0.4;

/// How the knees point (§IV-A2).
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Deserialize, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum LegLayout {
    /// Every knee points backward (Go2, A1).
    Fe,
    /// Front knees backward (elbows), hind knees forward (ANYmal).
    Febk,
}

impl LegLayout {
    /// +1 where leg `leg`'s knee points backward, −1 where it points forward.
    pub fn knee_sign(self, leg: usize) -> f32 {
        match (self, is_front(leg)) {
            (LegLayout::Febk, false) => -1.0,
            _ => 1.0,
        }
    }
}

/// Whether leg `leg` (FL, FR, RL, RR) is a front leg.
pub fn is_front(leg: usize) -> bool {
    leg < 2
}

/// +1 for the left legs, −1 for the right legs.
pub fn side(leg: usize) -> f32 {
    if leg.is_multiple_of(2) {
        1.0
    } else {
        -1.0
    }
}

/// Mass, centre of mass and principal moments of one link, in the link's frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Inertial {
    pub mass: f32,
    pub com: Vector,
    pub inertia: Vector,
}

impl Inertial {
    /// A uniform rod of `mass` from the origin to `end`, a solid cylinder of a tenth of its
    /// length in radius: m·l²/12 about its centre across the rod, m·l²/200 along it. The
    /// moments are about the link frame's axes, so `end` should lie along one of them.
    pub fn rod(mass: f32, end: Vector) -> Self {
        let l2 = end.length_squared();
        let (across, along) = (mass * l2 / 12.0, mass * l2 / 200.0);
        let u = end.normalize_or_zero();
        Inertial {
            mass,
            com: 0.5 * end,
            inertia: Vector::splat(across) - (across - along) * u * u + Vector::splat(1e-6),
        }
    }

    /// The same mass and moments with the centre of mass at `com`: real links are not uniform
    /// (A1's and Go2's thighs carry their mass within 15 % of the hip, ANYmal B's within 15 %
    /// of the knee), and the generator draws where along the link it sits.
    pub fn with_com(self, com: Vector) -> Self {
        Inertial { com, ..self }
    }

    /// Two parts as one: their total mass, joint centre of mass, and moments about it (the
    /// parallel-axis theorem on each part's diagonal).
    pub fn merged(self, other: Inertial) -> Inertial {
        let mass = self.mass + other.mass;
        let com = (self.mass * self.com + other.mass * other.com) / mass;
        let shifted = |p: Inertial| {
            let d = p.com - com;
            let d2 = d * d;
            p.inertia + p.mass * Vector::new(d2.y + d2.z, d2.x + d2.z, d2.x + d2.y)
        };
        Inertial {
            mass,
            com,
            inertia: shifted(self) + shifted(other),
        }
    }

    /// A uniform box of full size `size`.
    pub fn cuboid(mass: f32, size: Vector) -> Self {
        let s2 = size * size;
        Inertial {
            mass,
            com: Vector::ZERO,
            inertia: mass / 12.0 * Vector::new(s2.y + s2.z, s2.x + s2.z, s2.x + s2.y),
        }
    }

    /// A solid sphere of `radius`.
    pub fn sphere(mass: f32, radius: f32) -> Self {
        Inertial {
            mass,
            com: Vector::ZERO,
            inertia: Vector::splat(0.4 * mass * radius * radius),
        }
    }
}

/// Where one leg's joints and foot sit: each offset in its parent link's frame at zero angles.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Leg {
    /// Hip joint in the base frame.
    pub hip: Vector,
    /// Thigh joint in the hip link's frame.
    pub thigh: Vector,
    /// Knee (calf joint) in the thigh's frame.
    pub knee: Vector,
    /// Foot centre in the calf's frame.
    pub foot: Vector,
    /// Hip, thigh and calf links (the calf holds the foot's mass).
    pub links: [Inertial; 3],
}

impl Leg {
    /// Thigh length: thigh joint to knee in the leg's plane (x–z), m.
    pub fn thigh_length(&self) -> f32 {
        self.knee.x.hypot(self.knee.z)
    }

    /// Calf length: knee to foot centre in the leg's plane (x–z), m.
    pub fn calf_length(&self) -> f32 {
        self.foot.x.hypot(self.foot.z)
    }

    /// Joint, knee and foot positions in the base frame for joint angles `q` = (hip, thigh,
    /// calf): `[hip, thigh, knee, foot]`, and each link's rotation.
    pub fn chain(&self, q: [f32; 3]) -> ([Vector; 4], [Rotation; 3]) {
        let r_hip = Rotation::from_rotation_x(q[0]);
        let r_thigh = r_hip * Rotation::from_rotation_y(q[1]);
        let r_calf = r_thigh * Rotation::from_rotation_y(q[2]);
        let thigh = self.hip + r_hip * self.thigh;
        let knee = thigh + r_thigh * self.knee;
        let foot = knee + r_calf * self.foot;
        ([self.hip, thigh, knee, foot], [r_hip, r_thigh, r_calf])
    }
}

/// One quadruped: geometry, masses, joint limits, motors and its default pose.
#[derive(Clone, Debug, PartialEq)]
pub struct QuadrupedBody {
    pub name: String,
    pub layout: LegLayout,
    /// Collision box of the base: centre and full size, base frame.
    pub base_center: Vector,
    pub base_size: Vector,
    pub base: Inertial,
    /// FL, FR, RL, RR.
    pub legs: [Leg; LEGS],
    pub foot_radius: f32,
    /// Per joint, leg-major (hip, thigh, calf of FL, then FR, ...): angle limits, rad; torque
    /// limits, N·m; velocity limits, rad/s.
    pub limits: [[f32; 2]; JOINTS],
    pub torque_limit: [f32; JOINTS],
    pub velocity_limit: [f32; JOINTS],
    /// PD gains of eq. 2, N·m/rad and N·m·s/rad.
    pub kp: f32,
    pub kd: f32,
    /// The joint angles the actions are offsets from, and the scale of those offsets.
    pub default_pose: [f32; JOINTS],
    pub action_scale: f32,
    /// The front depth camera's position in the base frame, where the rays start.
    pub camera: Vector,
}

impl QuadrupedBody {
    /// Total mass, kg.
    pub fn mass(&self) -> f32 {
        self.base.mass
            + self
                .legs
                .iter()
                .flat_map(|l| l.links.iter())
                .map(|i| i.mass)
                .sum::<f32>()
    }

    /// Leg `leg`'s three angles out of a 12-vector.
    pub fn leg_angles(q: &[f32; JOINTS], leg: usize) -> [f32; 3] {
        [q[3 * leg], q[3 * leg + 1], q[3 * leg + 2]]
    }

    /// Foot centres in the base frame at joint angles `q`.
    pub fn feet(&self, q: &[f32; JOINTS]) -> [Vector; LEGS] {
        std::array::from_fn(|i| self.legs[i].chain(Self::leg_angles(q, i)).0[3])
    }

    /// The box over the base and the feet in the default pose, centred on the base: its length
    /// and width, m. Planners (and the navigation task's routes) plan the body as this box.
    pub fn footprint(&self) -> (f32, f32) {
        let feet = self.feet(&self.default_pose);
        let reach = |f: fn(&Vector) -> f32, half: f32| {
            feet.iter()
                .map(|p| f(p).abs() + self.foot_radius)
                .fold(half, f32::max)
        };
        (
            2.0 * reach(|p| p.x, 0.5 * self.base_size.x),
            2.0 * reach(|p| p.y, 0.5 * self.base_size.y),
        )
    }

    /// Height of the base origin over flat ground when all feet touch it at joint angles `q`.
    pub fn height_at(&self, q: &[f32; JOINTS]) -> f32 {
        let lowest = self
            .feet(q)
            .iter()
            .map(|f| f.z)
            .fold(f32::INFINITY, f32::min);
        self.foot_radius - lowest
    }

    /// The nominal standing height: base origin over the ground in the default pose, m.
    pub fn standing_height(&self) -> f32 {
        self.height_at(&self.default_pose)
    }

    /// Why this body cannot stand in its default pose, if it cannot: the static checks that
    /// the generator applies to every sample (the simulation tests confirm them).
    ///
    /// - every default angle lies inside its limits;
    /// - the base clears the ground by 3 cm;
    /// - the feet surround the centre of mass, and the stance is at least `MIN_WIDTH` of the
    ///   standing height wide on each side and `MIN_LENGTH` of it long on each side of its
    ///   middle;
    /// - with a quarter of the weight on each foot, the knee's static torque is at most half
    ///   its limit and the PD sag it causes, τ/Kp, at most `SAG` (`quasi_static_sag`).
    pub fn standing_problem(&self) -> Option<String> {
        for (k, (&q, [lo, hi])) in self.default_pose.iter().zip(self.limits).enumerate() {
            if !(lo..=hi).contains(&q) {
                return Some(format!(
                    "default angle {q:.3} of joint {k} is outside [{lo:.3}, {hi:.3}]"
                ));
            }
        }
        let h = self.standing_height();
        let bottom = h + self.base_center.z - 0.5 * self.base_size.z;
        if bottom < 0.03 {
            return Some(format!("the base hangs {bottom:.3} m over the ground"));
        }
        let feet = self.feet(&self.default_pose);
        let com = self.com(&self.default_pose);
        let front = feet[0].x.min(feet[1].x);
        let rear = feet[2].x.max(feet[3].x);
        if !(rear + 0.02 < com.x && com.x < front - 0.02) {
            return Some(format!(
                "the centre of mass (x {:.3}) is not between the feet ({rear:.3} … {front:.3})",
                com.x
            ));
        }
        if 0.5 * (front - rear) < MIN_LENGTH * h {
            return Some(format!(
                "the stance is {:.3} m long for a {h:.3} m tall body: it would tip over",
                front - rear
            ));
        }
        let half_width = feet.iter().map(|f| f.y.abs()).fold(f32::INFINITY, f32::min);
        if half_width < MIN_WIDTH * h {
            return Some(format!(
                "the stance is {:.3} m wide for a {h:.3} m tall body: it would tip sideways",
                2.0 * half_width
            ));
        }
        // The weight splits between the front and the rear pair by the lever rule.
        let front_share = (com.x - rear) / (front - rear);
        let weight = self.mass() * crate::physics::G;
        for (i, leg) in self.legs.iter().enumerate() {
            let share = if is_front(i) {
                front_share
            } else {
                1.0 - front_share
            };
            if let Some(p) = self.quasi_static_sag(i, leg, 0.5 * share * weight) {
                return Some(p);
            }
        }
        None
    }

    /// Leg `i`'s thigh and knee under a vertical foot load `load` with the base held: the
    /// fixed point of q = q₀ − τ(q)/Kp, where τ(q) is the load's torque about each joint at
    /// the current angles. Reports a torque over half its limit, a sag over `SAG` on the way,
    /// or a buckling leg (no fixed point within 50 iterations).
    fn quasi_static_sag(&self, i: usize, leg: &Leg, load: f32) -> Option<String> {
        let q0 = Self::leg_angles(&self.default_pose, i);
        let mut q = q0;
        for _ in 0..50 {
            let ([_, thigh, knee, foot], _) = leg.chain(q);
            let tau = [load * (foot.x - thigh.x), load * (foot.x - knee.x)];
            for (k, t) in tau.iter().enumerate() {
                let limit = self.torque_limit[3 * i + 1 + k];
                if t.abs() > 0.5 * limit {
                    return Some(format!(
                        "joint {} needs {:.1} N·m to stand, over half its limit {limit:.1}",
                        3 * i + 1 + k,
                        t.abs()
                    ));
                }
            }
            let next = [q0[0], q0[1] - tau[0] / self.kp, q0[2] - tau[1] / self.kp];
            let sag = (next[1] - q0[1]).abs().max((next[2] - q0[2]).abs());
            if sag > SAG {
                return Some(format!(
                    "leg {i} would sag {sag:.2} rad under Kp {:.1}",
                    self.kp
                ));
            }
            let moved = (next[1] - q[1]).abs().max((next[2] - q[2]).abs());
            q = next;
            if moved < 1e-5 {
                return None;
            }
        }
        Some(format!("leg {i} buckles under Kp {:.1}", self.kp))
    }

    /// Centre of mass in the base frame at joint angles `q`.
    pub fn com(&self, q: &[f32; JOINTS]) -> Vector {
        let mut sum = self.base.mass * (self.base.com);
        for (i, leg) in self.legs.iter().enumerate() {
            let (points, rots) = leg.chain(Self::leg_angles(q, i));
            for k in 0..3 {
                sum += leg.links[k].mass * (points[k] + rots[k] * leg.links[k].com);
            }
        }
        sum / self.mass()
    }

    /// The body parameters of the privileged observation (§IV-A2): base size (3) and mass,
    /// thigh and calf lengths and masses, foot radius, the PD gains and the total mass: 12
    /// numbers, for an episode that adds `added_mass` kg to the base and scales the gains by
    /// `gain_factor` (0 and 1: the nominal body).
    pub fn features(&self, added_mass: f32, gain_factor: f32) -> [f32; 12] {
        let l = &self.legs[0];
        [
            self.base_size.x,
            self.base_size.y,
            self.base_size.z,
            self.base.mass + added_mass,
            l.thigh_length(),
            l.calf_length(),
            l.links[1].mass,
            l.links[2].mass,
            self.foot_radius,
            self.kp * gain_factor,
            self.kd * gain_factor,
            self.mass() + added_mass,
        ]
    }
}

/// Angles (thigh, calf) that put a foot `ahead` m in front of its thigh joint and `depth` m
/// below it, for a knee pointing backward (`sign` = +1) or forward (−1): two-link inverse
/// kinematics by the law of cosines.
pub fn stance_angles(thigh: f32, calf: f32, ahead: f32, depth: f32, sign: f32) -> (f32, f32) {
    let reach = ahead.hypot(depth);
    let d = reach.clamp((thigh - calf).abs() + 1e-3, thigh + calf - 1e-3);
    let at_hip = ((thigh * thigh + d * d - calf * calf) / (2.0 * thigh * d)).clamp(-1.0, 1.0);
    let at_knee = ((thigh * thigh + calf * calf - d * d) / (2.0 * thigh * calf)).clamp(-1.0, 1.0);
    // The thigh angle that points the leg straight down the line to the foot, then the
    // knee's bend off that line.
    let line = (-ahead).atan2(depth);
    (
        line + sign * at_hip.acos(),
        -sign * (std::f32::consts::PI - at_knee.acos()),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn merged_parts_add_their_moments_about_the_joint_centre_of_mass() {
        let point = |mass: f32, z: f32| Inertial {
            mass,
            com: Vector::new(0.0, 0.0, z),
            inertia: Vector::splat(0.001),
        };
        // 1 kg at z = 0 and 3 kg at z = −0.4: the centre of mass at −0.3, and about it
        // 1·0.3² + 3·0.1² = 0.12 kg·m² across z, on top of the parts' own 0.002.
        let m = point(1.0, 0.0).merged(point(3.0, -0.4));
        assert_eq!(m.mass, 4.0);
        assert!((m.com.z + 0.3).abs() < 1e-6);
        assert!((m.inertia.x - 0.122).abs() < 1e-6 && (m.inertia.y - 0.122).abs() < 1e-6);
        assert!((m.inertia.z - 0.002).abs() < 1e-6);
        // A rod along z: m·l²/12 across it, m·l²/200 along it.
        let rod = Inertial::rod(1.2, Vector::new(0.0, 0.0, -0.3));
        assert!((rod.inertia.x - 0.009).abs() < 1e-5 && (rod.inertia.z - 0.00054).abs() < 1e-5);
    }

    #[test]
    fn stance_angles_reproduce_the_unitree_default_and_put_the_foot_below_the_hip() {
        // Go2's thighs and calves are 0.213 m; its default (0.8, −1.5) stands the foot about
        // 0.31 m below the thigh joint.
        let (t, c) = stance_angles(0.213, 0.213, 0.0, 0.312, 1.0);
        assert!((t - 0.75).abs() < 0.02 && (c + 1.5).abs() < 0.02, "{t} {c}");
        let leg = Leg {
            hip: Vector::ZERO,
            thigh: Vector::ZERO,
            knee: Vector::new(0.0, 0.0, -0.25),
            foot: Vector::new(0.0, 0.0, -0.3),
            links: [Inertial::sphere(1.0, 0.05); 3],
        };
        for sign in [1.0, -1.0] {
            for ahead in [-0.1, 0.0, 0.1] {
                let (t, c) = stance_angles(0.25, 0.3, ahead, 0.4, sign);
                let ([_, _, knee, foot], _) = leg.chain([0.0, t, c]);
                assert!(
                    (foot.x - ahead).abs() < 1e-4 && (foot.z + 0.4).abs() < 1e-4,
                    "{foot:?}"
                );
                // A backward knee sits behind the line to the foot, a forward one ahead of it.
                assert!(
                    sign * (knee.x - 0.5 * ahead) < -0.05,
                    "sign {sign}: knee {knee:?}"
                );
            }
        }
    }
}
