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

    /// Where the horizontal line from `o` along the unit direction `dir` enters and leaves the
    /// obstacle's footprint, as distances from `o` (the entry clamped at 0), if it meets it:
    /// the slab test in the obstacle's frame for boxes and pyramids, the circle for cylinders.
    pub fn chord(&self, o: (f32, f32), dir: (f32, f32)) -> Option<(f32, f32)> {
        let (dx, dy) = (o.0 - self.x, o.1 - self.y);
        let (s, c) = self.yaw.sin_cos();
        let (u, v) = (c * dx + s * dy, -s * dx + c * dy);
        let (du, dv) = (c * dir.0 + s * dir.1, -s * dir.0 + c * dir.1);
        let (enter, leave) = match self.shape {
            ObstacleShape::Box { hx, hy } | ObstacleShape::Pyramid { hx, hy } => {
                let slab = |p: f32, d: f32, half: f32| {
                    if d.abs() < 1e-9 {
                        if p.abs() <= half {
                            (f32::NEG_INFINITY, f32::INFINITY)
                        } else {
                            (f32::INFINITY, f32::NEG_INFINITY)
                        }
                    } else {
                        let (a, b) = ((-half - p) / d, (half - p) / d);
                        (a.min(b), a.max(b))
                    }
                };
                let (a, b) = (slab(u, du, hx), slab(v, dv, hy));
                (a.0.max(b.0), a.1.min(b.1))
            }
            ObstacleShape::Cylinder { radius } => {
                let along = -(u * du + v * dv);
                let half2 = radius * radius - (u * u + v * v - along * along);
                if half2 < 0.0 {
                    return None;
                }
                (along - half2.sqrt(), along + half2.sqrt())
            }
        };
        (enter <= leave && leave >= 0.0).then_some((enter.max(0.0), leave))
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
