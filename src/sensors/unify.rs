//! Depth image to unified rays (paper §IV-B1): every depth pixel is projected onto the
//! horizontal plane; pixels on the floor are dropped; each of the 128 bearings keeps the nearest
//! horizontal distance of the obstacle pixels that fall in its bin; bins without an observation
//! are interpolated linearly between the nearest observed bins (or take the one observed bin
//! on their side at the edges of the camera's view); bearings the camera cannot see read the
//! far clamp; everything is clamped to 0.2–8 m. The projection is
//! precomputed per pixel, so any camera (field of view, resolution, mount, pitch) converts.

use super::camera::DepthCamera;
use crate::obs::{ray_bin, RAYS, RAY_MAX, RAY_MIN};

const OUTSIDE: u8 = u8::MAX;

/// The per-pixel projection of one camera.
#[derive(Clone, Debug)]
pub struct DepthToRays {
    /// Unified-ray bin of each pixel's bearing, or `OUTSIDE` the 90° field of view.
    bin: Vec<u8>,
    /// Horizontal distance and height change per metre of z-depth.
    horizontal: Vec<f32>,
    vertical: Vec<f32>,
    camera_z: f32,
    ground_threshold: f32,
    /// The first and last bins the camera's pixels reach.
    covered: (usize, usize),
}

impl DepthToRays {
    /// Points lower than `ground_threshold` above the floor count as floor.
    pub fn new(camera: &DepthCamera, ground_threshold: f32) -> Self {
        let n = camera.spec.width * camera.spec.height;
        let (mut bin, mut horizontal, mut vertical) = (
            Vec::with_capacity(n),
            Vec::with_capacity(n),
            Vec::with_capacity(n),
        );
        let (mut lo, mut hi) = (RAYS, 0);
        let (sp, cp) = camera.spec.mount.pitch.sin_cos();
        for k in 0..n {
            let d = camera.pixel_dir(k);
            // Cosine to the optical axis, which is (cos p, 0, −sin p) in the base frame.
            let cos = d.x * cp - d.z * sp;
            let b = ray_bin(d.y.atan2(d.x));
            if let Some(b) = b {
                lo = lo.min(b);
                hi = hi.max(b);
            }
            bin.push(b.map_or(OUTSIDE, |b| b as u8));
            horizontal.push(d.x.hypot(d.y) / cos);
            vertical.push(d.z / cos);
        }
        DepthToRays {
            bin,
            horizontal,
            vertical,
            camera_z: camera.spec.mount.z,
            ground_threshold,
            covered: (lo, hi),
        }
    }

    /// Converts one depth image (z-depth, 0 = no return) into the 128 unified rays.
    ///
    /// A bin is observed when an obstacle pixel falls in it, or when its pixels show free floor
    /// out to the far clamp (a floor hit that far, or no return from a pixel looking at or below
    /// the horizon). A bin whose pixels only saw the floor nearby, or only the sky, says nothing
    /// about the bearing beyond and is interpolated like a bin no pixel falls in.
    pub fn convert(&self, depth: &[f32], out: &mut [f32]) {
        let mut nearest = [RAY_MAX; RAYS];
        let mut free_to = [0.0f32; RAYS];
        for (k, &z) in depth.iter().enumerate() {
            let b = self.bin[k];
            if b == OUTSIDE {
                continue;
            }
            let b = b as usize;
            if z > 0.0 {
                let r = z * self.horizontal[k];
                if self.camera_z + z * self.vertical[k] >= self.ground_threshold {
                    nearest[b] = nearest[b].min(r);
                } else {
                    free_to[b] = free_to[b].max(r);
                }
            } else if self.vertical[k] <= 0.0 {
                free_to[b] = f32::INFINITY;
            }
        }
        let seen: [bool; RAYS] =
            std::array::from_fn(|b| nearest[b] < RAY_MAX || free_to[b] >= RAY_MAX);
        fill_rays(&nearest, &seen, self.covered, out);
    }
}

/// The unified rays from each bin's nearest obstacle and whether the bin was observed: an
/// unobserved bin between the `covered` bins `(lo, hi)` is interpolated linearly between the
/// nearest observed bins (or takes the one observed bin on its side), a bin outside them
/// reads the far clamp; all are clamped to 0.2–8 m.
pub(super) fn fill_rays(
    nearest: &[f32; RAYS],
    seen: &[bool; RAYS],
    (lo, hi): (usize, usize),
    out: &mut [f32],
) {
    for i in 0..RAYS {
        out[i] = if seen[i] {
            nearest[i]
        } else if i < lo || i > hi {
            RAY_MAX
        } else {
            let left = (lo..i).rev().find(|&j| seen[j]);
            let right = (i + 1..=hi).find(|&j| seen[j]);
            match (left, right) {
                (Some(l), Some(r)) => {
                    let t = (i - l) as f32 / (r - l) as f32;
                    nearest[l] + t * (nearest[r] - nearest[l])
                }
                (Some(j), None) | (None, Some(j)) => nearest[j],
                (None, None) => RAY_MAX,
            }
        }
        .clamp(RAY_MIN, RAY_MAX);
    }
}
