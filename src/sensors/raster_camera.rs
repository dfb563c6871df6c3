//! The depth camera's unified rays computed on the raster instead of rendered: what the
//! §IV-B1 conversion (`DepthToRays`) makes of the camera's full image, without casting its
//! `width × height` rays into rapier.
//!
//! On the raster every obstacle is a column of cells over a flat floor. A pixel whose ray
//! rises `s` metres per horizontal metre from a camera `z` above the floor passes over a cell
//! entered `r_in` and left `r_out` horizontally from the camera; it returns a point of that
//! cell's column of height `h` that the conversion counts as obstacle (at least the ground
//! threshold `g` high) exactly when
//!
//! `(g − z) / r_in ≤ s ≤ (h − z) / r_out` (for `h < z`: it may come down onto the top), or
//! `(g − z) / r_in ≤ s ≤ (h − z) / r_in` (for `h ≥ z`: only the side faces it),
//!
//! and its z-depth lies in the camera's range. So each image column's pixels in one unified bin
//! (a `Strip`, their slopes sorted) are marched together along their bearing in the ground
//! plane (`Tracer::cross`: sphere tracing on the distance field, cell by cell near and through
//! obstacles), and the first obstacle cell whose slope interval holds one of the strip's pixels
//! is the strip's nearest return. A bin's nearest obstacle is the nearest over its strips, as
//! in the conversion; whether a bin without one saw free floor to the far clamp depends only
//! on the camera (`open`), except where an obstacle nearer than the camera's minimum range
//! blanks a pixel (which the conversion reads as free, as it reads any pixel without a return
//! that looks at or below the horizon). The interpolation of unobserved bins is the
//! conversion's own (`fill_rays`).
//!
//! It differs from the rendered rays by the rasterisation (about a cell), by taking each strip's
//! pixels along their mean bearing, and by placing a hit at the cell's entry.

use super::camera::DepthCamera;
use super::fast_rays::{Crossing, Ray, Tracer};
use super::unify::fill_rays;
use crate::obs::{ray_bin, RAYS, RAY_MAX};
use crate::terrain::{Obstacle, Raster, NO_OWNER};

/// Pixels of one image column in one unified bin whose bearings lie within `SPREAD` of the
/// first's: a tilted camera's columns fan out toward the bottom of the image, so one bearing
/// for a whole column misplaces the edges of obstacles.
const SPREAD: f32 = 0.002;

/// Pixels of one image column whose bearings fall in one unified bin, within `SPREAD`.
#[derive(Clone, Debug)]
struct Strip {
    bin: usize,
    /// The bearing of its first pixel, rad.
    first: f32,
    /// Unit bearing in the base frame: the mean of its pixels'.
    dir: (f32, f32),
    /// Each pixel's slope (rise per horizontal metre), ascending, and its horizontal distance
    /// per metre of z-depth.
    slopes: Vec<f32>,
    horizontal: Vec<f32>,
}

/// What a strip's pixels make of one obstacle cell.
enum Return {
    /// None of them returns a point of it.
    Miss,
    /// One returns an obstacle point.
    Hit,
    /// Some reach it, but nearer than the camera's minimum range or beyond its maximum, so they
    /// read no return: pixels `slopes[from..to]`.
    Blank { from: usize, to: usize },
}

/// A camera's per-strip tables for computing its unified rays on the raster.
#[derive(Clone, Debug)]
pub struct RasterCamera {
    strips: Vec<Strip>,
    /// The camera's position in the base frame (horizontal, and height above the floor), m.
    mount: (f32, f32),
    z: f32,
    range: [f32; 2],
    ground_threshold: f32,
    /// Per bin: whether one of its pixels at or below the horizon reads free floor to the far
    /// clamp, or no return, when nothing stands in its way.
    open: [bool; RAYS],
    /// The first and last bins the camera's pixels reach.
    covered: (usize, usize),
}

