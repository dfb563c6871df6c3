//! `xnav preview`: a picture, from above, of the world the policies live in. The top row shows
//! subfields of several difficulty levels (the height raster in grey, each obstacle's outline
//! in its shape's colour: boxes blue, pyramids orange, cylinders green), the start zone, the
//! body that starts there (red, with a heading tick) and its goal (green); on the hardest
//! level, that body's 128 unified rays (purple) and height-scan points (red where they see an
//! obstacle, blue on the floor). The bottom row shows sampled bodies' footprints to scale, one
//! per 0.8 m square, darker for heavier bodies.

use crate::config::WheelConfig;
use crate::draw::{draw_body, draw_failed, draw_field, to_pixels, Area, DrawResult};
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

const PX_PER_M: f32 = 45.0;
const GAP: i32 = 12;
const GALLERY: usize = 16;
const GALLERY_CELL_M: f32 = 0.8;

/// Draws the preview of `cfg` into the PNG file `out`.
pub fn draw(cfg: &WheelConfig, out: &Path) -> Result<()> {
    let mut cfg = cfg.clone();
    let rows = cfg.terrain.rows;
    cfg.env.num_envs = rows;
    cfg.terrain.initial_level_max = rows - 1;
    let env = VecEnv::new(&cfg, RaySource::Fast);
    let mut levels: Vec<usize> = (0..4).map(|k| k * (rows - 1) / 3).collect();
    levels.dedup();

    let field_px = (cfg.terrain.subfield_size * PX_PER_M) as i32;
    let cell_px = field_px * levels.len() as i32 / GALLERY as i32;
    let width = levels.len() as i32 * (field_px + GAP) + GAP;
    let height = field_px + cell_px + 3 * GAP;
    let fail = draw_failed(out, "preview");
    let root = BitMapBackend::new(out, (width as u32, height as u32)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| fail(&e))?;

    for (k, &level) in levels.iter().enumerate() {
        let origin = (GAP + k as i32 * (field_px + GAP), GAP);
        // Env `level` stands on the first subfield of that level (see `VecEnv::with_terrain`).
        let show_sensors = k + 1 == levels.len();
        draw_subfield(
            &root,
            &env,
            level,
            origin,
            field_px,
            show_sensors,
            cfg.sensors.ground_threshold,
        )
        .map_err(|e| fail(&e))?;
    }

    let mut rng = ChaCha8Rng::seed_from_u64(cfg.env.seed);
    let bodies: Vec<WheeledBody> = (0..GALLERY)
        .map(|_| WheeledBody::sample(&cfg.embodiment, &mut rng))
        .collect();
    let [m_lo, m_hi] = cfg.embodiment.mass;
    let scale = cell_px as f32 / GALLERY_CELL_M;
    for (k, b) in bodies.iter().enumerate() {
        let cx = GAP as f32 + (k as f32 + 0.5) * cell_px as f32;
        let cy = (field_px + 2 * GAP) as f32 + 0.5 * cell_px as f32;
        let shade = ((b.mass.ln() - m_lo.ln()) / (m_hi.ln() - m_lo.ln()).max(1e-6)).clamp(0.0, 1.0);
        let grey = (200.0 - 170.0 * shade) as u8;
        let to_px = |x: f32, y: f32| ((cx + x * scale) as i32, (cy - y * scale) as i32);
        root.draw(&Rectangle::new(
            [
                to_px(-0.5 * GALLERY_CELL_M, 0.5 * GALLERY_CELL_M),
                to_px(0.5 * GALLERY_CELL_M, -0.5 * GALLERY_CELL_M),
            ],
            RGBColor(230, 230, 230).stroke_width(1),
        ))
        .map_err(|e| fail(&e))?;
        draw_body(
            &root,
            b,
            (0.0, 0.0, 0.0),
            &to_px,
            RGBColor(grey, grey, grey),
        )
        .map_err(|e| fail(&e))?;
    }
    root.present().map_err(|e| fail(&e))
}

fn draw_subfield<'a>(
    root: &Area<'a>,
    env: &VecEnv,
    i: usize,
    (ox, oy): (i32, i32),
    field_px: i32,
    show_sensors: bool,
    threshold: f32,
) -> DrawResult<'a> {
    let field: &Subfield = env.subfield(i);
    let size = field.size();
    // A sub-area per subfield clips what reaches past its edges.
    let root = &root
        .clone()
        .shrink((ox, oy), (field_px as u32, field_px as u32));
    let to_px = to_pixels(size, field_px);

    draw_field(root, field, field_px)?;
    let c = 0.5 * size;
    let ring: Vec<(i32, i32)> = (0..=64)
        .map(|k| {
            let a = k as f32 / 64.0 * std::f32::consts::TAU;
            let rad = field.start_radius();
            to_px(c + rad * a.cos(), c + rad * a.sin())
        })
        .collect();
    root.draw(&PathElement::new(
        ring,
        RGBColor(120, 120, 120).stroke_width(1),
    ))?;

    let pose = env.pose(i);
    let goal = env.episode(i).goal;
    let (gx, gy) = to_px(goal.0, goal.1);
    root.draw(&Cross::new((gx, gy), 7, GREEN.stroke_width(3)))?;
    root.draw(&PathElement::new(
        vec![to_px(pose.0, pose.1), (gx, gy)],
        GREEN.mix(0.4).stroke_width(1),
    ))?;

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
        sensors.draw(root, |h| if h > threshold { RED } else { BLUE }, &to_px)?;
    }
    draw_body(root, env.body(i), pose, &to_px, RED)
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
                RGBColor(150, 60, 200).mix(0.6),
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
