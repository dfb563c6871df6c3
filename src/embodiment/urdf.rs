//! A wheeled body from a URDF: total mass from the links' inertials; footprint, height and shape
//! from the collision geometry of every link, placed by the joint tree at zero joint angles.

use super::{WheeledBody, WheeledShape};
use crate::config::RobotConfig;
use crate::error::{Error, Result};
use rapier3d::math::{Rotation, Vector};
use std::collections::HashMap;
use urdf_rs::{Geometry, Pose};

/// What the URDF says about a robot's body.
#[derive(Clone, Debug, PartialEq)]
pub struct UrdfBody {
    pub name: String,
    pub mass: f32,
    pub shape: WheeledShape,
    /// Extents of the collision geometry along x, y and z, m.
    pub length: f32,
    pub width: f32,
    pub height: f32,
}

impl UrdfBody {
    /// Reads URDF text; `source` names it in error messages (a path or a robot's name).
    pub fn parse(text: &str, source: &str) -> Result<Self> {
        let fail = |message: String| Error::Robot {
            source_name: source.to_string(),
            message,
        };
        let robot = read_urdf(text, source)?;
        if robot.links.is_empty() {
            return Err(fail("the URDF has no <link>".into()));
        }
        let poses = link_poses(&robot).map_err(fail)?;

        let mass: f64 = robot.links.iter().map(|l| l.inertial.mass.value).sum();
        // The body keeps it in f32, where 1e39 kg is already infinite.
        if !(mass > 0.0 && (mass as f32).is_finite()) {
            return Err(fail(format!(
                "the links' <inertial> masses sum to {mass} kg; they must sum to a positive mass \
                 below 3.4e38 kg"
            )));
        }

        let (mut lo, mut hi) = (
            Vector::splat(f32::INFINITY),
            Vector::splat(f32::NEG_INFINITY),
        );
        let mut root_cylinder = None;
        for link in &robot.links {
            let is_root = !robot.joints.iter().any(|j| j.child.link == link.name);
            let link_pose = poses[link.name.as_str()];
            for c in &link.collision {
                let (rot, at) = compose(link_pose, pose(&c.origin));
                let half = match &c.geometry {
                    Geometry::Box { size } => Vector::new(
                        0.5 * size.0[0] as f32,
                        0.5 * size.0[1] as f32,
                        0.5 * size.0[2] as f32,
                    ),
                    Geometry::Cylinder { radius, length } => {
                        let (r, l) = (*radius as f32, *length as f32);
                        let upright = (rot * Vector::Z).z.abs() > 0.999;
                        if is_root && upright {
                            root_cylinder = Some(r);
                        }
                        Vector::new(r, r, 0.5 * l)
                    }
                    Geometry::Capsule { radius, length } => {
                        let r = *radius as f32;
                        Vector::new(r, r, 0.5 * *length as f32 + r)
                    }
                    Geometry::Sphere { radius } => Vector::splat(*radius as f32),
                    Geometry::Mesh { filename, .. } => {
                        return Err(fail(format!(
                            "link `{}`: collision mesh `{filename}` is not supported; describe the collision as <box>, <cylinder>, <capsule> or <sphere>",
                            link.name
                        )))
                    }
                };
                if half.min_element() <= 0.0 || !half.is_finite() {
                    return Err(fail(format!(
                        "link `{}`: a collision geometry has a zero, negative or non-finite size",
                        link.name
                    )));
                }
                for k in 0..8 {
                    let corner = Vector::new(
                        if k & 1 == 0 { -half.x } else { half.x },
                        if k & 2 == 0 { -half.y } else { half.y },
                        if k & 4 == 0 { -half.z } else { half.z },
                    );
                    let p = at + rot * corner;
                    lo = lo.min(p);
                    hi = hi.max(p);
                }
            }
        }
        if !lo.is_finite() {
            return Err(fail(
                "no link has a <collision> geometry, so the footprint is unknown".into(),
            ));
        }
        let extent = hi - lo;
        if !extent.is_finite() {
            return Err(fail(
                "a <collision> geometry is too large to measure (not finite in f32)".into(),
            ));
        }
        // A round robot: its root link is an upright cylinder that holds the whole footprint.
        let shape = match root_cylinder {
            Some(r) if extent.x.max(extent.y) <= 2.0 * r + 1e-3 => WheeledShape::Cylinder,
            _ => WheeledShape::Box,
        };
        Ok(UrdfBody {
            name: robot.name,
            mass: mass as f32,
            shape,
            length: extent.x,
            width: extent.y,
            height: extent.z,
        })
    }

