//! Obstacle shapes of the obstacle fields, described once and turned into rapier colliders
//! (`physics`) and height rasters (`raster`) from the same numbers.

use serde::{Deserialize, Serialize};

/// The footprint and profile of one obstacle.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum ObstacleShape {
    /// A box with half-extents `hx`, `hy` in its own frame.
    Box { hx: f32, hy: f32 },
    /// A square-based pyramid with base half-extents `hx`, `hy` and its apex over the centre.
    Pyramid { hx: f32, hy: f32 },
    /// An upright cylinder.
    Cylinder { radius: f32 },
}

/// One obstacle standing on the floor, in subfield coordinates (origin at the subfield's
/// corner, z up).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Obstacle {
    pub shape: ObstacleShape,
    pub x: f32,
    pub y: f32,
    /// Rotation about z, rad.
    pub yaw: f32,
    pub height: f32,
}

impl Obstacle {
    /// Radius of the smallest vertical cylinder around the obstacle, about its centre.
    pub fn bounding_radius(&self) -> f32 {
        match self.shape {
            ObstacleShape::Box { hx, hy } | ObstacleShape::Pyramid { hx, hy } => hx.hypot(hy),
            ObstacleShape::Cylinder { radius } => radius,
        }
    }

    /// Height of the obstacle's top surface over the floor point `(px, py)`, or 0 off it.
    pub fn height_at(&self, px: f32, py: f32) -> f32 {
        let (dx, dy) = (px - self.x, py - self.y);
        let (s, c) = self.yaw.sin_cos();
        let (u, v) = (c * dx + s * dy, -s * dx + c * dy);
        match self.shape {
            ObstacleShape::Box { hx, hy } => {
                if u.abs() <= hx && v.abs() <= hy {
                    self.height
                } else {
                    0.0
                }
            }
            ObstacleShape::Pyramid { hx, hy } => {
                let t = (u.abs() / hx).max(v.abs() / hy);
                if t <= 1.0 {
                    self.height * (1.0 - t)
                } else {
                    0.0
                }
            }
            ObstacleShape::Cylinder { radius } => {
                if dx * dx + dy * dy <= radius * radius {
                    self.height
                } else {
                    0.0
                }
            }
        }
    }
}
