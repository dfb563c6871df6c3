//! Quadrupeds in the simulator: standing under PD, collapse without it, joint limits, stairs,
//! calf colliders, knee directions, the heightfield against its raster, blow-ups and determinism.

use rand::SeedableRng;
use rapier3d::prelude::*;
use rayon::prelude::*;
use std::sync::Arc;
use xnav::config::{Articulation, QuadEnvConfig, QuadrupedConfig, TerrainKind};
use xnav::embodiment::{
    named_quadruped, quadruped_from_urdf, sample_quadruped, LegLayout, QuadrupedBody, JOINTS,
};
use xnav::env::{Bodies, QuadrupedEnv};
use xnav::physics::{ground_colliders, Dynamics, QuadrupedSim};
use xnav::terrain::{HardField, HardGrid};

fn flat(cfg: &QuadrupedConfig) -> Vec<Collider> {
    let field = HardField::generate(&cfg.terrain, &cfg.hard_terrain, TerrainKind::Flat, 0, 1);
    ground_colliders(&field)
}

/// A world of the shipped physics with `body` dropped from 1 cm over its standing height at
/// (5, 5) on `ground`, with gains × `gain`.
fn drop(body: &QuadrupedBody, ground: &[Collider], gain: f32, z0: f32) -> QuadrupedSim {
    drop_into(&QuadrupedConfig::shipped().env, body, ground, gain, z0)
}

/// `drop` in a world of the physics of `env`.
fn drop_into(
    env: &QuadEnvConfig,
    body: &QuadrupedBody,
    ground: &[Collider],
    gain: f32,
    z0: f32,
) -> QuadrupedSim {
    let pose = Pose::from_translation(Vector::new(5.0, 5.0, z0 + body.standing_height() + 0.01));
    let dynamics = Dynamics {
        gain_factor: gain,
        ..Dynamics::default()
    };
    QuadrupedSim::new(
        Arc::new(body.clone()),
        ground,
        env,
        dynamics,
        pose,
        &body.default_pose,
    )
}

/// Holds the default pose under PD for 5 s on flat ground: the base must stay upright (tilt
/// under 25°), its height must vary by at most 5 % of the nominal standing height (2 cm at
/// least) over the last 4 s and stay above 80 % of it.
fn stands(body: &QuadrupedBody, ground: &[Collider]) -> Result<(), String> {
    let mut sim = drop(body, ground, 1.0, 0.0);
    let h = body.standing_height();
    let (mut lo, mut hi) = (f32::INFINITY, f32::NEG_INFINITY);
    for k in 0..250 {
        sim.step(&body.default_pose);
        let p = sim.base_pose();
        let up = (p.rotation * Vector::Z).z;
        if up < 25f32.to_radians().cos() {
            return Err(format!("tipped at step {k} (up·z {up:.3})"));
        }
        if k >= 50 {
            lo = lo.min(p.translation.z);
            hi = hi.max(p.translation.z);
        }
    }
    if hi - lo > (0.05 * h).max(0.02) {
        return Err(format!("base height varied {lo:.3} … {hi:.3} m"));
    }
    if lo < 0.8 * h {
        return Err(format!("sagged to {lo:.3} m of a nominal {h:.3} m"));
    }
    Ok(())
}

#[test]
fn go2_stands_under_kp_20_kd_half_and_the_other_named_robots_stand() {
    let cfg = QuadrupedConfig::shipped();
    let ground = flat(&cfg);
    let go2 = named_quadruped("go2").unwrap().body;
    assert_eq!((go2.kp, go2.kd), (20.0, 0.5));
    for name in ["go2", "a1", "anymal_b"] {
        let body = named_quadruped(name).unwrap().body;
        stands(&body, &ground).unwrap_or_else(|e| panic!("{name}: {e}"));
    }
}

