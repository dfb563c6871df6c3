//! The fast raster rays against the rays derived from the depth camera (§IV-B1), over many
//! random scenes: the tolerance that training relies on when it stands the fast rays in for the
//! camera.

use std::sync::Arc;
use xnav::config::WheelConfig;
use xnav::env::{RaySource, VecEnv};
use xnav::obs::{RAYS, RAY_MAX};
use xnav::terrain::TerrainGrid;

/// A ray is on a silhouette when either ray set jumps by more than this between two
/// neighbouring bearings within two bins of it: there a camera column and a raster cell can
/// fall on different sides of an obstacle's edge, and the two disagree by the depth of the jump.
const JUMP: f32 = 0.3;

/// The stated tolerance, on rays where either source sees an obstacle:
/// - all such rays: median error at most one raster cell (0.05 m), 90 % within 0.1 m;
/// - rays on a surface (not near a jump): 99 % within 0.15 m, mean within 0.03 m, and at least
///   70 % of all rays are such (jumps also mark steep oblique faces, not only near_jumps).
///
/// The rest are silhouettes, and the few near obstacles below the camera's vertical view at the
/// edges of its field, which the raster rays see and the camera does not.
#[test]
fn fast_rays_match_camera_rays_over_random_scenes() {
    let mut cfg = WheelConfig::shipped();
    cfg.env.num_envs = 96;
    cfg.terrain.cols = 16;
    cfg.terrain.initial_level_max = cfg.terrain.rows - 1;
    let terrain = Arc::new(TerrainGrid::generate(
        &cfg.terrain,
        cfg.sensors.ground_threshold,
    ));
    let mut fast = VecEnv::with_terrain(&cfg, terrain.clone(), RaySource::Fast);
    let mut camera = VecEnv::with_terrain(&cfg, terrain, RaySource::RenderedCamera);
    let layout = fast.layout().clone();
    let (mut all, mut surface) = (Vec::new(), Vec::new());
    let mut actions = vec![0.0f32; 2 * cfg.env.num_envs];
    for step in 0..40 {
        xnav::bench::goal_seeking_actions(&layout, fast.obs(), &mut actions);
        if step % 4 == 0 {
            for (a, b) in fast
                .obs()
                .chunks(layout.len)
                .zip(camera.obs().chunks(layout.len))
            {
                let (f, c) = (&a[layout.rays.clone()], &b[layout.rays.clone()]);
                let jumps =
                    |j: usize| (f[j] - f[j + 1]).abs() > JUMP || (c[j] - c[j + 1]).abs() > JUMP;
                for k in 0..RAYS {
                    if f[k].min(c[k]) >= RAY_MAX {
                        continue;
                    }
                    let e = (f[k] - c[k]).abs();
                    all.push(e);
                    if !(k.saturating_sub(2)..(k + 2).min(RAYS - 1)).any(jumps) {
                        surface.push(e);
                    }
                }
            }
        }
        fast.step(&actions);
        camera.step(&actions);
    }
    let quantile = |v: &mut Vec<f32>, p: f32| {
        v.sort_by(f32::total_cmp);
        v[((v.len() - 1) as f32 * p) as usize]
    };
    let mean = surface.iter().sum::<f32>() / surface.len() as f32;
    let near_jumps = 1.0 - surface.len() as f32 / all.len() as f32;
    let (median, p90) = (quantile(&mut all, 0.5), quantile(&mut all, 0.9));
    let p99 = quantile(&mut surface, 0.99);
    let worst = quantile(&mut surface, 1.0);
    eprintln!(
        "{} rays seeing an obstacle: median |error| {median:.4} m, p90 {p90:.4} m; {:.1} % near jumps; \
         surface rays: mean {mean:.4} m, p99 {p99:.4} m, max {worst:.3} m",
        all.len(),
        100.0 * near_jumps
    );
    assert!(median <= 0.05, "median {median}");
    assert!(p90 <= 0.10, "p90 {p90}");
    assert!(p99 <= 0.15, "surface p99 {p99}");
    assert!(mean <= 0.03, "surface mean {mean}");
    assert!(near_jumps <= 0.30, "near jumps {near_jumps}");
}
