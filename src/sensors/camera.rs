//! A pinhole depth camera rendered by casting one ray per pixel into the rapier scene.
//!
//! Depth is the z-depth along the optical axis, as depth cameras report it; a pixel with no
//! return within `[min_range, max_range]` reads 0 (the ROS convention for "no data").

use crate::config::CameraConfig;
use rapier3d::prelude::*;

/// Where the camera sits on the body, in the base frame (origin on the floor under the base).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CameraMount {
    pub x: f32,
    pub y: f32,
    pub z: f32,
    /// Downward tilt, rad.
    pub pitch: f32,
}

impl CameraMount {
    /// The configured mount: `mount_back` behind the front face and `mount_up` above the top
    /// of a body of `length` and `height`, on its centre line.
    pub fn from_config(cfg: &CameraConfig, length: f32, height: f32) -> Self {
        CameraMount {
            x: 0.5 * length - cfg.mount_back,
            y: 0.0,
            z: height + cfg.mount_up,
            pitch: cfg.pitch_deg.to_radians(),
        }
    }
}

/// A camera's intrinsics and mount, without its per-pixel tables (cheap to keep per env).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CameraSpec {
    pub width: usize,
    pub height: usize,
    /// Horizontal field of view, rad.
    pub hfov: f32,
    /// Returns nearer than `range[0]` or farther than `range[1]` are dropped, m.
    pub range: [f32; 2],
    pub mount: CameraMount,
}

impl CameraSpec {
    /// The configured simulated camera on a random body of `length` and `height`.
    pub fn from_config(cfg: &CameraConfig, length: f32, height: f32) -> Self {
        CameraSpec {
            width: cfg.width,
            height: cfg.height,
            hfov: cfg.hfov_deg.to_radians(),
            range: [cfg.min_range, cfg.max_range],
            mount: CameraMount::from_config(cfg, length, height),
        }
    }
}

/// A camera with its per-pixel ray directions.
#[derive(Clone, Debug)]
pub struct DepthCamera {
    pub spec: CameraSpec,
    /// Unit ray direction of each pixel in the base frame, row-major.
    dirs: Vec<Vector>,
    /// Cosine between each pixel's ray and the optical axis (ray length × cos = z-depth).
    cos_axis: Vec<f32>,
}

impl DepthCamera {
    /// A camera with square pixels and the principal point at the image centre.
    pub fn new(spec: CameraSpec) -> Self {
        let CameraSpec {
            width,
            height,
            hfov,
            mount,
            ..
        } = spec;
        let f = 0.5 * width as f32 / (0.5 * hfov).tan();
        let (cx, cy) = (0.5 * width as f32, 0.5 * height as f32);
        let (sp, cp) = mount.pitch.sin_cos();
        let mut dirs = Vec::with_capacity(width * height);
        let mut cos_axis = Vec::with_capacity(width * height);
        for v in 0..height {
            for u in 0..width {
                // Optical frame (x right, y down, z forward) to the camera's body frame
                // (x forward, y left, z up), then tilted down by the pitch about y.
                let (ox, oy) = ((u as f32 + 0.5 - cx) / f, (v as f32 + 0.5 - cy) / f);
                let d = Vector::new(1.0, -ox, -oy).normalize();
                cos_axis.push(d.x);
                dirs.push(Vector::new(cp * d.x + sp * d.z, d.y, -sp * d.x + cp * d.z));
            }
        }
        DepthCamera {
            spec,
            dirs,
            cos_axis,
        }
    }

    /// Unit direction of pixel `k` (row-major) in the base frame.
    pub fn pixel_dir(&self, k: usize) -> Vector {
        self.dirs[k]
    }

    /// Renders the depth image of the scene seen from a base at `(x, y)` facing `yaw`, ignoring
    /// the robot's own body `exclude`. `depth` holds `width × height` values.
    pub fn render(
        &self,
        world: &PhysicsWorld,
        exclude: RigidBodyHandle,
        (x, y, yaw): (f32, f32, f32),
        depth: &mut [f32],
    ) {
        let rot = Rotation::from_rotation_z(yaw);
        let m = &self.spec.mount;
        let [min_range, max_range] = self.spec.range;
        let origin = Vector::new(x, y, 0.0) + rot * Vector::new(m.x, m.y, m.z);
        let qp =
            world.query_pipeline_with_filter(QueryFilter::default().exclude_rigid_body(exclude));
        for ((out, dir), cos) in depth.iter_mut().zip(&self.dirs).zip(&self.cos_axis) {
            let ray = Ray::new(origin, rot * *dir);
            let max_toi = max_range / cos;
            *out = match qp.cast_ray(&ray, max_toi, true) {
                Some((_, toi)) if toi * cos >= min_range => toi * cos,
                _ => 0.0,
            };
        }
    }
}