/// The impulse-jointed robot is the multibody's: set to a pose, its joints and feet read it
/// back, and standing under PD at two solver iterations its base settles within a centimetre
/// of the multibody's.
#[test]
fn impulse_joints_hold_the_same_robot_as_the_multibody() {
    let cfg = QuadrupedConfig::shipped();
    assert_eq!(cfg.env.articulation, Articulation::Multibody);
    let ground = flat(&cfg);
    let impulse = QuadEnvConfig {
        articulation: Articulation::Impulse,
        solver_iterations: 2,
        ..cfg.env.clone()
    };
    for name in ["go2", "anymal_b"] {
        let body = named_quadruped(name).unwrap().body;
        let mut bent = body.default_pose;
        bent[1] += 0.3;
        bent[5] -= 0.4;
        bent[9] += 0.2;
        let mut sim = drop_into(&impulse, &body, &ground, 1.0, 3.0);
        sim.set_pose(sim.base_pose(), &bent);
        let q = sim.joint_state().q;
        for (j, (a, b)) in q.iter().zip(&bent).enumerate() {
            assert!((a - b).abs() < 1e-4, "{name} joint {j}: read {a}, set {b}");
        }
        let base = sim.base_pose();
        for (leg, f) in body.feet(&bent).iter().enumerate() {
            let d = (sim.foot_position(leg) - base * *f).length();
            assert!(d < 1e-4, "{name} foot {leg} is {d} m from its kinematics");
        }
        let settle = |env: &QuadEnvConfig| {
            let mut sim = drop_into(env, &body, &ground, 1.0, 0.0);
            for _ in 0..150 {
                sim.step(&body.default_pose);
            }
            sim.base_pose().translation.z
        };
        let (rigid, jointed) = (settle(&cfg.env), settle(&impulse));
        assert!(
            (rigid - jointed).abs() < 0.01,
            "{name}: the multibody stands at {rigid:.3} m, the impulse joints at {jointed:.3} m"
        );
    }
}

#[test]
fn without_gains_go2_collapses() {
    let cfg = QuadrupedConfig::shipped();
    let go2 = named_quadruped("go2").unwrap().body;
    let mut sim = drop(&go2, &flat(&cfg), 0.0, 0.0);
    for _ in 0..150 {
        sim.step(&go2.default_pose);
    }
    let z = sim.base_pose().translation.z;
    assert!(
        z < 0.5 * go2.standing_height(),
        "base at {z:.3} m with zero gains"
    );
}

#[test]
fn a_thousand_sampled_bodies_of_each_class_and_layout_stand() {
    let cfg = QuadrupedConfig::shipped();
    let ground = flat(&cfg);
    for (class, ranges) in [("small", &cfg.small), ("large", &cfg.large)] {
        for layout in [LegLayout::Fe, LegLayout::Febk] {
            let failures: Vec<String> = (0..1000u64)
                .into_par_iter()
                .filter_map(|seed| {
                    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
                    let body = sample_quadruped(ranges, layout, &mut rng).unwrap();
                    let m = body.mass();
                    let in_class = (ranges.total_mass[0]..=ranges.total_mass[1]).contains(&m);
                    let check = if in_class {
                        stands(&body, &ground)
                    } else {
                        Err(format!("mass {m:.1} kg outside the class"))
                    };
                    check.err().map(|e| format!("seed {seed}: {e}"))
                })
                .collect();
            assert!(
                failures.is_empty(),
                "{class} {layout:?}: {} of 1000 fail, e.g. {}",
                failures.len(),
                failures[0]
            );
        }
    }
}

#[test]
fn joint_limits_hold_against_targets_beyond_them() {
    let cfg = QuadrupedConfig::shipped();
    let go2 = named_quadruped("go2").unwrap().body;
    // Hung high so that only the motors and the limits act.
    let mut sim = drop(&go2, &flat(&cfg), 1.0, 3.0);
    let mut target = go2.default_pose;
    for leg in 0..4 {
        target[3 * leg] = 2.0; // hip limit ±1.047
        target[3 * leg + 2] = -3.5; // knee limit −2.72
    }
    for _ in 0..15 {
        sim.step(&target);
    }
    let q = sim.joint_state().q;
    for (j, (&q, [lo, hi])) in q.iter().zip(go2.limits).enumerate() {
        assert!(
            q >= lo - 0.03 && q <= hi + 0.03,
            "joint {j} at {q:.3} outside [{lo:.3}, {hi:.3}]"
        );
    }
    assert!(
        (q[0] - go2.limits[0][1]).abs() < 0.05,
        "hip pressed to its limit: {}",
        q[0]
    );
    assert!(
        (q[2] - go2.limits[2][0]).abs() < 0.05,
        "knee pressed to its limit: {}",
        q[2]
    );
}

