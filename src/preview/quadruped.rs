//! `xnav preview --quadruped`: the hard terrains from above, and quadrupeds from the side.
//!
//! The top row shows one subfield of each configured terrain kind at the hardest level, its
//! heights in colour (blue low, through green, to red high, over that field's range) with the
//! obstacles' outlines; on each stands a sampled body (red, heading tick) with its 128 rays
//! (purple) and its height-scan points (dark where the ground is lower than under the base,
//! white where higher). The bottom row shows Go2, A1, ANYmal B and sampled FE and FEBK bodies
//! from the left side, to scale, in the default pose (`side_view`).

use super::{Sensors, GAP};
use crate::config::QuadrupedConfig;
use crate::draw::{draw_failed, draw_heights, draw_obstacles, to_pixels, Area, DrawResult};
use crate::embodiment::{
    is_front, named_quadruped, sample_quadruped, side, LegLayout, QuadrupedBody, LEGS,
};
use crate::env::{Bodies, QuadrupedEnv};
use crate::error::{Error, Result};
use crate::terrain::{layout_seed, HardField, HardGrid};
use plotters::prelude::*;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use std::path::Path;
use std::sync::Arc;

const FIELD_PX: i32 = 300;
const SIDE_PX: i32 = 260;
/// Metres the side views span, edge to edge.
const SIDE_M: f32 = 1.4;

/// Draws the quadruped preview of `cfg` into the PNG file `out`.
pub fn draw(cfg: &QuadrupedConfig, out: &Path) -> Result<()> {
    let kinds = &cfg.hard_terrain.kinds;
    let mut cfg = cfg.clone();
    let last = cfg.terrain.rows - 1;
    cfg.env.num_envs = kinds.len();
    let fields: Vec<HardField> = kinds
        .iter()
        .enumerate()
        .map(|(k, &kind)| {
            let seed = layout_seed(cfg.terrain.seed, k, false);
            HardField::generate(&cfg.terrain, &cfg.hard_terrain, kind, last, seed)
        })
        .collect();
    // One field per row, so env k stands on kind k.
    let grid = Arc::new(HardGrid {
        rows: fields.len(),
        cols: 1,
        fields,
    });
    cfg.terrain.initial_level_max = kinds.len() - 1;
    let bodies = Bodies::Sampled(cfg.ranges().clone(), cfg.bodies.layouts.clone());
    let env = QuadrupedEnv::new(&cfg, grid, bodies, true)?;

    let mut gallery: Vec<QuadrupedBody> = ["go2", "a1", "anymal_b"]
        .iter()
        .map(|n| named_quadruped(n).map(|r| r.body))
        .collect::<Result<_>>()?;
    let mut rng = ChaCha8Rng::seed_from_u64(cfg.env.seed);
    for layout in [LegLayout::Fe, LegLayout::Febk] {
        for ranges in [&cfg.small, &cfg.large] {
            gallery.push(
                sample_quadruped(ranges, layout, &mut rng).map_err(|message| Error::Robot {
                    source_name: format!("the {layout:?} quadruped ranges"),
                    message,
                })?,
            );
        }
    }

    let columns = kinds.len().max(gallery.len()) as i32;
    let width = columns * (FIELD_PX.max(SIDE_PX) + GAP) + GAP;
    let height = FIELD_PX + SIDE_PX + 3 * GAP;
    let fail = draw_failed(out, "preview");
    let root = BitMapBackend::new(out, (width as u32, height as u32)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| fail(&e))?;
    let step = FIELD_PX.max(SIDE_PX) + GAP;
    for i in 0..kinds.len() {
        let area = root.clone().shrink(
            (GAP + i as i32 * step, GAP),
            (FIELD_PX as u32, FIELD_PX as u32),
        );
        draw_hard_field(&area, &env, i).map_err(|e| fail(&e))?;
    }
    for (k, body) in gallery.iter().enumerate() {
        let area = root.clone().shrink(
            (GAP + k as i32 * step, FIELD_PX + 2 * GAP),
            (SIDE_PX as u32, SIDE_PX as u32),
        );
        side_view(&area, body, SIDE_PX).map_err(|e| fail(&e))?;
    }
    root.present().map_err(|e| fail(&e))
}

/// Draws one body from its left side (x forward to the right, z up) in the default pose onto
/// a fresh PNG file, `px` pixels square: `xnav preview --robot NAME --side`.
pub fn draw_side(body: &QuadrupedBody, out: &Path, px: i32) -> Result<()> {
    let fail = draw_failed(out, "preview");
    let root = BitMapBackend::new(out, (px as u32, px as u32)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| fail(&e))?;
    side_view(&root, body, px).map_err(|e| fail(&e))?;
    root.present().map_err(|e| fail(&e))
}

fn heat(t: f32) -> RGBColor {
    let t = t.clamp(0.0, 1.0);
    let (r, g, b) = if t < 0.5 {
        (0.0, 2.0 * t, 1.0 - 2.0 * t)
    } else {
        (2.0 * t - 1.0, 2.0 - 2.0 * t, 0.0)
    };
    let mix = |c: f32| (90.0 + 150.0 * c) as u8;
    RGBColor(mix(r), mix(g), mix(b))
}

