//! The obstacle curriculum: obstacles per subfield whose number and size grow with the level
//! (paper §IV-A5, the game-inspired curriculum of 10 × 10 m subfields).

use super::obstacle::{Obstacle, ObstacleShape};
use crate::config::TerrainConfig;
use crate::embodiment::uniform;
use rand::Rng;
use std::f32::consts::PI;

/// Difficulty of `level` in `[0, 1]`: 0 on the first row, 1 on the last.
pub fn difficulty(level: usize, rows: usize) -> f32 {
    if rows <= 1 {
        1.0
    } else {
        level as f32 / (rows - 1) as f32
    }
}

fn lerp(a: f32, b: f32, t: f32) -> f32 {
    a + (b - a) * t
}

/// The obstacles of one subfield at `level`, each wholly inside the subfield (so the rasters
/// hold all of it) and none reaching into the start zone (the disk of
/// `start_radius + clearance` around the centre).
pub fn obstacles(cfg: &TerrainConfig, level: usize, rng: &mut impl Rng) -> Vec<Obstacle> {
    let o = &cfg.obstacles;
    let t = difficulty(level, cfg.rows);
    let count = lerp(o.count[0] as f32, o.count[1] as f32, t).round() as usize;
    let size = [
        lerp(o.size_easy[0], o.size_hard[0], t),
        lerp(o.size_easy[1], o.size_hard[1], t),
    ];
    let total = o.box_weight + o.pyramid_weight + o.cylinder_weight;
    let centre = 0.5 * cfg.subfield_size;
    let keep_free = cfg.start_radius + cfg.clearance;
    let mut out = Vec::with_capacity(count);
    for _ in 0..count {
        let pick = rng.random::<f32>() * total;
        let (a, b) = (uniform(rng, size), uniform(rng, size));
        let shape = if pick < o.box_weight {
            ObstacleShape::Box {
                hx: 0.5 * a,
                hy: 0.5 * b,
            }
        } else if pick < o.box_weight + o.pyramid_weight {
            ObstacleShape::Pyramid {
                hx: 0.5 * a,
                hy: 0.5 * a,
            }
        } else {
            ObstacleShape::Cylinder { radius: 0.5 * a }
        };
        let height = uniform(rng, o.height);
        let yaw = rng.random_range(0.0..PI);
        let mut o = Obstacle {
            shape,
            x: 0.0,
            y: 0.0,
            yaw,
            height,
        };
        let r = o.bounding_radius();
        if 2.0 * r >= cfg.subfield_size {
            continue;
        }
        // A few tries to place it inside the subfield and clear of the start zone; a crowded
        // level keeps fewer.
        for _ in 0..20 {
            o.x = rng.random_range(r..cfg.subfield_size - r);
            o.y = rng.random_range(r..cfg.subfield_size - r);
            if (o.x - centre).hypot(o.y - centre) > keep_free + r {
                out.push(o);
                break;
            }
        }
    }
    out
}
