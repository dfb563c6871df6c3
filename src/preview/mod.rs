//! `xnav preview`: a picture, from above, of the world the policies live in. The top row shows
//! subfields of several difficulty levels in metre axes (the height raster in grey, on the
//! scale at the right, each obstacle's outline in its shape's colour: boxes blue, pyramids
//! orange, cylinders green), the start zone, the body that starts there (red, with a heading
//! tick) and its goal (green); on the hardest level, that body's 128 unified rays (purple) and
//! height-scan points (red where they see an obstacle, blue on the floor). The bottom row
//! shows sampled bodies' footprints to scale, one per 0.8 m square, darker for heavier bodies.
//! A legend names every colour.

use crate::config::WheelConfig;
use crate::draw::{
    canvas, circle, colour_scale, draw_body, draw_failed, draw_field, field_grey, field_panel,
    font, legend, to_pixels, Area, DrawResult, Swatch, BOX_COLOUR, CYLINDER_COLOUR, PYRAMID_COLOUR,
};
use crate::embodiment::WheeledBody;
use crate::env::{RaySource, VecEnv};
use crate::error::Result;
use crate::obs::ray_bearing;
use crate::terrain::Subfield;
use plotters::prelude::*;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use std::path::Path;

mod quadruped;

pub use quadruped::{draw as draw_quadrupeds, draw_side};

/// Pixels of one field panel (axes and caption included) and of the colour scale's column.
const PANEL_PX: u32 = 420;
const SCALE_W: u32 = 110;
const GALLERY_H: u32 = 150;
const LEGEND_H: u32 = 70;
const GALLERY: usize = 16;
const GALLERY_CELL_M: f32 = 0.8;
const RAY_COLOUR: RGBColor = RGBColor(150, 60, 200);

/// Draws the preview of `cfg` into the PNG file `out`.
pub fn draw(cfg: &WheelConfig, out: &Path) -> Result<()> {
    let mut cfg = cfg.clone();
    let rows = cfg.terrain.rows;
    cfg.env.num_envs = rows;
    cfg.terrain.initial_level_max = rows - 1;
    let env = VecEnv::new(&cfg, RaySource::Fast);
    let mut levels: Vec<usize> = (0..4).map(|k| k * (rows - 1) / 3).collect();
    levels.dedup();

    let fail = draw_failed(out, "preview");
    let columns = levels.len() as u32;
    let width = columns * PANEL_PX + SCALE_W;
    let height = PANEL_PX + GALLERY_H + LEGEND_H + 34;
    let root = canvas(out, (width, height)).map_err(|e| fail(&e))?;
    let root = root
        .titled(
            &format!(
                "Training subfields from above ({} m), by curriculum level, and sampled bodies",
                cfg.terrain.subfield_size
            ),
            font(20),
        )
        .map_err(|e| fail(&e))?;
    let (fields, rest) = root.split_vertically(PANEL_PX);
    let (gallery, key) = rest.split_vertically(GALLERY_H);
    let (fields, scale) = fields.split_horizontally(columns * PANEL_PX);
    let panels = fields.split_evenly((1, levels.len()));
    for (k, (&level, panel)) in levels.iter().zip(&panels).enumerate() {
        // Env `level` stands on the first subfield of that level (see `VecEnv::with_terrain`).
        let show_sensors = k + 1 == levels.len();
        draw_subfield(
            panel,
            &env,
            level,
            show_sensors,
            cfg.sensors.ground_threshold,
        )
        .map_err(|e| fail(&e))?;
    }
    colour_scale(
        &scale,
        (12, 70),
        (22, 240),
        (0.0, 1.0),
        "m",
        "height",
        field_grey,
    )
    .map_err(|e| fail(&e))?;

    let mut rng = ChaCha8Rng::seed_from_u64(cfg.env.seed);
    let bodies: Vec<WheeledBody> = (0..GALLERY)
        .map(|_| WheeledBody::sample(&cfg.embodiment, &mut rng))
        .collect();
    let [m_lo, m_hi] = cfg.embodiment.mass;
    let gallery = gallery
        .titled(
            &format!(
                "{GALLERY} sampled bodies to scale, one per {GALLERY_CELL_M} m square, darker: heavier ({m_lo}-{m_hi} kg)"
            ),
            font(15),
        )
        .map_err(|e| fail(&e))?;
    let (gw, gh) = gallery.dim_in_pixel();
    let cell_px = (gw as f32 / GALLERY as f32).min(gh as f32 - 4.0);
    let scale_px = cell_px / GALLERY_CELL_M;
    for (k, b) in bodies.iter().enumerate() {
        let cx = (k as f32 + 0.5) * cell_px;
        let cy = 0.5 * cell_px + 2.0;
        let shade = ((b.mass.ln() - m_lo.ln()) / (m_hi.ln() - m_lo.ln()).max(1e-6)).clamp(0.0, 1.0);
        let grey = (200.0 - 170.0 * shade) as u8;
        let to_px = |x: f32, y: f32| ((cx + x * scale_px) as i32, (cy - y * scale_px) as i32);
        gallery
            .draw(&Rectangle::new(
                [
                    to_px(-0.5 * GALLERY_CELL_M, 0.5 * GALLERY_CELL_M),
                    to_px(0.5 * GALLERY_CELL_M, -0.5 * GALLERY_CELL_M),
                ],
                RGBColor(230, 230, 230).stroke_width(1),
            ))
            .map_err(|e| fail(&e))?;
        draw_body(
            &gallery,
            b,
            (0.0, 0.0, 0.0),
            &to_px,
            RGBColor(grey, grey, grey),
        )
        .map_err(|e| fail(&e))?;
    }
    draw_key(&key).map_err(|e| fail(&e))?;
    root.present().map_err(|e| fail(&e))
}

