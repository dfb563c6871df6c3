//! The sensors on hand-made scenes with known answers.

use xnav::config::{SubstepMode, WheelConfig};
use xnav::embodiment::{WheeledBody, WheeledShape};
use xnav::obs::{ray_bearing, RAYS, RAY_MAX};
use xnav::physics::WheeledSim;
use xnav::sensors::{fast_rays, CameraMount, CameraSpec, DepthCamera, DepthToRays, HeightScan};
use xnav::terrain::{Obstacle, ObstacleShape, Raster};

const CELL: f32 = 0.05;

/// A box wall whose near face is `distance` ahead of (4, 5) along +x.
fn wall(distance: f32) -> Obstacle {
    Obstacle {
        shape: ObstacleShape::Box { hx: 0.2, hy: 4.0 },
        x: 4.0 + distance + 0.2,
        y: 5.0,
        yaw: 0.0,
        height: 0.6,
    }
}

/// Rays of a camera at (4, 5) facing +x, rendered in rapier and converted by §IV-B1.
fn camera_rays(obstacles: &[Obstacle], camera: &DepthCamera) -> [f32; RAYS] {
    let body = WheeledBody::new(WheeledShape::Box, 5.0, 0.3, 0.3, 0.2, 1.0, 2.0, 1.0, 2.0);
    let mut sim = WheeledSim::new(&body, SubstepMode::Solver, 0.02, 4);
    sim.set_obstacles(obstacles);
    // The base sits behind the camera so that the camera is at (4, 5).
    sim.place(4.0 - camera.spec.mount.x, 5.0, 0.0);
    let mut depth = vec![0.0; camera.spec.width * camera.spec.height];
    camera.render(sim.world(), sim.base_handle(), sim.pose(), &mut depth);
    let mut rays = [0.0; RAYS];
    DepthToRays::new(camera, 0.05).convert(&depth, &mut rays);
    rays
}

/// A camera of `width × height` pixels and `hfov_deg` field of view, seeing 0–10 m.
fn camera(width: usize, height: usize, hfov_deg: f32, mount: CameraMount) -> DepthCamera {
    DepthCamera::new(CameraSpec {
        width,
        height,
        hfov: hfov_deg.to_radians(),
        range: [0.0, 10.0],
        mount,
    })
}

fn mount() -> CameraMount {
    CameraMount {
        x: 0.12,
        y: 0.0,
        z: 0.25,
        pitch: 10f32.to_radians(),
    }
}

#[test]
fn rays_toward_a_known_box_read_its_distance_within_one_cell() {
    for distance in [0.7, 1.93, 3.0, 5.55] {
        let o = [wall(distance)];
        let raster = Raster::build(&o, 10.0, CELL, 0.05);
        let mut fast = [0.0; RAYS];
        fast_rays(&raster, (4.0, 5.0, 0.0), &mut fast);
        let camera = camera(128, 72, 90.0, mount());
        let cam = camera_rays(&o, &camera);
        for i in 0..RAYS {
            // The wall spans y in [1, 9]: rays that pass its end are not checked.
            if (distance * ray_bearing(i).tan()).abs() > 4.0 - CELL {
                continue;
            }
            let expected = (distance / ray_bearing(i).cos()).min(RAY_MAX);
            assert!(
                (fast[i] - expected).abs() <= CELL,
                "fast ray {i} at {distance} m: {}",
                fast[i]
            );
            assert!(
                (cam[i] - expected).abs() <= CELL,
                "camera ray {i} at {distance} m: {}",
                cam[i]
            );
        }
    }
}

#[test]
fn a_narrow_camera_fills_only_its_own_bearings() {
    // 60° field of view and 64 × 48 pixels: fewer columns than rays, so bins are interpolated;
    // bearings the camera cannot see read the far clamp. Tilted down by 10°, its pixels reach
    // bearings of ±32.4° at the bottom corners and ±28.6° at the top ones.
    let camera = camera(64, 48, 60.0, mount());
    let cam = camera_rays(&[wall(2.0)], &camera);
    for (i, d) in cam.iter().enumerate() {
        let b = ray_bearing(i);
        if b.abs() > 33f32.to_radians() {
            assert_eq!(*d, RAY_MAX, "ray {i} outside the camera");
        } else if b.abs() < 28f32.to_radians() {
            let expected = 2.0 / b.cos();
            assert!((d - expected).abs() <= CELL, "ray {i}: {d} vs {expected}");
        }
    }
}

#[test]
fn the_floor_is_not_an_obstacle() {
    let camera = camera(
        128,
        72,
        90.0,
        CameraMount {
            pitch: 40f32.to_radians(),
            ..mount()
        },
    );
    assert!(camera_rays(&[], &camera).iter().all(|&d| d == RAY_MAX));
}

#[test]
fn the_height_scan_sees_an_obstacle() {
    let cfg = WheelConfig::shipped();
    let scan = HeightScan::new(&cfg.sensors.height_scan);
    // A 0.8 m box whose footprint covers x in [4.1, 4.9], y in [4.6, 5.4].
    let block = Obstacle {
        shape: ObstacleShape::Box { hx: 0.4, hy: 0.4 },
        x: 4.5,
        y: 5.0,
        yaw: 0.0,
        height: 0.4,
    };
    let raster = Raster::build(&[block], 10.0, CELL, 0.05);
    let mut heights = vec![0.0; scan.len()];
    scan.measure(&raster, (4.0, 5.0, 0.0), &mut heights);
    let mut seen = 0;
    for (h, &(px, py)) in heights.iter().zip(scan.points()) {
        let (x, y) = (4.0 + px, 5.0 + py);
        let inside = (x - 4.5).abs() < 0.4 - CELL && (y - 5.0).abs() < 0.4 - CELL;
        let outside = (x - 4.5).abs() > 0.4 + CELL || (y - 5.0).abs() > 0.4 + CELL;
        if inside {
            assert_eq!(*h, 0.4, "point ({px}, {py}) is on the box");
            seen += 1;
        } else if outside {
            assert_eq!(*h, 0.0, "point ({px}, {py}) is on the floor");
        }
    }
    assert!(seen >= 4, "{seen} points on the box");
    // Turned around, the box is behind the robot: the same points mirror.
    scan.measure(&raster, (5.0, 5.0, std::f32::consts::PI), &mut heights);
    assert!(heights.contains(&0.4));
}

