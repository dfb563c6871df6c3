//! The unified rays computed from the rasters instead of the camera, for training: sphere
//! tracing on the obstacle distance field, finished by a cell walk (Amanatides & Woo 1987), so
//! a ray stops exactly where it enters the first obstacle cell.
//!
//! The distance field holds distances between cell centres; a point in a cell whose centre is
//! `d` from the nearest obstacle centre is at least `d − √2·cell` from any obstacle cell, which
//! makes the sphere-tracing steps safe. Once that bound falls below one cell the ray walks
//! cell by cell. The result is exact for the rasterised obstacles, so it differs from the true
//! shapes (and from the camera) by the rasterisation: at most about one cell.

use crate::obs::{ray_bearing, RAYS, RAY_MAX, RAY_MIN};
use crate::terrain::Raster;
use std::f32::consts::SQRT_2;

/// Writes the 128 unified rays seen from `(x, y)` with heading `yaw` into `out`.
pub fn fast_rays(raster: &Raster, (x, y, yaw): (f32, f32, f32), out: &mut [f32]) {
    for (i, o) in out.iter_mut().enumerate().take(RAYS) {
        let (s, c) = (yaw + ray_bearing(i)).sin_cos();
        *o = trace(raster, x, y, c, s, RAY_MAX).clamp(RAY_MIN, RAY_MAX);
    }
}

/// Distance along the unit direction `(dx, dy)` from `(ox, oy)` to the first obstacle cell, or
/// `max` when there is none within it.
fn trace(raster: &Raster, ox: f32, oy: f32, dx: f32, dy: f32, max: f32) -> f32 {
    let h = raster.cell;
    let size = raster.size();
    let margin = SQRT_2 * h;
    let mut t = 0.0f32;
    while t < max {
        let (px, py) = (ox + t * dx, oy + t * dy);
        if !(px >= 0.0 && py >= 0.0 && px < size && py < size) {
            return max;
        }
        let (i, j) = ((px / h) as usize, (py / h) as usize);
        let d = raster.dist[j.min(raster.n - 1) * raster.n + i.min(raster.n - 1)];
        if d == 0.0 {
            return t;
        }
        let safe = d - margin;
        if safe > h {
            t += safe;
            continue;
        }
        let exit = |p: f32, d: f32, k: usize| {
            if d > 0.0 {
                ((k + 1) as f32 * h - p) / d
            } else if d < 0.0 {
                (k as f32 * h - p) / d
            } else {
                f32::INFINITY
            }
        };
        t += exit(px, dx, i).min(exit(py, dy, j)).max(0.0) + 1e-4;
    }
    max
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::terrain::{Obstacle, ObstacleShape};

    #[test]
    fn a_wall_ahead_is_seen_at_its_distance_within_one_cell() {
        let wall = Obstacle {
            shape: ObstacleShape::Box { hx: 0.1, hy: 3.0 },
            x: 7.1,
            y: 5.0,
            yaw: 0.0,
            height: 0.5,
        };
        let r = Raster::build(&[wall], 10.0, 0.05, 0.05);
        let mut rays = [0.0; RAYS];
        fast_rays(&r, (4.0, 5.0, 0.0), &mut rays);
        for (i, d) in rays.iter().enumerate() {
            let expected = 3.0 / ray_bearing(i).cos();
            assert!((d - expected).abs() <= 0.05, "ray {i}: {d} vs {expected}");
        }
    }
}
