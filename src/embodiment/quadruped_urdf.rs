//! A quadruped from a URDF and its sidecar: the same `QuadrupedBody` the generator draws.
//!
//! The URDF must hold a root link with a `<box>` collision (the base), four revolute hip
//! joints on it (axis x), each followed by a revolute thigh and a revolute calf joint (axis y),
//! and a `<sphere>` collision for each foot, on the calf or on a link fixed to it. Joint origins
//! may not be rotated. Moments of inertia are read as their diagonal.

use super::quadruped::{Inertial, Leg, QuadrupedBody, JOINTS, LEGS};
use super::urdf::{read_urdf, vec3};
use crate::config::QuadrupedSidecar;
use crate::error::{Error, Result};
use rapier3d::math::Vector;
use urdf_rs::{Geometry, JointType, Link, Robot};

/// Reads URDF text (`source` names it in messages) into a body with the sidecar's pose and gains.
pub fn quadruped_from_urdf(
    text: &str,
    source: &str,
    sidecar: &QuadrupedSidecar,
) -> Result<QuadrupedBody> {
    let robot = read_urdf(text, source)?;
    Reader { robot: &robot }
        .body(sidecar)
        .map_err(|message| Error::Robot {
            source_name: source.to_string(),
            message,
        })
}

struct Reader<'a> {
    robot: &'a Robot,
}

type Found<T> = std::result::Result<T, String>;