#[test]
fn a_body_dropped_on_stairs_rests_on_the_treads() {
    let cfg = QuadrupedConfig::shipped();
    let level = 4;
    let field = HardField::generate(
        &cfg.terrain,
        &cfg.hard_terrain,
        TerrainKind::StairsDown,
        level,
        3,
    );
    let ground = ground_colliders(&field);
    let a1 = named_quadruped("a1").unwrap().body;
    // Over the stairs 1.8 m from the centre, facing along them, from 10 cm over the top tread
    // under it.
    let (x, y) = (5.0 + 1.8, 5.0);
    let top = field
        .raster
        .height_at(x, y)
        .max(field.raster.height_at(x + 0.25, y));
    let pose = Pose::from_translation(Vector::new(x, y, top + a1.standing_height() + 0.1));
    let mut sim = QuadrupedSim::new(
        Arc::new(a1.clone()),
        &ground,
        &cfg.env,
        Dynamics::default(),
        pose,
        &a1.default_pose,
    );
    for _ in 0..200 {
        sim.step(&a1.default_pose);
    }
    let (v, _) = sim.base_velocity();
    assert!(v.length() < 0.05, "still moving at {v:?}");
    for leg in 0..4 {
        let f = sim.foot_position(leg);
        // The highest tread under the foot sphere's footprint.
        let r = a1.foot_radius;
        let tread = [(0.0, 0.0), (r, 0.0), (-r, 0.0), (0.0, r), (0.0, -r)]
            .iter()
            .map(|(dx, dy)| field.raster.height_at(f.x + dx, f.y + dy))
            .fold(f32::NEG_INFINITY, f32::max);
        let bottom = f.z - r;
        assert!(
            bottom > tread - 0.015,
            "foot {leg} sits {:.3} m inside the tread at {tread:.3} m",
            tread - bottom
        );
    }
}

#[test]
fn knees_bend_backward_on_fe_bodies_and_forward_on_the_febk_hind_legs() {
    let cfg = QuadrupedConfig::shipped();
    let check = |body: &QuadrupedBody, what: &str| {
        for (i, leg) in body.legs.iter().enumerate() {
            let q = QuadrupedBody::leg_angles(&body.default_pose, i);
            let ([_, thigh, knee, foot], _) = leg.chain(q);
            // Which side of the thigh-to-foot line the knee lies on, in the sagittal plane.
            let (ax, az) = (foot.x - thigh.x, foot.z - thigh.z);
            let (bx, bz) = (knee.x - thigh.x, knee.z - thigh.z);
            let behind = ax * bz - az * bx < 0.0;
            let backward = body.layout.knee_sign(i) > 0.0;
            assert_eq!(
                behind, backward,
                "{what} leg {i}: knee {knee:?}, foot {foot:?}"
            );
        }
    };
    check(&named_quadruped("go2").unwrap().body, "go2");
    check(&named_quadruped("a1").unwrap().body, "a1");
    check(&named_quadruped("anymal_b").unwrap().body, "anymal_b");
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(0);
    for layout in [LegLayout::Fe, LegLayout::Febk] {
        for _ in 0..50 {
            check(
                &sample_quadruped(&cfg.small, layout, &mut rng).unwrap(),
                "sampled",
            );
        }
    }
    // And rapier builds the same chain: its feet sit where the kinematics put them.
    let any = named_quadruped("anymal_b").unwrap().body;
    let sim = drop(&any, &flat(&cfg), 1.0, 3.0);
    let base = sim.base_pose();
    for (leg, f) in any.feet(&any.default_pose).iter().enumerate() {
        let d = (sim.foot_position(leg) - base * *f).length();
        assert!(d < 1e-4, "foot {leg} is {d} m from its kinematics");
    }
}