fn draw_hard_field<'a>(root: &Area<'a>, env: &QuadrupedEnv, i: usize) -> DrawResult<'a> {
    let field = &env.grid().fields[env.field(i)];
    let r = &field.raster;
    let lo = r.height.iter().cloned().fold(f32::INFINITY, f32::min);
    let hi = r.height.iter().cloned().fold(f32::NEG_INFINITY, f32::max);
    draw_heights(root, r, FIELD_PX, |h| heat((h - lo) / (hi - lo).max(1e-3)))?;
    let to_px = to_pixels(r.size(), FIELD_PX);
    draw_obstacles(root, &field.obstacles, &to_px)?;

    let sim = env.sim(i);
    let pose = sim.base_pose();
    let forward = pose.rotation * rapier3d::math::Vector::X;
    let yaw = forward.y.atan2(forward.x);
    let (x, y) = (pose.translation.x, pose.translation.y);
    let layout = env.layout();
    let row = &env.obs()[i * layout.len..(i + 1) * layout.len];
    let b = sim.body();
    let eye = pose * b.camera;
    let sensors = Sensors {
        pose: (x, y, yaw),
        origin: (eye.x, eye.y),
        rays: &row[layout.rays.clone()],
        points: env.height_scan().points(),
        scan: &row[layout.height_scan.clone()],
    };
    // A scan value is the base's height over the point less the standing height: positive
    // where the ground is lower than under the base.
    sensors.draw(
        root,
        |h| if h > 0.0 { RGBColor(30, 30, 30) } else { WHITE },
        &to_px,
    )?;
    let (sn, cs) = yaw.sin_cos();
    let at = |u: f32, v: f32| to_px(x + cs * u - sn * v, y + sn * u + cs * v);
    let (hx, hy) = (0.5 * b.base_size.x, 0.5 * b.base_size.y);
    let c = b.base_center.x;
    root.draw(&Polygon::new(
        vec![
            at(c - hx, -hy),
            at(c + hx, -hy),
            at(c + hx, hy),
            at(c - hx, hy),
        ],
        RED.mix(0.8).filled(),
    ))?;
    root.draw(&PathElement::new(
        vec![at(0.0, 0.0), at(c + hx + 0.1, 0.0)],
        BLACK.stroke_width(2),
    ))
}

/// The body from its left side, to a scale of `SIDE_M` across `px` pixels: the ground line,
/// the base box, the front camera (a black square), and each leg's hip–thigh–knee–foot chain
/// with its foot sphere; the far (right) legs pale. A 10 cm bar sits in the lower left corner.
fn side_view<'a>(root: &Area<'a>, b: &QuadrupedBody, px: i32) -> DrawResult<'a> {
    let s = px as f32 / SIDE_M;
    let ground = -b.standing_height();
    // Base origin at the centre horizontally; the ground 10 % above the bottom.
    let to_px = |x: f32, z: f32| {
        (
            (0.5 * px as f32 + x * s) as i32,
            (0.9 * px as f32 - (z - ground) * s) as i32,
        )
    };
    root.draw(&Rectangle::new(
        [(0, 0), (px - 1, px - 1)],
        RGBColor(200, 200, 200).stroke_width(1),
    ))?;
    root.draw(&PathElement::new(
        vec![to_px(-SIDE_M, ground), to_px(SIDE_M, ground)],
        BLACK.stroke_width(1),
    ))?;
    let (c, h) = (b.base_center, 0.5 * b.base_size);
    root.draw(&Rectangle::new(
        [to_px(c.x - h.x, c.z + h.z), to_px(c.x + h.x, c.z - h.z)],
        RGBColor(120, 120, 120).mix(0.6).filled(),
    ))?;
    // Far legs first, so the near ones draw over them.
    let mut order: Vec<usize> = (0..LEGS).collect();
    order.sort_by_key(|&i| side(i) > 0.0);
    for i in order {
        let (points, _) = b.legs[i].chain(QuadrupedBody::leg_angles(&b.default_pose, i));
        let near = side(i) > 0.0;
        let colour = match (is_front(i), near) {
            (true, true) => RGBColor(200, 40, 40),
            (false, true) => RGBColor(40, 60, 200),
            (true, false) => RGBColor(235, 170, 170),
            (false, false) => RGBColor(170, 180, 235),
        };
        let line: Vec<(i32, i32)> = points.iter().map(|p| to_px(p.x, p.z)).collect();
        root.draw(&PathElement::new(line, colour.stroke_width(3)))?;
        for p in &points[..3] {
            root.draw(&Circle::new(to_px(p.x, p.z), 3, BLACK.filled()))?;
        }
        let foot = points[3];
        let r = (b.foot_radius * s).max(2.0) as i32;
        root.draw(&Circle::new(to_px(foot.x, foot.z), r, colour.filled()))?;
    }
    let (cx, cz) = to_px(b.camera.x, b.camera.z);
    root.draw(&Rectangle::new(
        [(cx - 4, cz - 4), (cx + 4, cz + 4)],
        BLACK.filled(),
    ))?;
    let bar = [(0.05 * px as f32) as i32, (0.96 * px as f32) as i32];
    root.draw(&PathElement::new(
        vec![(bar[0], bar[1]), (bar[0] + (0.1 * s) as i32, bar[1])],
        BLACK.stroke_width(3),
    ))
}
