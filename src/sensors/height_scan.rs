//! The privileged height scan: terrain heights on a grid around the robot, in its base frame
//! (legged_gym's `measured_points`), read from the height raster.

use crate::config::HeightScanConfig;
use crate::terrain::Raster;

/// The scan grid's points in the base frame, x fastest, centred on the base.
#[derive(Clone, Debug)]
pub struct HeightScan {
    points: Vec<(f32, f32)>,
}

impl HeightScan {
    pub fn new(cfg: &HeightScanConfig) -> Self {
        let (nx, ny) = cfg.grid();
        let axis = |n: usize, i: usize| (i as f32 - 0.5 * (n - 1) as f32) * cfg.spacing;
        let points = (0..ny)
            .flat_map(|j| (0..nx).map(move |i| (axis(nx, i), axis(ny, j))))
            .collect();
        HeightScan { points }
    }

    /// Number of scan points.
    pub fn len(&self) -> usize {
        self.points.len()
    }

    pub fn is_empty(&self) -> bool {
        self.points.is_empty()
    }

    /// The points in the base frame.
    pub fn points(&self) -> &[(f32, f32)] {
        &self.points
    }

    /// Heights over the floor under each point for a base at `(x, y)` facing `yaw`.
    pub fn measure(&self, raster: &Raster, (x, y, yaw): (f32, f32, f32), out: &mut [f32]) {
        let (s, c) = yaw.sin_cos();
        for (o, &(px, py)) in out.iter_mut().zip(&self.points) {
            *o = raster.height_at(x + c * px - s * py, y + s * px + c * py);
        }
    }
}
