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
//! and its z-depth lies in the camera's range. So the pixels of each unified bin (a `Strip`,
//! their slopes sorted) are marched together along the bin's bearing in the ground plane
//! (`Tracer::cross`: sphere tracing on the distance field, cell by cell through obstacle
//! cells and the cells beside them). At each such cell the pixels whose slopes could meet the
//! cell's owner obstacle (`Raster::owner`) are tested along their own bearings against its
//! true footprint (`Obstacle::chord`), so that its edges fall where the rendered camera sees
//! them; the first pixel that returns a point of it gives the bin's nearest obstacle, as in
//! the conversion. Whether a bin without one saw free floor to the far clamp depends only on
//! the camera (`open`), except where an obstacle nearer than the camera's minimum range
//! blanks a pixel (which the conversion reads as free, as it reads any pixel without a return
//! that looks at or below the horizon). The interpolation of unobserved bins is the
//! conversion's own (`fill_rays`). A raster without owners (hard terrain) falls back to the
//! cells' own heights.
//!
//! It differs from the rendered rays by a cell or so where the obstacles' shapes matter and by
//! the march's bearing at the edges of the bins (`tests/sensors.rs` holds 99 % of the rays to
//! the rendered ones within two cells).

use super::camera::DepthCamera;
use super::fast_rays::{Crossing, Ray, Tracer};
use super::unify::fill_rays;
use crate::obs::{ray_bin, RAYS, RAY_MAX};
use crate::terrain::{Obstacle, ObstacleShape, Raster, NO_OWNER};
use std::sync::{Arc, Mutex};

/// The pixels whose bearings fall in one unified bin.
#[derive(Clone, Debug)]
struct Strip {
    bin: usize,
    /// Unit bearing in the base frame: the mean of its pixels'.
    dir: (f32, f32),
    /// Each pixel's slope (rise per horizontal metre), ascending, its horizontal distance per
    /// metre of z-depth, and its own unit bearing in the base frame.
    slopes: Vec<f32>,
    horizontal: Vec<f32>,
    dirs: Vec<(f32, f32)>,
}

/// How far (m) around the strip's crossing of a cell its pixels' own bearings may meet the
/// cell's obstacle: a bin is 0.7° wide, 0.1 m at the far clamp.
const PAD: f32 = 0.1;

/// What a strip's pixels make of one obstacle cell.
enum Return {
    /// None of them returns a point of it.
    Miss,
    /// One returns an obstacle point, this far from the camera.
    Hit(f32),
    /// Some reach it, but nearer than the camera's minimum range or beyond its maximum, so they
    /// read no return: pixels `slopes[from..to]`.
    Blank { from: usize, to: usize },
}

/// A camera's pixels grouped by unified bin. They depend only on its resolution, field of view
/// and pitch, so cameras that share those share one table (`StripCache`).
#[derive(Clone, Debug)]
pub struct Strips {
    strips: Vec<Strip>,
    /// The first and last bins the camera's pixels reach.
    covered: (usize, usize),
}

impl Strips {
    /// The strips of `camera`'s image.
    pub fn new(camera: &DepthCamera) -> Self {
        let spec = camera.spec;
        let (sp, cp) = spec.mount.pitch.sin_cos();
        let mut strips: Vec<Strip> = Vec::new();
        let mut of_bin = [usize::MAX; RAYS];
        let (mut lo, mut hi) = (RAYS, 0);
        for u in 0..spec.width {
            for v in 0..spec.height {
                let d = camera.pixel_dir(v * spec.width + u);
                let Some(bin) = ray_bin(d.y.atan2(d.x)) else {
                    continue;
                };
                (lo, hi) = (lo.min(bin), hi.max(bin));
                let flat = d.x.hypot(d.y);
                if of_bin[bin] == usize::MAX {
                    of_bin[bin] = strips.len();
                    strips.push(Strip {
                        bin,
                        dir: (0.0, 0.0),
                        slopes: Vec::new(),
                        horizontal: Vec::new(),
                        dirs: Vec::new(),
                    });
                }
                let s = &mut strips[of_bin[bin]];
                let own = (d.x / flat, d.y / flat);
                s.dir = (s.dir.0 + own.0, s.dir.1 + own.1);
                s.slopes.push(d.z / flat);
                s.horizontal.push(flat / (d.x * cp - d.z * sp));
                s.dirs.push(own);
            }
        }
        for s in &mut strips {
            let l = s.dir.0.hypot(s.dir.1);
            s.dir = (s.dir.0 / l, s.dir.1 / l);
            let mut order: Vec<usize> = (0..s.slopes.len()).collect();
            order.sort_by(|&a, &b| s.slopes[a].total_cmp(&s.slopes[b]));
            s.slopes = order.iter().map(|&k| s.slopes[k]).collect();
            s.horizontal = order.iter().map(|&k| s.horizontal[k]).collect();
            s.dirs = order.iter().map(|&k| s.dirs[k]).collect();
        }
        Strips {
            strips,
            covered: (lo, hi),
        }
    }
}