/// A world holding `field`'s ground colliders alone, ready for ray casts.
fn ground_world(field: &HardField) -> PhysicsWorld {
    let mut world = PhysicsWorld::new();
    for c in ground_colliders(field) {
        world.insert_collider(c, None);
    }
    world.detect_collisions(&(), &());
    world
}

#[test]
fn the_heightfield_is_where_its_raster_says() {
    let mut cfg = QuadrupedConfig::shipped();
    assert!(!cfg.hard_terrain.vertical_edges);
    for (kind, vertical_edges) in [
        (TerrainKind::Rough, false),
        (TerrainKind::StairsUp, false),
        (TerrainKind::Blocks, false),
        (TerrainKind::StairsUp, true),
        (TerrainKind::Blocks, true),
    ] {
        cfg.hard_terrain.vertical_edges = vertical_edges;
        let field = HardField::generate(&cfg.terrain, &cfg.hard_terrain, kind, 6, 11);
        let world = ground_world(&field);
        let qp = world.query_pipeline();
        let r = &field.raster;
        // Cell centres are the heightfield's vertices; the rays pass just beside them (parry's
        // ray cast can slip through a vertex hit dead on).
        for (i, j) in [(10, 17), (100, 100), (37, 150), (180, 60), (3, 196)] {
            let (x, y) = ((i as f32 + 0.51) * r.cell, (j as f32 + 0.52) * r.cell);
            let ray = Ray::new(Vector::new(x, y, 10.0), Vector::new(0.0, 0.0, -1.0));
            let (_, toi) = qp.cast_ray(&ray, 50.0, true).expect("the ground is under");
            let z = 10.0 - toi;
            assert!(
                (z - r.height_at(x, y)).abs() < 5e-3,
                "{kind:?} at ({x}, {y}): physics {z}, raster {}",
                r.height_at(x, y)
            );
        }
    }
}

/// With `vertical_edges` a riser is a wall where the raster steps, between two cells; on
/// the heightfield it ramps from one cell centre to the next, so a ray just under a tread's
/// nose meets the riser most of a half-cell past the raster's edge.
#[test]
fn vertical_edges_put_each_riser_where_its_raster_steps() {
    let mut cfg = QuadrupedConfig::shipped();
    let riser_hit = |cfg: &QuadrupedConfig| {
        let field = HardField::generate(
            &cfg.terrain,
            &cfg.hard_terrain,
            TerrainKind::StairsUp,
            6,
            11,
        );
        let r = &field.raster;
        let c = 0.5 * r.size();
        // The first riser out from the pit's platform, along +x at y = c.
        let floor = r.height_at(c, c);
        let cell = (0..r.n)
            .map(|i| (i as f32 + 0.5) * r.cell)
            .find(|&x| x > c && r.height_at(x, c) > floor)
            .expect("a riser");
        let edge = cell - 0.5 * r.cell;
        let rise = r.height_at(cell, c) - floor;
        let world = ground_world(&field);
        let ray = Ray::new(
            Vector::new(c, c + 0.013, floor + 0.9 * rise),
            Vector::new(1.0, 0.0, 0.0),
        );
        let (_, toi) = world
            .query_pipeline()
            .cast_ray(&ray, 10.0, true)
            .expect("the riser is ahead");
        c + toi - edge
    };
    let ramp = riser_hit(&cfg);
    cfg.hard_terrain.vertical_edges = true;
    let wall = riser_hit(&cfg);
    assert!(
        wall.abs() < 1e-3,
        "the wall is {wall} m past the raster's edge"
    );
    assert!(
        ramp > 0.3 * cfg.terrain.cell,
        "the ramp is {ramp} m past the raster's edge"
    );
}