    /// The wheeled body with the limits of `cfg`.
    pub fn body(&self, cfg: &RobotConfig) -> WheeledBody {
        let l = &cfg.limits;
        WheeledBody::new(
            self.shape,
            self.mass,
            self.length,
            self.width,
            self.height,
            l.max_lin_vel,
            l.max_ang_vel,
            l.max_lin_acc,
            l.max_ang_acc,
        )
    }
}

/// Parses URDF text; `source` names it in the one-line error.
pub(super) fn read_urdf(text: &str, source: &str) -> Result<urdf_rs::Robot> {
    urdf_rs::read_from_string(text).map_err(|e| Error::Robot {
        source_name: source.to_string(),
        message: format!("not a valid URDF: {}", e.to_string().replace('\n', " ")),
    })
}

type Frame = (Rotation, Vector);

fn pose(p: &Pose) -> Frame {
    let [r, pi, y] = p.rpy.0.map(|v| v as f32);
    let rot =
        Rotation::from_rotation_z(y) * Rotation::from_rotation_y(pi) * Rotation::from_rotation_x(r);
    (rot, vec3(&p.xyz))
}

/// A URDF vector in f32.
pub(super) fn vec3(v: &urdf_rs::Vec3) -> Vector {
    Vector::new(v.0[0] as f32, v.0[1] as f32, v.0[2] as f32)
}

fn compose((ra, ta): Frame, (rb, tb): Frame) -> Frame {
    (ra * rb, ta + ra * tb)
}

/// Every link's pose in the root link's frame, joints at zero.
fn link_poses(robot: &urdf_rs::Robot) -> std::result::Result<HashMap<&str, Frame>, String> {
    let mut parent_of: HashMap<&str, (&str, Frame)> = HashMap::new();
    for j in &robot.joints {
        if parent_of
            .insert(
                j.child.link.as_str(),
                (j.parent.link.as_str(), pose(&j.origin)),
            )
            .is_some()
        {
            return Err(format!(
                "link `{}` is the child of two joints",
                j.child.link
            ));
        }
        for name in [&j.parent.link, &j.child.link] {
            if !robot.links.iter().any(|l| &l.name == name) {
                return Err(format!(
                    "joint `{}` names link `{name}`, which is not defined",
                    j.name
                ));
            }
        }
    }
    let roots: Vec<&str> = robot
        .links
        .iter()
        .map(|l| l.name.as_str())
        .filter(|n| !parent_of.contains_key(n))
        .collect();
    if roots.len() != 1 {
        return Err(format!(
            "the joints must join the links into one tree; these links have no parent: {}",
            roots.join(", ")
        ));
    }
    let mut poses = HashMap::new();
    for link in &robot.links {
        let (mut frame, mut name) = ((Rotation::IDENTITY, Vector::ZERO), link.name.as_str());
        let mut depth = 0;
        while let Some(&(parent, joint)) = parent_of.get(name) {
            frame = compose(joint, frame);
            name = parent;
            depth += 1;
            if depth > robot.links.len() {
                return Err(format!(
                    "the joints form a loop through link `{}`",
                    link.name
                ));
            }
        }
        poses.insert(link.name.as_str(), frame);
    }
    Ok(poses)
}