/// The strips of the cameras seen so far, keyed by resolution, field of view and pitch, so that
/// envs with the same camera read one table (at 9,216 pixels it is 150 KB; one per env at
/// N = 1024 would not stay in cache). It keeps at most `STRIP_CACHE` tables; a camera beyond
/// them gets its own.
#[derive(Debug, Default)]
pub struct StripCache(Mutex<Vec<(StripKey, Arc<Strips>)>>);

type StripKey = (usize, usize, u32, u32);

/// The most tables a `StripCache` keeps.
pub const STRIP_CACHE: usize = 64;

impl StripCache {
    /// The strips of `camera`, shared with the cameras of the same image and pitch.
    pub fn get(&self, camera: &DepthCamera) -> Arc<Strips> {
        let spec = camera.spec;
        let key = (
            spec.width,
            spec.height,
            spec.hfov.to_bits(),
            spec.mount.pitch.to_bits(),
        );
        let mut cached = self.0.lock().unwrap_or_else(|e| e.into_inner());
        if let Some((_, s)) = cached.iter().find(|(k, _)| *k == key) {
            return s.clone();
        }
        let strips = Arc::new(Strips::new(camera));
        if cached.len() < STRIP_CACHE {
            cached.push((key, strips.clone()));
        }
        strips
    }
}

/// A camera's tables for computing its unified rays on the raster.
#[derive(Clone, Debug)]
pub struct RasterCamera {
    strips: Arc<Strips>,
    /// The camera's position in the base frame (horizontal, and height above the floor), m.
    mount: (f32, f32),
    z: f32,
    range: [f32; 2],
    ground_threshold: f32,
    /// Per bin: whether one of its pixels at or below the horizon reads free floor to the far
    /// clamp, or no return, when nothing stands in its way.
    open: [bool; RAYS],
}

impl RasterCamera {
    /// The tables of `camera`; points lower than `ground_threshold` count as floor.
    pub fn new(camera: &DepthCamera, ground_threshold: f32) -> Self {
        Self::with_strips(camera, Arc::new(Strips::new(camera)), ground_threshold)
    }