/// The legend rows under the preview.
fn draw_key<'a>(key: &Area<'a>) -> DrawResult<'a> {
    legend(
        key,
        (12, 16),
        &[
            (Swatch::Square(RED), "body (black tick: heading)"),
            (Swatch::Cross(GREEN), "its goal"),
            (Swatch::Ring(RGBColor(120, 120, 120)), "start zone"),
            (Swatch::Line(RAY_COLOUR), "128 unified rays"),
            (Swatch::Dot(RED), "scan point on an obstacle"),
            (Swatch::Dot(BLUE), "scan point on the floor"),
        ],
    )?;
    legend(
        key,
        (12, 44),
        &[
            (Swatch::Square(BOX_COLOUR), "box"),
            (Swatch::Square(PYRAMID_COLOUR), "pyramid"),
            (Swatch::Square(CYLINDER_COLOUR), "cylinder"),
        ],
    )
}

fn draw_subfield<'a>(
    panel: &Area<'a>,
    env: &VecEnv,
    i: usize,
    show_sensors: bool,
    threshold: f32,
) -> std::result::Result<(), String> {
    let field: &Subfield = env.subfield(i);
    let size = field.size();
    let caption = if show_sensors {
        format!("level {}: the body's rays and height scan", field.level)
    } else {
        format!("level {}", field.level)
    };
    let (root, dims) = field_panel(panel, size, &caption).map_err(|e| e.to_string())?;
    let to_px = to_pixels(size, dims);
    let root = &root;
    let e = |e: DrawingAreaErrorKind<_>| e.to_string();

    draw_field(root, field, dims).map_err(e)?;
    let c = 0.5 * size;
    let ring = circle((c, c), field.start_radius(), &to_px);
    root.draw(&PathElement::new(
        ring,
        RGBColor(120, 120, 120).stroke_width(1),
    ))
    .map_err(e)?;

    let pose = env.pose(i);
    let goal = env.episode(i).goal;
    let (gx, gy) = to_px(goal.0, goal.1);
    root.draw(&Cross::new((gx, gy), 7, GREEN.stroke_width(3)))
        .map_err(e)?;
    root.draw(&PathElement::new(
        vec![to_px(pose.0, pose.1), (gx, gy)],
        GREEN.mix(0.4).stroke_width(1),
    ))
    .map_err(e)?;

    if show_sensors {
        let layout = env.layout();
        let row = &env.obs()[i * layout.len..(i + 1) * layout.len];
        let sensors = Sensors {
            pose,
            origin: env.ray_origin(i),
            rays: &row[layout.rays.clone()],
            points: env.height_scan().points(),
            scan: &row[layout.height_scan.clone()],
        };
        sensors
            .draw(root, |h| if h > threshold { RED } else { BLUE }, &to_px)
            .map_err(e)?;
    }
    draw_body(root, env.body(i), pose, &to_px, RED).map_err(e)
}

/// One body's rays and height scan as its observation row holds them.
struct Sensors<'s> {
    /// The base's `(x, y, yaw)` and the rays' origin.
    pose: (f32, f32, f32),
    origin: (f32, f32),
    rays: &'s [f32],
    /// Scan points in the base frame and the scan's values.
    points: &'s [(f32, f32)],
    scan: &'s [f32],
}

impl Sensors<'_> {
    /// The rays in purple from their origin, and each scan point in `colour(value)`.
    fn draw<'a>(
        &self,
        root: &Area<'a>,
        colour: impl Fn(f32) -> RGBColor,
        to_px: &impl Fn(f32, f32) -> (i32, i32),
    ) -> DrawResult<'a> {
        let (x0, y0, yaw) = self.pose;
        let (rx, ry) = self.origin;
        for (k, d) in self.rays.iter().enumerate() {
            let a = yaw + ray_bearing(k);
            let end = to_px(rx + d * a.cos(), ry + d * a.sin());
            root.draw(&PathElement::new(
                vec![to_px(rx, ry), end],
                RAY_COLOUR.mix(0.6),
            ))?;
        }
        let (sn, cs) = yaw.sin_cos();
        for (&h, &(px, py)) in self.scan.iter().zip(self.points) {
            let (x, y) = (x0 + cs * px - sn * py, y0 + sn * px + cs * py);
            root.draw(&Circle::new(to_px(x, y), 1, colour(h).filled()))?;
        }
        Ok(())
    }
}
