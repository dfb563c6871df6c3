//! The unified rays computed from the rasters instead of the camera, for training: sphere
//! tracing on the obstacle distance field, finished by a cell walk (Amanatides & Woo 1987), so
//! a ray stops exactly where it enters the first obstacle cell.
//!
//! The distance field holds distances between cell centres; a point in a cell whose centre is
//! `d` from the nearest obstacle centre is at least `d − √2·cell` from any obstacle cell, which
//! makes the sphere-tracing steps safe. Once that bound falls below one cell the ray walks cell
//! by cell. The result is exact for the rasterised obstacles, so it differs from the true
//! shapes (and from the camera) by the rasterisation: at most about one cell.

use crate::obs::{ray_bearing, RAYS, RAY_MAX, RAY_MIN};
use crate::terrain::Raster;
use std::f32::consts::SQRT_2;

/// Rays traced together: their independent raster loads overlap in the memory system, which
/// is what bounds the tracer (the rasters of many subfields do not fit in a core's cache).
const LANES: usize = 8;

/// Writes the 128 unified rays seen from `(x, y)` with heading `yaw` into `out`.
pub fn fast_rays(raster: &Raster, (x, y, yaw): (f32, f32, f32), out: &mut [f32]) {
    for (g, chunk) in out[..RAYS].chunks_mut(LANES).enumerate() {
        let mut rays = [Ray::default(); LANES];
        for (k, r) in rays.iter_mut().enumerate().take(chunk.len()) {
            let (s, c) = (yaw + ray_bearing(g * LANES + k)).sin_cos();
            *r = Ray {
                dx: c,
                dy: s,
                t: 0.0,
                live: true,
            };
        }
        let mut live = chunk.len();
        while live > 0 {
            for r in rays.iter_mut().take(chunk.len()) {
                if r.live && !r.advance(raster, x, y, RAY_MAX) {
                    r.live = false;
                    live -= 1;
                }
            }
        }
        for (o, r) in chunk.iter_mut().zip(&rays) {
            *o = r.t.clamp(RAY_MIN, RAY_MAX);
        }
    }
}

/// One ray in flight: unit direction and distance travelled.
#[derive(Clone, Copy, Default)]
struct Ray {
    dx: f32,
    dy: f32,
    t: f32,
    live: bool,
}

impl Ray {
    /// One step from `(ox + t·dx, oy + t·dy)`: a safe sphere-tracing jump, or a walk to the next
    /// cell boundary near obstacles. Returns `false` once the ray has stopped, with `t` the
    /// distance to the first obstacle cell or `max`.
    #[inline(always)]
    fn advance(&mut self, raster: &Raster, ox: f32, oy: f32, max: f32) -> bool {
        let h = raster.cell;
        let size = raster.size();
        let (px, py) = (ox + self.t * self.dx, oy + self.t * self.dy);
        if self.t >= max || !(px >= 0.0 && py >= 0.0 && px < size && py < size) {
            self.t = max;
            return false;
        }
        let (i, j) = (
            ((px / h) as usize).min(raster.n - 1),
            ((py / h) as usize).min(raster.n - 1),
        );
        let d = raster.dist[j * raster.n + i];
        if d == 0 {
            return false;
        }
        let safe = d as f32 * h - SQRT_2 * h;
        if safe > h {
            self.t += safe;
            return true;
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
        self.t += exit(px, self.dx, i).min(exit(py, self.dy, j)).max(0.0) + 1e-4;
        true
    }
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