    /// As `new`, on `strips` made for `camera`'s image and pitch (`StripCache::get`).
    pub fn with_strips(camera: &DepthCamera, strips: Arc<Strips>, ground_threshold: f32) -> Self {
        let spec = camera.spec;
        let [min_range, max_range] = spec.range;
        let z = spec.mount.z;
        let mut open = [false; RAYS];
        for s in &strips.strips {
            let below = s.slopes.partition_point(|&x| x <= 0.0);
            open[s.bin] = (0..below).any(|k| {
                let slope = s.slopes[k];
                let floor = if slope < 0.0 {
                    z / -slope
                } else {
                    f32::INFINITY
                };
                let depth = floor / s.horizontal[k];
                floor >= RAY_MAX || depth > max_range || depth < min_range
            });
        }
        RasterCamera {
            strips,
            mount: (spec.mount.x, spec.mount.y),
            z,
            range: spec.range,
            ground_threshold,
            open,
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
        for strip in &self.strips.strips {
            let (dx, dy) = strip.dir;
            let mut ray = Ray::new((c * dx - s * dy, s * dx + c * dy), 0.0);
            // Pixels blanked by a nearer cell (the hull of their indices, end excluded) return
            // nothing beyond it.
            let mut blank: Option<(usize, usize)> = None;
            let mut tested = None;
            loop {
                match tracer.cross(&mut ray, RAY_MAX) {
                    Crossing::Free => {}
                    Crossing::Done => break,
                    Crossing::Obstacle { cell, t_in, t_out } => {
                        let owner = raster.owner.get(cell).copied().filter(|&k| k != NO_OWNER);
                        let met = match owner.and_then(|k| obstacles.get(k as usize)) {
                            // A box or cylinder just tested along the pixels' own bearings
                            // answers the same in its next cells.
                            Some(o)
                                if owner == tested
                                    && !matches!(o.shape, ObstacleShape::Pyramid { .. }) =>
                            {
                                Return::Miss
                            }
                            Some(o) => {
                                tested = owner;
                                self.meets_own(strip, o, (ox, oy), (s, c), (t_in, t_out), blank)
                            }
                            None => self.meets(strip, raster.height[cell], (t_in, t_out), blank),
                        };
                        match met {
                            Return::Miss => {}
                            Return::Hit(t) => {
                                nearest[strip.bin] = nearest[strip.bin].min(t);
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
        fill_rays(&nearest, &seen, self.strips.covered, out);
    }
}

impl RasterCamera {
    /// What `strip`'s pixels, less those `blank`ed, make of obstacle `o`, whose cell the strip
    /// crosses `t_in` to `t_out` from the camera at `origin` on a base whose heading has sine
    /// and cosine `(s, c)`: the pixels whose slopes could meet it within `PAD` of that crossing
    /// are each tested along their own bearing against its true footprint (`Obstacle::chord`),
    /// with its height where they enter and leave it (a pyramid's face is straight between).
    fn meets_own(
        &self,
        strip: &Strip,
        o: &Obstacle,
        origin: (f32, f32),
        (s, c): (f32, f32),
        (t_in, t_out): (f32, f32),
        blank: Option<(usize, usize)>,
    ) -> Return {
        let (z, g) = (self.z, self.ground_threshold);
        let (near, far) = ((t_in - PAD).max(1e-3), t_out + PAD);
        let lo = (g - z) / near;
        let hi = if o.height >= z {
            (o.height - z) / near
        } else {
            (o.height - z) / far
        };
        self.first_return(strip, (lo, hi), blank, |k| {
            let (dx, dy) = strip.dirs[k];
            let dir = (c * dx - s * dy, s * dx + c * dy);
            let (enter, leave) = o.chord(origin, dir)?;
            // A box or a cylinder from where the pixel enters it; a pyramid only near this cell,
            // where its face is straight.
            let (a, b) = match o.shape {
                ObstacleShape::Pyramid { .. } => (enter.max(near), leave.min(far)),
                _ => (enter.max(1e-3), leave),
            };
            if a >= b {
                return None;
            }
            let height = |t: f32| {
                let t = t.clamp(enter + 1e-4, (leave - 1e-4).max(enter + 1e-4));
                o.height_at(origin.0 + t * dir.0, origin.1 + t * dir.1)
            };
            let slope = strip.slopes[k];
            let (h_a, h_b) = (height(a), height(b));
            if slope < (g - z) / a || slope > ((h_a - z) / a).max((h_b - z) / b) {
                return None;
            }
            // Where the ray meets the face: at `a` if it is below the top there, else where it
            // comes down onto the (straight) face between `a` and `b`.
            let above = z + slope * a - h_a;
            let descent = (h_b - h_a) / (b - a) - slope;
            Some(if above <= 0.0 || descent <= 0.0 {
                a
            } else {
                (a + above / descent).min(b)
            })
        })
    }

    /// What `strip`'s pixels, less those `blank`ed, make of a cell of height `h` (a raster
    /// without owners) that they enter `t_in` and leave `t_out` from the camera: the module's
    /// inequalities.
    fn meets(
        &self,
        strip: &Strip,
        h: f32,
        (t_in, t_out): (f32, f32),
        blank: Option<(usize, usize)>,
    ) -> Return {
        let (z, g) = (self.z, self.ground_threshold);
        if h < g {
            return Return::Miss;
        }
        let t_in = t_in.max(1e-3);
        let lo = (g - z) / t_in;
        let hi = ((h - z) / t_in).max((h - z) / t_out);
        self.first_return(strip, (lo, hi), blank, |_| Some(t_in))
    }

    /// The first of `strip`'s pixels with slopes in `[lo, hi]`, less those `blank`ed, whose
    /// `hit` distance (`None`: it misses) lies within the camera's range: a `Hit` there, else
    /// the pixels that hit out of range (`Blank`), else a `Miss`.
    fn first_return(
        &self,
        strip: &Strip,
        (lo, hi): (f32, f32),
        blank: Option<(usize, usize)>,
        mut hit: impl FnMut(usize) -> Option<f32>,
    ) -> Return {
        let from = strip.slopes.partition_point(|&x| x < lo);
        let to = strip.slopes.partition_point(|&x| x <= hi);
        let [min_range, max_range] = self.range;
        let mut blanked = None;
        for k in from..to {
            if blank.is_some_and(|(a, b)| (a..b).contains(&k)) {
                continue;
            }
            let Some(t) = hit(k) else {
                continue;
            };
            if (min_range..=max_range).contains(&(t / strip.horizontal[k])) {
                return Return::Hit(t);
            }
            blanked = Some(blanked.map_or((k, k + 1), |(a, _)| (a, k + 1)));
        }
        match blanked {
            Some((from, to)) => Return::Blank { from, to },
            None => Return::Miss,
        }
    }
}
