//! `xnav preview --quadruped`: the hard terrains from above, and quadrupeds from the side.
//!
//! The top row shows one subfield of each configured terrain kind at the hardest level in metre
//! axes, its heights in colour (blue low, through green, to red high, on the scale at the
//! right, shared by the panels) with the obstacles' outlines; on each stands a sampled body
//! (red, heading tick) with its 128 rays (purple) and its height-scan points (dark where the
//! ground is lower than under the base, white where higher). The bottom row shows Go2, A1,
//! ANYmal B and sampled FE and FEBK bodies from the left side, to scale, in the default pose
//! (`side_view`). A legend names every colour.

use super::{Sensors, RAY_COLOUR};
use crate::config::QuadrupedConfig;
use crate::draw::{
    canvas, colour_scale, draw_failed, draw_heights, draw_obstacles, field_panel, font, heat,
    legend, to_pixels, Area, DrawResult, Swatch,
};
use crate::embodiment::{
    is_front, named_quadruped, sample_quadruped, side, LegLayout, QuadrupedBody, LEGS,
};
use crate::env::{Bodies, QuadrupedEnv};
use crate::error::{Error, Result};
use crate::terrain::{layout_seed, HardField, HardGrid};
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use std::path::Path;
use std::sync::Arc;

const FIELD_PX: u32 = 340;
const SIDE_PX: i32 = 260;
const SCALE_W: u32 = 110;
const LEGEND_H: u32 = 44;
/// What the colours of a side view mean.
const SIDE_KEY: [(Swatch, &str); 5] = [
    (Swatch::Line(FRONT_NEAR), "front leg, near"),
    (Swatch::Line(HIND_NEAR), "hind leg, near"),
    (Swatch::Line(FRONT_FAR), "front, far"),
    (Swatch::Line(HIND_FAR), "hind, far"),
    (Swatch::Square(BLACK), "camera"),
];
/// Metres the side views span, edge to edge.
const SIDE_M: f32 = 1.4;
const FRONT_NEAR: RGBColor = RGBColor(200, 40, 40);
const HIND_NEAR: RGBColor = RGBColor(40, 60, 200);
const FRONT_FAR: RGBColor = RGBColor(235, 170, 170);
const HIND_FAR: RGBColor = RGBColor(170, 180, 235);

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
    let lo = fields
        .iter()
        .flat_map(|f| f.raster.height.iter().copied())
        .fold(f32::INFINITY, f32::min);
    let hi = fields
        .iter()
        .flat_map(|f| f.raster.height.iter().copied())
        .fold(f32::NEG_INFINITY, f32::max)
        .max(lo + 1e-3);
    // One field per row, so env k stands on kind k.
    let grid = Arc::new(HardGrid {
        rows: fields.len(),
        cols: 1,
        fields,
    });
    cfg.terrain.initial_level_max = kinds.len() - 1;
    let bodies = Bodies::Sampled(Box::new(cfg.ranges().clone()), cfg.bodies.layouts.clone());
    let env = QuadrupedEnv::new(&cfg, grid, bodies, true)?;

    let mut gallery: Vec<(String, QuadrupedBody)> = ["Go2", "A1", "ANYmal B"]
        .iter()
        .map(|n| {
            let key = n.to_lowercase().replace(' ', "_");
            named_quadruped(&key).map(|r| (n.to_string(), r.body))
        })
        .collect::<Result<_>>()?;
    let mut rng = ChaCha8Rng::seed_from_u64(cfg.env.seed);
    for layout in [LegLayout::Fe, LegLayout::Febk] {
        for (class, ranges) in [("small", &cfg.small), ("large", &cfg.large)] {
            let body =
                sample_quadruped(ranges, layout, &mut rng).map_err(|message| Error::Robot {
                    source_name: format!("the {layout:?} quadruped ranges"),
                    message,
                })?;
            let name = format!("{layout:?}").to_uppercase();
            gallery.push((format!("sampled {name}, {class}"), body));
        }
    }

    let fail = draw_failed(out, "preview");
    let width =
        (kinds.len() as u32 * FIELD_PX + SCALE_W).max(gallery.len() as u32 * SIDE_PX as u32);
    let height = FIELD_PX + SIDE_PX as u32 + 30 + LEGEND_H + 34;
    let root = canvas(out, (width, height)).map_err(|e| fail(&e))?;
    let root = root
        .titled(
            &format!("Hard terrains at level {last} from above, and quadrupeds from the left side"),
            font(20),
        )
        .map_err(|e| fail(&e))?;
    let (top, rest) = root.split_vertically(FIELD_PX);
    let (sides, key) = rest.split_vertically(SIDE_PX as u32 + 30);
    let (fields_area, scale) = top.split_horizontally(kinds.len() as u32 * FIELD_PX);
    for (i, panel) in fields_area
        .split_evenly((1, kinds.len()))
        .iter()
        .enumerate()
    {
        let caption = format!("{:?}, level {last}", kinds[i]);
        draw_hard_field(panel, &env, i, &caption, (lo, hi)).map_err(|e| fail(&e))?;
    }
    colour_scale(
        &scale,
        (12, 60),
        (22, 220),
        (lo, hi),
        "m",
        "ground height",
        heat,
    )
    .map_err(|e| fail(&e))?;
    for (k, (name, body)) in gallery.iter().enumerate() {
        let area = sides.clone().shrink(
            (k as i32 * SIDE_PX, 0),
            (SIDE_PX as u32, SIDE_PX as u32 + 30),
        );
        let area = area.titled(name, font(15)).map_err(|e| fail(&e))?;
        side_view(&area, body, SIDE_PX).map_err(|e| fail(&e))?;
    }
    legend(
        &key,
        (12, 20),
        &[
            SIDE_KEY[0],
            SIDE_KEY[1],
            SIDE_KEY[2],
            SIDE_KEY[3],
            SIDE_KEY[4],
            (Swatch::Square(RED), "base from above"),
            (Swatch::Line(RAY_COLOUR), "rays"),
            (Swatch::Dot(RGBColor(30, 30, 30)), "scan: lower ground"),
            (Swatch::Ring(BLACK), "scan: higher"),
        ],
    )
    .map_err(|e| fail(&e))?;
    root.present().map_err(|e| fail(&e))
}