#[test]
fn terrain_difficulty_grows_with_the_level() {
    let cfg = QuadrupedConfig::shipped();
    let last = cfg.terrain.rows - 1;
    let relief = |kind, level| {
        relief(
            &HardField::generate(&cfg.terrain, &cfg.hard_terrain, kind, level, 5)
                .raster
                .height,
        )
    };
    for kind in [
        TerrainKind::StairsUp,
        TerrainKind::StairsDown,
        TerrainKind::Blocks,
        TerrainKind::Rough,
    ] {
        let (easy, hard) = (relief(kind, 0), relief(kind, last));
        assert!(
            hard > 1.5 * easy,
            "{kind:?}: relief {easy} on level 0, {hard} on {last}"
        );
    }
}

/// The hardest rough ground stays walkable: its slopes over 1 m (the scale of a stride, above
/// the cell-sized bumps) stay near legged_gym's steepest, 0.4 rad, and inside the friction
/// cone of the lowest training friction, atan 0.5 = 0.46 rad, at their 95th percentile.
#[test]
fn the_hardest_rough_ground_is_no_steeper_than_legged_gyms() {
    let cfg = QuadrupedConfig::shipped();
    let last = cfg.terrain.rows - 1;
    let mut slopes = Vec::new();
    for seed in 0..8 {
        let f = HardField::generate(
            &cfg.terrain,
            &cfg.hard_terrain,
            TerrainKind::Rough,
            last,
            seed,
        );
        let r = &f.raster;
        let size = r.size();
        for i in 1..19 {
            for j in 1..19 {
                let (x, y) = (i as f32 * size / 20.0, j as f32 * size / 20.0);
                let gx = r.height_at(x + 0.5, y) - r.height_at(x - 0.5, y);
                let gy = r.height_at(x, y + 0.5) - r.height_at(x, y - 0.5);
                slopes.push(gx.hypot(gy).atan());
            }
        }
    }
    slopes.sort_by(f32::total_cmp);
    let p95 = slopes[slopes.len() * 95 / 100];
    assert!(
        p95 < 0.46,
        "95th-percentile slope {p95} rad on level {last}"
    );
}

/// The hardest rough ground's bumps are legged_gym's: heights of up to ±`rough_noise` on a
/// 0.2 m lattice, interpolated between its nodes, so that no step between neighbouring cells is
/// steeper than the lattice's (2 × 0.05 m over 0.2 m), where bumps held on single cell pairs
/// made 5 cm-wide ramps of up to 67°; and they are there, a few centimetres across a field.
#[test]
fn the_hardest_rough_grounds_bumps_are_no_steeper_than_legged_gyms_lattice() {
    let mut cfg = QuadrupedConfig::shipped();
    cfg.hard_terrain.rough_elevation = [0.0, 0.0];
    let last = cfg.terrain.rows - 1;
    let noise = cfg.hard_terrain.rough_noise[1];
    let f = HardField::generate(&cfg.terrain, &cfg.hard_terrain, TerrainKind::Rough, last, 3);
    let r = &f.raster;
    let steepest = (0..r.n * r.n)
        .filter(|k| k % r.n + 1 < r.n && k / r.n + 1 < r.n)
        .map(|k| {
            let h = r.height[k];
            (r.height[k + 1] - h)
                .abs()
                .max((r.height[k + r.n] - h).abs())
        })
        .fold(0.0, f32::max);
    let bound = 2.0 * noise * r.cell / 0.2;
    assert!(
        steepest <= bound + 1e-4,
        "a step of {steepest} m between neighbouring cells, above the lattice's {bound}"
    );
    let across = relief(&r.height);
    assert!(across > noise, "bumps of {across} m across the field");
}

/// The highest height less the lowest, m.
fn relief(heights: &[f32]) -> f32 {
    heights.iter().cloned().fold(f32::NEG_INFINITY, f32::max)
        - heights.iter().cloned().fold(f32::INFINITY, f32::min)
}