impl RasterCamera {
    /// The tables of `camera`; points lower than `ground_threshold` count as floor.
    pub fn new(camera: &DepthCamera, ground_threshold: f32) -> Self {
        let spec = camera.spec;
        let (sp, cp) = spec.mount.pitch.sin_cos();
        let [min_range, max_range] = spec.range;
        let z = spec.mount.z;
        let mut strips: Vec<Strip> = Vec::new();
        let mut open = [false; RAYS];
        let (mut lo, mut hi) = (RAYS, 0);
        for u in 0..spec.width {
            let first = strips.len();
            for v in 0..spec.height {
                let d = camera.pixel_dir(v * spec.width + u);
                let bearing = d.y.atan2(d.x);
                let Some(bin) = ray_bin(bearing) else {
                    continue;
                };
                (lo, hi) = (lo.min(bin), hi.max(bin));
                let flat = d.x.hypot(d.y);
                let (slope, horizontal) = (d.z / flat, flat / (d.x * cp - d.z * sp));
                if slope <= 0.0 {
                    let floor = if slope < 0.0 {
                        z / -slope
                    } else {
                        f32::INFINITY
                    };
                    let depth = floor / horizontal;
                    open[bin] |= floor >= RAY_MAX || depth > max_range || depth < min_range;
                }
                let same = |s: &Strip| s.bin == bin && (s.first - bearing).abs() <= SPREAD;
                let k = match strips[first..].iter().position(same) {
                    Some(k) => first + k,
                    None => {
                        strips.push(Strip {
                            bin,
                            first: bearing,
                            dir: (0.0, 0.0),
                            slopes: Vec::new(),
                            horizontal: Vec::new(),
                        });
                        strips.len() - 1
                    }
                };
                let s = &mut strips[k];
                s.dir = (s.dir.0 + d.x / flat, s.dir.1 + d.y / flat);
                s.slopes.push(slope);
                s.horizontal.push(horizontal);
            }
        }
        for s in &mut strips {
            let l = s.dir.0.hypot(s.dir.1);
            s.dir = (s.dir.0 / l, s.dir.1 / l);
            let mut order: Vec<usize> = (0..s.slopes.len()).collect();
            order.sort_by(|&a, &b| s.slopes[a].total_cmp(&s.slopes[b]));
            s.slopes = order.iter().map(|&k| s.slopes[k]).collect();
            s.horizontal = order.iter().map(|&k| s.horizontal[k]).collect();
        }
        RasterCamera {
            strips,
            mount: (spec.mount.x, spec.mount.y),
            z,
            range: spec.range,
            ground_threshold,
            open,
            covered: (lo, hi),
        }
    }

    /// Writes the 128 unified rays that the camera on a base at `(x, y)` facing `yaw` sees on
    /// `raster`, built from `obstacles`, into `out`.
    pub fn rays(
        &self,
        raster: &Raster,
        obstacles: &[Obstacle],
        (x, y, yaw): (f32, f32, f32),
        out: &mut [f32],
    ) {
        let (s, c) = yaw.sin_cos();
        let (ox, oy) = (
            x + c * self.mount.0 - s * self.mount.1,
            y + s * self.mount.0 + c * self.mount.1,
        );
        let tracer = Tracer::new(raster, ox, oy);
        let mut nearest = [RAY_MAX; RAYS];
        let mut seen = self.open;
        for strip in &self.strips {
            let (dx, dy) = strip.dir;
            let mut ray = Ray::new((c * dx - s * dy, s * dx + c * dy), 0.0);
            // Pixels blanked by a nearer cell (the hull of their indices, end excluded) return
            // nothing beyond it.
            let mut blank: Option<(usize, usize)> = None;
            loop {
                match tracer.cross(&mut ray, RAY_MAX) {
                    Crossing::Free => {}
                    Crossing::Done => break,
                    Crossing::Obstacle { cell, t_in, t_out } => {
                        let Some(column) =
                            column(raster, obstacles, cell, (ox, oy), ray.dir(), (t_in, t_out))
                        else {
                            continue;
                        };
                        match self.meets(strip, column, blank) {
                            Return::Miss => {}
                            Return::Hit => {
                                nearest[strip.bin] = nearest[strip.bin].min(t_in);
                                seen[strip.bin] = true;
                                break;
                            }
                            Return::Blank { from, to } => {
                                seen[strip.bin] |= strip.slopes[from] <= 0.0;
                                blank = Some(
                                    blank.map_or((from, to), |(a, b)| (a.min(from), b.max(to))),
                                );
                            }
                        }
                    }
                }
            }
        }
        fill_rays(&nearest, &seen, self.covered, out);
    }
}