/// Draws one body from its left side (x forward to the right, z up) in the default pose onto
/// a fresh PNG file, `px` pixels wide, titled with its `name`, with the legend of its colours:
/// `xnav preview --robot NAME --side`.
pub fn draw_side(body: &QuadrupedBody, name: &str, out: &Path, px: i32) -> Result<()> {
    let fail = draw_failed(out, "preview");
    let root = canvas(out, (px as u32, px as u32 + 30 + 56)).map_err(|e| fail(&e))?;
    let (view, key) = root.split_vertically(px as u32 + 30);
    let area = view
        .titled(
            &format!("{name} from the left side, default pose"),
            font(15),
        )
        .map_err(|e| fail(&e))?;
    side_view(&area, body, px).map_err(|e| fail(&e))?;
    legend(&key, (8, 14), &SIDE_KEY[..2]).map_err(|e| fail(&e))?;
    legend(&key, (8, 40), &SIDE_KEY[2..]).map_err(|e| fail(&e))?;
    root.present().map_err(|e| fail(&e))
}

/// Env `i`'s field in `panel` under `caption`, heights in `heat` over `(lo, hi)` m, with the
/// body, its rays and its scan.
fn draw_hard_field(
    panel: &Area<'_>,
    env: &QuadrupedEnv,
    i: usize,
    caption: &str,
    (lo, hi): (f32, f32),
) -> std::result::Result<(), String> {
    let field = &env.grid().fields[env.field(i)];
    let r = &field.raster;
    let (plot, dims) = field_panel(panel, r.size(), caption).map_err(|e| e.to_string())?;
    draw_hard_body(&plot, env, i, dims, |h| heat((h - lo) / (hi - lo))).map_err(|e| e.to_string())
}

fn draw_hard_body<'a>(
    root: &Area<'a>,
    env: &QuadrupedEnv,
    i: usize,
    dims: (i32, i32),
    colour: impl Fn(f32) -> RGBColor,
) -> DrawResult<'a> {
    let field = &env.grid().fields[env.field(i)];
    let r = &field.raster;
    draw_heights(root, r, dims, colour)?;
    let to_px = to_pixels(r.size(), dims);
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
/// with its foot sphere; the far (right) legs pale. A labelled 10 cm bar sits in the lower left
/// corner.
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
            (true, true) => FRONT_NEAR,
            (false, true) => HIND_NEAR,
            (true, false) => FRONT_FAR,
            (false, false) => HIND_FAR,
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
    ))?;
    root.draw(&Text::new(
        "10 cm",
        (bar[0] + (0.1 * s) as i32 + 6, bar[1]),
        font(12).pos(Pos::new(HPos::Left, VPos::Center)),
    ))
}