fn env(cfg: &QuadrupedConfig) -> QuadrupedEnv {
    let grid = Arc::new(HardGrid::of_kind(
        &cfg.terrain,
        &cfg.hard_terrain,
        TerrainKind::Rough,
    ));
    let bodies = Bodies::Sampled(Box::new(cfg.small.clone()), cfg.bodies.layouts.clone());
    QuadrupedEnv::new(cfg, grid, bodies, true).unwrap()
}

fn trot(env: &mut QuadrupedEnv, steps: usize) {
    let mut actions = vec![0.0; JOINTS * env.num_envs()];
    for _ in 0..steps {
        xnav::bench::trot_actions(env.layout(), env.obs(), &mut actions);
        env.step(&actions);
    }
}

#[test]
fn a_blow_up_resets_only_its_own_env() {
    let mut cfg = QuadrupedConfig::shipped();
    cfg.env.num_envs = 4;
    let (mut calm, mut hit) = (env(&cfg), env(&cfg));
    trot(&mut calm, 5);
    trot(&mut hit, 5);
    hit.push(2, Vector::new(500.0, 0.0, 0.0));
    trot(&mut calm, 1);
    trot(&mut hit, 1);
    assert!(hit.infos()[2].blew_up && hit.infos()[2].reset);
    assert_eq!(hit.blowups(), 1);
    let n = calm.layout().len;
    for i in [0, 1, 3] {
        assert!(!hit.infos()[i].blew_up);
        assert_eq!(
            calm.obs()[i * n..(i + 1) * n],
            hit.obs()[i * n..(i + 1) * n]
        );
    }
    // The reset env starts over, standing, with finite observations.
    assert!(hit.obs()[2 * n..3 * n].iter().all(|x| x.is_finite()));
    trot(&mut hit, 10);
    assert!(hit.sim(2).base_pose().translation.is_finite());
    // A non-finite state is a blow-up too.
    hit.push(1, Vector::splat(f32::NAN));
    trot(&mut hit, 1);
    assert!(hit.infos()[1].blew_up, "{:?}", hit.infos()[1]);
    assert_eq!(hit.blowups(), 2);
    assert!(hit.obs().iter().all(|x| x.is_finite()));
}

#[test]
fn stepping_is_the_same_on_one_thread_and_on_two() {
    let mut cfg = QuadrupedConfig::shipped();
    cfg.env.num_envs = 16;
    let run = |threads| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            let mut e = env(&cfg);
            trot(&mut e, 30);
            e.obs().to_vec()
        })
    };
    let (one, two) = (run(1), run(2));
    assert!(one == two, "observations differ between 1 and 2 threads");
}

#[test]
fn observations_hold_the_30_d_proprioception_of_a_standing_body() {
    let mut cfg = QuadrupedConfig::shipped();
    cfg.env.num_envs = 2;
    let go2 = Arc::new(named_quadruped("go2").unwrap().body);
    let grid = Arc::new(HardGrid::of_kind(
        &cfg.terrain,
        &cfg.hard_terrain,
        TerrainKind::Flat,
    ));
    let mut e = QuadrupedEnv::new(&cfg, grid, Bodies::Named(go2.clone()), true).unwrap();
    let l = e.layout().clone();
    assert_eq!(l.proprio.len(), 30);
    assert_eq!(l.len, 30 + 3 + 4 + 12 + 12 + 17 * 11 + 128);
    e.step(&[0.0; 2 * JOINTS]);
    let row = &e.obs()[..l.len];
    let p = &row[l.proprio.clone()];
    // Standing: gravity points down the base's z axis (noise ±0.05), the joints sit near the
    // default pose.
    assert!((p[5] + 1.0).abs() < 0.1, "projected gravity {:?}", &p[3..6]);
    assert!(
        p[6..18].iter().all(|q| q.abs() < 0.3),
        "joint offsets {:?}",
        &p[6..18]
    );
    // The body parameters are Go2's, with this episode's mass and gains.
    let (body, nominal) = (&row[l.body.clone()], go2.features(0.0, 1.0));
    for k in [0, 1, 2, 4, 5, 6, 7, 8] {
        assert_eq!(body[k], nominal[k], "parameter {k}");
    }
    let d = &cfg.domain_rand;
    let gain = body[9] / nominal[9];
    assert!(
        (d.gain_factor[0]..=d.gain_factor[1]).contains(&gain),
        "gain {gain}"
    );
    assert!((body[10] / nominal[10] - gain).abs() < 1e-5);
    let added = body[3] - nominal[3];
    let [lo, hi] = d.added_mass.map(|f| f * go2.base.mass);
    assert!((lo - 1e-4..=hi + 1e-4).contains(&added), "added {added} kg");
    assert!(row[l.rays.clone()].iter().all(|r| (0.2..=8.0).contains(r)));
}

