//! Sensors: proprioception, the privileged height scan, a pinhole depth camera that raycasts
//! the rapier scene, the depth-to-unified-rays conversion (§IV-B1), the same camera's unified
//! rays computed on the rasters, and the fast rays that training reads from the rasters.

mod camera;
mod fast_rays;
mod height_scan;
mod proprio;
mod raster_camera;
mod unify;

pub use camera::{CameraMount, CameraSpec, DepthCamera};
pub use fast_rays::fast_rays;
pub use height_scan::HeightScan;
pub use proprio::{jitter, quadruped_proprio, wheeled_proprio, QuadNoise};
pub use raster_camera::{RasterCamera, StripCache};
pub use unify::DepthToRays;
