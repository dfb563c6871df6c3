//! The unified rays computed from the rasters instead of the camera, for training: sphere
//! tracing on the obstacle distance field, finished by a cell walk (Amanatides & Woo 1987), so
//! a ray stops exactly where it enters the first obstacle cell.
//!
//! The distance field holds distances between cell centres; a point in a cell whose centre is
//! `d` from the nearest obstacle centre is at least `d − √2·cell` from any obstacle cell, which
//! makes the sphere-tracing steps safe. Once that bound falls below one cell the ray walks cell
//! by cell. The result is exact for the rasterised obstacles, so it differs from the true
//! shapes (and from the camera) by the rasterisation: at most about one cell.

use crate::obs::{ray_directions, RAYS, RAY_MAX, RAY_MIN};
use crate::terrain::Raster;
use std::f32::consts::SQRT_2;

/// Rays traced together: their independent raster loads overlap in the memory system, which
/// is what bounds the tracer (the rasters of many subfields do not fit in a core's cache).
const LANES: usize = 8;

/// Writes the 128 unified rays seen from `(x, y)` with heading `yaw` into `out`.
pub fn fast_rays(raster: &Raster, (x, y, yaw): (f32, f32, f32), out: &mut [f32]) {
    let tracer = Tracer::new(raster, x, y);
    // Every ray leaves from the same cell: its clearance is a safe first jump for all of them.
    let Some(first) = tracer.safe_jump(x, y) else {
        out[..RAYS].fill(RAY_MIN);
        return;
    };
    let (s, c) = yaw.sin_cos();
    let dirs = ray_directions();
    for (chunk, dirs) in out[..RAYS]
        .chunks_exact_mut(LANES)
        .zip(dirs.chunks_exact(LANES))
    {
        let mut rays = [Ray::default(); LANES];
        for (r, &(cb, sb)) in rays.iter_mut().zip(dirs) {
            *r = Ray::new((c * cb - s * sb, s * cb + c * sb), first);
        }
        let mut live = LANES;
        while live > 0 {
            for r in rays.iter_mut() {
                if r.live && !tracer.advance(r) {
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

/// One ray in flight: unit direction, its reciprocals, and the distance travelled.
#[derive(Clone, Copy, Default)]
pub(super) struct Ray {
    dx: f32,
    dy: f32,
    inv_dx: f32,
    inv_dy: f32,
    t: f32,
    live: bool,
}

impl Ray {
    /// A ray along the unit direction `(dx, dy)`, `t` from its origin.
    pub(super) fn new((dx, dy): (f32, f32), t: f32) -> Self {
        Ray {
            dx,
            dy,
            inv_dx: 1.0 / dx,
            inv_dy: 1.0 / dy,
            t,
            live: true,
        }
    }
}

/// Where a ray that may pass obstacle cells (`Tracer::cross`) is after one step.
pub(super) enum Crossing {
    /// Over the floor.
    Free,
    /// It crossed `cell`, an obstacle cell or one beside it, entering it `t_in` and leaving it
    /// `t_out` from its origin.
    Obstacle { cell: usize, t_in: f32, t_out: f32 },
    /// Off the raster or past its end.
    Done,
}

/// The raster and the rays' common origin.
pub(super) struct Tracer<'a> {
    raster: &'a Raster,
    ox: f32,
    oy: f32,
    inv_cell: f32,
    size: f32,
}

impl<'a> Tracer<'a> {
    pub(super) fn new(raster: &'a Raster, ox: f32, oy: f32) -> Self {
        Tracer {
            raster,
            ox,
            oy,
            inv_cell: 1.0 / raster.cell,
            size: raster.size(),
        }
    }

    /// The cell holding `(px, py)`, or `None` off the raster.
    #[inline(always)]
    fn cell(&self, px: f32, py: f32) -> Option<(usize, usize)> {
        if px >= 0.0 && py >= 0.0 && px < self.size && py < self.size {
            let n = self.raster.n - 1;
            let i = ((px * self.inv_cell) as usize).min(n);
            let j = ((py * self.inv_cell) as usize).min(n);
            Some((i, j))
        } else {
            None
        }
    }

    /// How far any ray from `(px, py)` may go without reaching an obstacle cell; `None` inside
    /// one. Off the raster there are no obstacles.
    #[inline(always)]
    pub(super) fn safe_jump(&self, px: f32, py: f32) -> Option<f32> {
        match self.cell(px, py) {
            None => Some(RAY_MAX),
            Some((i, j)) => match self.raster.dist[j * self.raster.n + i] {
                0 => None,
                d => Some((d as f32 - SQRT_2) * self.raster.cell),
            },
        }
    }

    /// One step of `r`: a safe sphere-tracing jump, or a walk to the next cell boundary near
    /// obstacles. Returns `false` once the ray has stopped, with `t` the distance to the first
    /// obstacle cell or the far clamp.
    #[inline(always)]
    fn advance(&self, r: &mut Ray) -> bool {
        let h = self.raster.cell;
        let (px, py) = (self.ox + r.t * r.dx, self.oy + r.t * r.dy);
        let Some((i, j)) = self.cell(px, py).filter(|_| r.t < RAY_MAX) else {
            r.t = RAY_MAX;
            return false;
        };
        let d = self.raster.dist[j * self.raster.n + i];
        if d == 0 {
            return false;
        }
        let safe = (d as f32 - SQRT_2) * h;
        r.t += if safe > h {
            safe
        } else {
            self.to_boundary(r, (px, py), (i, j))
        };
        true
    }

    /// One step of a ray that passes obstacle cells instead of stopping in them (the camera on
    /// the raster, `raster_camera`), up to `end`: a sphere-tracing jump or a walk to the next
    /// cell boundary over the floor, the whole cell in an obstacle cell or one beside it.
    #[inline(always)]
    pub(super) fn cross(&self, r: &mut Ray, end: f32) -> Crossing {
        let (px, py) = (self.ox + r.t * r.dx, self.oy + r.t * r.dy);
        let Some((i, j)) = self.cell(px, py).filter(|_| r.t < end) else {
            return Crossing::Done;
        };
        let cell = j * self.raster.n + i;
        let d = self.raster.dist[cell];
        let step = self.to_boundary(r, (px, py), (i, j));
        if d <= 1 {
            let t_in = r.t;
            r.t += step;
            return Crossing::Obstacle {
                cell,
                t_in,
                t_out: r.t,
            };
        }
        let safe = (d as f32 - SQRT_2) * self.raster.cell;
        r.t += if safe > self.raster.cell { safe } else { step };
        Crossing::Free
    }

    /// The distance from `p`, in cell `(i, j)`, along `r` to the next cell boundary, and a
    /// little past it.
    #[inline(always)]
    fn to_boundary(&self, r: &Ray, (px, py): (f32, f32), (i, j): (usize, usize)) -> f32 {
        let h = self.raster.cell;
        let exit = |p: f32, inv: f32, k: usize| {
            if inv > 0.0 {
                ((k + 1) as f32 * h - p) * inv
            } else {
                (k as f32 * h - p) * inv
            }
        };
        exit(px, r.inv_dx, i).min(exit(py, r.inv_dy, j)).max(0.0) + 1e-4
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::obs::ray_bearing;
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