#[test]
fn urdf_errors_name_the_link_or_joint() {
    let text = include_str!("../assets/robots/go2.urdf");
    let sidecar: xnav::config::QuadrupedSidecar = xnav::config::parse(
        include_str!("../assets/robots/go2.toml"),
        std::path::Path::new("go2.toml"),
    )
    .unwrap();
    let no_foot = text.replacen(
        r#"<geometry><sphere radius="0.022"/></geometry>"#,
        r#"<geometry><box size="0.01 0.01 0.01"/></geometry>"#,
        1,
    );
    let e = quadruped_from_urdf(&no_foot, "mine.urdf", &sidecar)
        .unwrap_err()
        .to_string();
    assert!(
        e.starts_with("mine.urdf: link `FL_calf` has no <sphere> foot"),
        "{e}"
    );
    let tilted = text.replacen(r#"<axis xyz="0 1 0"/>"#, r#"<axis xyz="0 0 1"/>"#, 1);
    let e = quadruped_from_urdf(&tilted, "mine.urdf", &sidecar)
        .unwrap_err()
        .to_string();
    assert!(e.contains("joint `FL_thigh_joint`: axis"), "{e}");
    let crossed = text.replacen(
        r#"<origin xyz="0.1934 0.0465 0" rpy="0 0 0"/>"#,
        r#"<origin xyz="-0.1934 0.0465 0" rpy="0 0 0"/>"#,
        1,
    );
    assert_ne!(crossed, text);
    let e = quadruped_from_urdf(&crossed, "mine.urdf", &sidecar)
        .unwrap_err()
        .to_string();
    assert!(e.contains("must sit one in each quadrant"), "{e}");
    let e = named_quadruped("spot").unwrap_err().to_string();
    assert!(
        e.contains("unknown quadruped; known: go2, a1, anymal_b"),
        "{e}"
    );
}

/// The lowest knee of Go2 collapsed without gains for 3 s on flat ground, its calves with or
/// without their colliders.
fn lowest_collapsed_knee(calf_contacts: bool) -> f32 {
    let mut cfg = QuadrupedConfig::shipped();
    cfg.env.calf_contacts = calf_contacts;
    let go2 = named_quadruped("go2").unwrap().body;
    let mut sim = drop_into(&cfg.env, &go2, &flat(&cfg), 0.0, 0.0);
    let mut lowest = f32::INFINITY;
    for _ in 0..150 {
        sim.step(&go2.default_pose);
        lowest = (0..4).fold(lowest, |m, leg| m.min(sim.knee_position(leg).z));
    }
    lowest
}

#[test]
fn calf_colliders_hold_a_collapsed_body_s_knees_on_the_ground() {
    let go2 = named_quadruped("go2").unwrap().body;
    let (with, without) = (lowest_collapsed_knee(true), lowest_collapsed_knee(false));
    // The capsule is 0.55 x the foot's radius: a knee rests that far over the ground.
    assert!(
        with > 0.5 * go2.foot_radius,
        "a calf sank: knee at {with:.3} m"
    );
    assert!(
        without < 0.0,
        "a knee without a calf collider at {without:.3} m"
    );
}
