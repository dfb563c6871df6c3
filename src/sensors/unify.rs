//! Depth image to unified rays (paper §IV-B1): every depth pixel is projected onto the
//! horizontal plane; pixels on the floor are dropped; each of the 128 bearings keeps the nearest
//! horizontal distance of the obstacle pixels that fall in its bin; bins no pixel falls in are
//! interpolated from their neighbours; everything is clamped to 0.2–8 m. The projection is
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
        let n = camera.width * camera.height;
        let (mut bin, mut horizontal, mut vertical) =
            (Vec::with_capacity(n), Vec::with_capacity(n), Vec::with_capacity(n));
        let (mut lo, mut hi) = (RAYS, 0);
        let (sp, cp) = camera.mount.pitch.sin_cos();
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
            camera_z: camera.mount.z,
            ground_threshold,
            covered: (lo, hi),
        }
    }

    /// Converts one depth image (z-depth, 0 = no return) into the 128 unified rays.
    pub fn convert(&self, depth: &[f32], out: &mut [f32]) {
        let mut nearest = [RAY_MAX; RAYS];
        let mut seen = [false; RAYS];
        for (k, &z) in depth.iter().enumerate() {
            let b = self.bin[k];
            if b == OUTSIDE {
                continue;
            }
            let b = b as usize;
            seen[b] = true;
            if z > 0.0 && self.camera_z + z * self.vertical[k] >= self.ground_threshold {
                nearest[b] = nearest[b].min(z * self.horizontal[k]);
            }
        }
        let (lo, hi) = self.covered;
        for i in 0..RAYS {
            out[i] = if seen[i] {
                nearest[i]
            } else if i < lo || i > hi {
                RAY_MAX
            } else {
                let left = (lo..i).rev().find(|&j| seen[j]).unwrap_or(lo);
                let right = (i + 1..=hi).find(|&j| seen[j]).unwrap_or(hi);
                if right == left {
                    nearest[left]
                } else {
                    let t = (i - left) as f32 / (right - left) as f32;
                    nearest[left] + t * (nearest[right] - nearest[left])
                }
            }
            .clamp(RAY_MIN, RAY_MAX);
        }
    }
}