/// The part of an obstacle over which a ray passes within one cell: where it enters and
/// leaves it, m from the camera, and the obstacle's height there.
#[derive(Clone, Copy, Debug)]
struct Column {
    t_in: f32,
    t_out: f32,
    h_in: f32,
    h_out: f32,
}

/// What the ray from `o` along the unit `dir`, crossing obstacle cell `cell` from `t_in` to
/// `t_out`, passes over: on the true footprint of the obstacle that owns the cell (its edges
/// then lie where the rendered camera sees them, not on the cell's border: a cell counts as
/// obstacle when its centre lies inside one, so cells stick out where an edge runs oblique to
/// the grid), or the cell at its raster height for a raster without owners. `None` where the
/// ray misses the footprint within the cell.
fn column(
    raster: &Raster,
    obstacles: &[Obstacle],
    cell: usize,
    o: (f32, f32),
    dir: (f32, f32),
    (t_in, t_out): (f32, f32),
) -> Option<Column> {
    let owner = raster.owner.get(cell).filter(|&&k| k != NO_OWNER);
    let Some(obstacle) = owner.and_then(|&k| obstacles.get(k as usize)) else {
        let h = raster.height[cell];
        return Some(Column {
            t_in,
            t_out,
            h_in: h,
            h_out: h,
        });
    };
    let (a, b) = obstacle.chord(o, dir)?;
    let (t_in, t_out) = (t_in.max(a), t_out.min(b));
    let height = |t: f32| {
        // Just inside the footprint, so that a box's edge reads its height.
        let t = t.clamp(a + 1e-4, (b - 1e-4).max(a + 1e-4));
        obstacle.height_at(o.0 + t * dir.0, o.1 + t * dir.1)
    };
    (t_in < t_out).then(|| Column {
        t_in,
        t_out,
        h_in: height(t_in),
        h_out: height(t_out),
    })
}

impl RasterCamera {
    /// What `strip`'s pixels, less those `blank`ed, make of `column` (the module's
    /// inequalities, with the height read where the ray enters and leaves it: a pyramid's
    /// face is straight between them).
    fn meets(&self, strip: &Strip, column: Column, blank: Option<(usize, usize)>) -> Return {
        let (z, g) = (self.z, self.ground_threshold);
        let Column {
            t_in,
            t_out,
            h_in,
            h_out,
        } = column;
        if h_in.max(h_out) < g {
            return Return::Miss;
        }
        let t_in = t_in.max(1e-3);
        let lo = (g - z) / t_in;
        let hi = ((h_in - z) / t_in).max((h_out - z) / t_out);
        let from = strip.slopes.partition_point(|&s| s < lo);
        let to = strip.slopes.partition_point(|&s| s <= hi);
        let [min_range, max_range] = self.range;
        let mut blanked = None;
        for k in from..to {
            if blank.is_some_and(|(a, b)| (a..b).contains(&k)) {
                continue;
            }
            let depth = t_in / strip.horizontal[k];
            if (min_range..=max_range).contains(&depth) {
                return Return::Hit;
            }
            blanked = Some(blanked.map_or((k, k + 1), |(a, _)| (a, k + 1)));
        }
        match blanked {
            Some((from, to)) => Return::Blank { from, to },
            None => Return::Miss,
        }
    }
}