/// The camera computed on the raster (`RasterCamera`) against the camera rendered in rapier and
/// converted by §IV-B1, on held-out layouts of every level, with random fields of view,
/// resolutions, mounts, pitches and ranges: at least 99 % of the unified rays agree within two
/// raster cells.
#[test]
fn the_raster_camera_agrees_with_the_rendered_one_on_random_scenes_and_cameras() {
    use rand::{Rng, SeedableRng};
    use xnav::sensors::RasterCamera;
    use xnav::terrain::TerrainGrid;
    let cfg = WheelConfig::shipped();
    let grid = TerrainGrid::held_out(&cfg.terrain, 12, 7, 0.05);
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
    let body = WheeledBody::new(WheeledShape::Box, 5.0, 0.3, 0.3, 0.2, 1.0, 2.0, 1.0, 2.0);
    let mut sim = WheeledSim::new(&body, SubstepMode::Solver, 0.02, 4);
    let (mut agree, mut total) = (0usize, 0usize);
    for field in &grid.subfields {
        sim.set_obstacles(&field.obstacles);
        for _ in 0..12 {
            let width = rng.random_range(48..=160);
            let spec = CameraSpec {
                width,
                height: width * rng.random_range(5..=9) / 16,
                hfov: rng.random_range(55.0f32..=90.0).to_radians(),
                range: [
                    if rng.random_bool(0.5) {
                        0.0
                    } else {
                        rng.random_range(0.1..0.6)
                    },
                    rng.random_range(4.0..=10.0),
                ],
                mount: CameraMount {
                    x: rng.random_range(0.05..0.3),
                    y: 0.0,
                    z: rng.random_range(0.1..0.6),
                    pitch: rng.random_range(-5.0f32..25.0).to_radians(),
                },
            };
            let camera = DepthCamera::new(spec);
            let (x, y) = field.sample_start(0.2, &mut rng);
            let yaw = rng.random_range(-std::f32::consts::PI..std::f32::consts::PI);
            sim.place(x, y, yaw);
            let mut depth = vec![0.0; spec.width * spec.height];
            camera.render(sim.world(), sim.base_handle(), sim.pose(), &mut depth);
            let (mut rendered, mut computed) = ([0.0; RAYS], [0.0; RAYS]);
            DepthToRays::new(&camera, 0.05).convert(&depth, &mut rendered);
            RasterCamera::new(&camera, 0.05).rays(
                &field.raster,
                &field.obstacles,
                sim.pose(),
                &mut computed,
            );
            agree += (0..RAYS)
                .filter(|&i| (rendered[i] - computed[i]).abs() <= 2.0 * CELL)
                .count();
            total += RAYS;
        }
    }
    let share = agree as f64 / total as f64;
    assert!(share >= 0.99, "{agree} of {total} rays agree ({share:.4})");
}

/// Cameras with the same image and pitch share one pixel table whatever their mounts and
/// ranges, and see through it exactly what a table of their own shows; another pitch gets
/// its own table.
#[test]
fn raster_cameras_of_one_image_share_their_tables_and_see_the_same() {
    use std::sync::Arc;
    use xnav::sensors::{RasterCamera, StripCache};
    use xnav::terrain::TerrainGrid;
    let cfg = WheelConfig::shipped();
    let grid = TerrainGrid::held_out(&cfg.terrain, 5, 11, 0.05);
    let field = &grid.subfields[grid.subfields.len() - 1];
    let spec = |x: f32, z: f32, pitch_deg: f32, min_range: f32| CameraSpec {
        width: 96,
        height: 54,
        hfov: 80f32.to_radians(),
        range: [min_range, 8.0],
        mount: CameraMount {
            x,
            y: 0.0,
            z,
            pitch: pitch_deg.to_radians(),
        },
    };
    let cache = StripCache::default();
    let low = DepthCamera::new(spec(0.1, 0.15, 12.0, 0.0));
    let high = DepthCamera::new(spec(0.25, 0.5, 12.0, 0.4));
    let pitched = DepthCamera::new(spec(0.1, 0.15, 20.0, 0.0));
    assert!(Arc::ptr_eq(&cache.get(&low), &cache.get(&high)));
    assert!(!Arc::ptr_eq(&cache.get(&low), &cache.get(&pitched)));
    let (x, y) = (0.5 * field.size(), 0.5 * field.size());
    for camera in [&low, &high, &pitched] {
        for k in 0..8 {
            let pose = (x, y, k as f32 * std::f32::consts::FRAC_PI_4);
            let (mut own, mut shared) = ([0.0; RAYS], [0.0; RAYS]);
            RasterCamera::new(camera, 0.05).rays(&field.raster, &field.obstacles, pose, &mut own);
            RasterCamera::with_strips(camera, cache.get(camera), 0.05).rays(
                &field.raster,
                &field.obstacles,
                pose,
                &mut shared,
            );
            assert_eq!(own, shared);
        }
    }
}