impl Reader<'_> {
    fn link(&self, name: &str) -> Found<&Link> {
        self.robot
            .links
            .iter()
            .find(|l| l.name == name)
            .ok_or_else(|| format!("link `{name}` is named by a joint but not defined"))
    }

    fn inertial(link: &Link) -> Inertial {
        let i = &link.inertial;
        Inertial {
            mass: i.mass.value as f32,
            com: vec3(&i.origin.xyz),
            inertia: Vector::new(
                i.inertia.ixx as f32,
                i.inertia.iyy as f32,
                i.inertia.izz as f32,
            )
            .max(Vector::splat(1e-6)),
        }
    }

    /// The one revolute joint whose parent is `link`.
    fn revolute_below(&self, link: &str, what: &str) -> Found<&urdf_rs::Joint> {
        let below: Vec<_> = self
            .robot
            .joints
            .iter()
            .filter(|j| j.parent.link == link && matches!(j.joint_type, JointType::Revolute))
            .collect();
        match below.as_slice() {
            [j] => Ok(j),
            _ => Err(format!(
                "link `{link}` needs exactly one revolute {what} joint below it, found {}",
                below.len()
            )),
        }
    }

    fn unrotated(j: &urdf_rs::Joint) -> Found<()> {
        if j.origin.rpy.0.iter().any(|a| a.abs() > 1e-9) {
            return Err(format!(
                "joint `{}`: a rotated joint origin (rpy) is not supported",
                j.name
            ));
        }
        Ok(())
    }

    fn check_joint(j: &urdf_rs::Joint, axis: Vector) -> Found<()> {
        Self::unrotated(j)?;
        if (vec3(&j.axis.xyz) - axis).length() > 1e-4 {
            return Err(format!(
                "joint `{}`: axis {:?} must be {axis:?}",
                j.name, j.axis.xyz.0
            ));
        }
        if !(j.limit.effort > 0.0 && j.limit.velocity > 0.0 && j.limit.lower < j.limit.upper) {
            return Err(format!(
                "joint `{}`: <limit> needs lower < upper and a positive effort and velocity",
                j.name
            ));
        }
        Ok(())
    }

    /// The foot sphere on `calf` or on a link fixed to it: its centre in the calf's frame,
    /// radius and the fixed link's inertial.
    fn foot(&self, calf: &Link) -> Found<(Vector, f32, Option<Inertial>)> {
        let sphere = |l: &Link| {
            l.collision.iter().find_map(|c| match c.geometry {
                Geometry::Sphere { radius } => Some((vec3(&c.origin.xyz), radius as f32)),
                _ => None,
            })
        };
        if let Some((at, r)) = sphere(calf) {
            return Ok((at, r, None));
        }
        for j in &self.robot.joints {
            if j.parent.link == calf.name && matches!(j.joint_type, JointType::Fixed) {
                Self::unrotated(j)?;
                let foot = self.link(&j.child.link)?;
                if let Some((at, r)) = sphere(foot) {
                    let mut i = Self::inertial(foot);
                    let origin = vec3(&j.origin.xyz);
                    i.com += origin;
                    return Ok((origin + at, r, Some(i)));
                }
            }
        }
        Err(format!(
            "link `{}` has no <sphere> foot collision, on itself or on a link fixed to it",
            calf.name
        ))
    }

    fn body(&self, sidecar: &QuadrupedSidecar) -> Found<QuadrupedBody> {
        let robot = self.robot;
        let root = robot
            .links
            .iter()
            .find(|l| !robot.joints.iter().any(|j| j.child.link == l.name))
            .ok_or("the joints leave no root link")?;
        let (base_center, base_size) = root
            .collision
            .iter()
            .find_map(|c| match &c.geometry {
                Geometry::Box { size } => Some((vec3(&c.origin.xyz), vec3(size))),
                _ => None,
            })
            .ok_or_else(|| format!("root link `{}` has no <box> collision", root.name))?;
        let mut hips: Vec<&urdf_rs::Joint> = robot
            .joints
            .iter()
            .filter(|j| j.parent.link == root.name && matches!(j.joint_type, JointType::Revolute))
            .collect();
        if hips.len() != LEGS {
            return Err(format!(
                "root link `{}` needs 4 revolute hip joints, found {}",
                root.name,
                hips.len()
            ));
        }
        // FL, FR, RL, RR: front before rear, then left before right; one hip per quadrant.
        let key = |j: &urdf_rs::Joint| (j.origin.xyz.0[0] < 0.0, j.origin.xyz.0[1] < 0.0);
        hips.sort_by_key(|j| key(j));
        let quadrants: Vec<_> = hips.iter().map(|j| key(j)).collect();
        if quadrants != [(false, false), (false, true), (true, false), (true, true)]
            || hips
                .iter()
                .any(|j| j.origin.xyz.0[0] == 0.0 || j.origin.xyz.0[1] == 0.0)
        {
            let names: Vec<&str> = hips.iter().map(|j| j.name.as_str()).collect();
            return Err(format!(
                "hip joints {} must sit one in each quadrant of the base (x front/rear, y left/right)",
                names.join(", ")
            ));
        }
        let mut limits = [[0.0; 2]; JOINTS];
        let mut torque = [0.0; JOINTS];
        let mut velocity = [0.0; JOINTS];
        let mut feet_radius = None;
        let mut legs = Vec::with_capacity(LEGS);
        for (i, hip) in hips.iter().enumerate() {
            let hip_link = self.link(&hip.child.link)?;
            let thigh = self.revolute_below(&hip_link.name, "thigh")?;
            let thigh_link = self.link(&thigh.child.link)?;
            let calf = self.revolute_below(&thigh_link.name, "calf")?;
            let calf_link = self.link(&calf.child.link)?;
            let joints = [*hip, thigh, calf];
            for (k, (j, axis)) in joints
                .iter()
                .zip([Vector::X, Vector::Y, Vector::Y])
                .enumerate()
            {
                Self::check_joint(j, axis)?;
                let l = &j.limit;
                limits[3 * i + k] = [l.lower as f32, l.upper as f32];
                torque[3 * i + k] = l.effort as f32;
                velocity[3 * i + k] = l.velocity as f32;
            }
            let (foot, radius, foot_inertial) = self.foot(calf_link)?;
            feet_radius = Some(radius);
            let mut calf_inertial = Self::inertial(calf_link);
            if let Some(f) = foot_inertial {
                calf_inertial = calf_inertial.merged(f);
            }
            legs.push(Leg {
                hip: vec3(&hip.origin.xyz),
                thigh: vec3(&thigh.origin.xyz),
                knee: vec3(&calf.origin.xyz),
                foot,
                links: [
                    Self::inertial(hip_link),
                    Self::inertial(thigh_link),
                    calf_inertial,
                ],
            });
        }
        Ok(QuadrupedBody {
            name: robot.name.clone(),
            layout: sidecar.layout,
            base_center,
            base_size,
            base: Self::inertial(root),
            legs: legs.try_into().expect("four legs"),
            foot_radius: feet_radius.expect("four feet"),
            limits,
            torque_limit: torque,
            velocity_limit: velocity,
            kp: sidecar.kp,
            kd: sidecar.kd,
            default_pose: sidecar.default_pose,
            action_scale: sidecar.action_scale,
            camera: Vector::new(sidecar.camera.x, sidecar.camera.y, sidecar.camera.z),
        })
    }
}
