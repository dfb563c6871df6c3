//! Camera diversity for the fast rays: a camera of horizontal field of view `hfov` sees only
//! the unified bearings inside it, and the depth-to-ray conversion (§IV-B1, `DepthToRays`)
//! writes the far clamp for the bearings it cannot see; this does the same to fast rays.

use crate::obs::{ray_bearing, RAY_MAX};

/// Sets the rays outside a centred field of view of `hfov` rad to the far clamp.
pub fn limit_fov(rays: &mut [f32], hfov: f32) {
    for (i, r) in rays.iter_mut().enumerate() {
        if ray_bearing(i).abs() > 0.5 * hfov {
            *r = RAY_MAX;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::obs::RAYS;

    #[test]
    fn a_narrow_camera_sees_only_the_middle_bearings() {
        let mut rays = [1.0; RAYS];
        limit_fov(&mut rays, 45f32.to_radians());
        let seen = rays.iter().filter(|&&r| r == 1.0).count();
        assert_eq!(seen, RAYS / 2);
        assert_eq!(rays[0], RAY_MAX);
        assert_eq!(rays[RAYS / 2], 1.0);
        let mut all = [1.0; RAYS];
        limit_fov(&mut all, 90f32.to_radians());
        assert!(all.iter().all(|&r| r == 1.0));
    }
}
