//! Drawing on the PNG pictures (`xnav preview`, `xnav eval --plot`, the learning curves): the
//! canvas with its embedded font, a subfield from above in metre axes, its obstacles, and
//! bodies' footprints.

mod text;

pub use text::{colour_scale, font, legend, Swatch};

use crate::embodiment::{WheeledBody, WheeledShape};
use crate::error::Error;
use crate::terrain::{Obstacle, ObstacleShape, Raster, Subfield};
use plotters::prelude::*;
use std::fmt::Display;
use std::path::Path;

pub type Area<'a> = DrawingArea<BitMapBackend<'a>, plotters::coord::Shift>;
/// What drawing on a bitmap can fail with.
pub type DrawError<'a> = DrawingAreaErrorKind<<BitMapBackend<'a> as DrawingBackend>::ErrorType>;
pub type DrawResult<'a> = std::result::Result<(), DrawError<'a>>;

/// The error for a picture (`what`: "preview", "plot", ...) that could not be drawn into `out`.
pub fn draw_failed<'p>(out: &'p Path, what: &'p str) -> impl Fn(&dyn Display) -> Error + 'p {
    move |e| Error::Output {
        file: out.to_path_buf(),
        message: format!("cannot draw the {what}: {e}"),
    }
}

/// A white `w` × `h` PNG canvas at `out`, with the embedded font registered.
pub fn canvas(out: &Path, (w, h): (u32, u32)) -> std::result::Result<Area<'_>, String> {
    text::register_font();
    let root = BitMapBackend::new(out, (w, h)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    Ok(root)
}

/// A field of edge `size` m in `area`: `caption` above, x and y axes in metres below and left;
/// returns the plotting area (pixels from its top-left corner, drawing clipped to it) and its
/// width and height in pixels, for `to_pixels`.
pub fn field_panel<'a>(
    area: &Area<'a>,
    size: f32,
    caption: &str,
) -> std::result::Result<(Area<'a>, (i32, i32)), DrawError<'a>> {
    // A caption wider than the panel is set smaller rather than cut off.
    let fits = area
        .estimate_text_size(caption, &font(15))
        .is_ok_and(|(w, _)| w + 8 <= area.dim_in_pixel().0);
    let mut chart = ChartBuilder::on(area)
        .caption(caption, font(if fits { 15 } else { 12 }))
        .margin(4)
        .margin_right(24)
        .x_label_area_size(34)
        .y_label_area_size(40)
        .build_cartesian_2d(0f32..size, 0f32..size)?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc("x (m)")
        .y_desc("y (m)")
        .x_labels(5)
        .y_labels(5)
        .label_style(font(12))
        .axis_desc_style(font(13))
        .draw()?;
    let plot = chart.plotting_area().strip_coord_spec();
    let (w, h) = plot.dim_in_pixel();
    Ok((plot, (w as i32, h as i32)))
}

/// Maps subfield coordinates of a field of edge `size` drawn `(w, h)` pixels onto pixels.
pub fn to_pixels(size: f32, (w, h): (i32, i32)) -> impl Fn(f32, f32) -> (i32, i32) + Copy {
    let (sx, sy) = (w as f32 / size, h as f32 / size);
    move |x: f32, y: f32| ((x * sx) as i32, ((size - y) * sy) as i32)
}

/// The grey of a wheeled subfield's height `h` m: white floor, darker up to 1 m and above.
pub fn field_grey(h: f32) -> RGBColor {
    let g = (245.0 - 150.0 * h.clamp(0.0, 1.0)) as u8;
    RGBColor(g, g, g)
}

/// The colour of a share `t` of a height range, blue (low) through green to red (high): the
/// quadrupeds' hard terrains.
pub fn heat(t: f32) -> RGBColor {
    let t = t.clamp(0.0, 1.0);
    let (r, g, b) = if t < 0.5 {
        (0.0, 2.0 * t, 1.0 - 2.0 * t)
    } else {
        (2.0 * t - 1.0, 2.0 - 2.0 * t, 0.0)
    };
    let mix = |c: f32| (90.0 + 150.0 * c) as u8;
    RGBColor(mix(r), mix(g), mix(b))
}

/// The height raster in grey, a frame, and every obstacle's outline, filling `root`.
pub fn draw_field<'a>(root: &Area<'a>, field: &Subfield, dims: (i32, i32)) -> DrawResult<'a> {
    draw_heights(root, &field.raster, dims, field_grey)?;
    draw_obstacles(root, &field.obstacles, &to_pixels(field.size(), dims))
}

/// Each pixel of a `(w, h)` rectangle in `colour(height)` of the raster under it, and a frame.
pub fn draw_heights<'a>(
    root: &Area<'a>,
    raster: &Raster,
    (w, h): (i32, i32),
    colour: impl Fn(f32) -> RGBColor,
) -> DrawResult<'a> {
    let size = raster.size();
    let (sx, sy) = (w as f32 / size, h as f32 / size);
    for py in 0..h {
        for px in 0..w {
            let (x, y) = ((px as f32 + 0.5) / sx, size - (py as f32 + 0.5) / sy);
            root.draw_pixel((px, py), &colour(raster.height_at(x, y)))?;
        }
    }
    root.draw(&Rectangle::new(
        [(0, 0), (w - 1, h - 1)],
        BLACK.stroke_width(1),
    ))
}

/// The pixels of a closed circle of `radius` m around `(x, y)`, in 48 segments.
pub fn circle(
    (x, y): (f32, f32),
    radius: f32,
    to_px: &impl Fn(f32, f32) -> (i32, i32),
) -> Vec<(i32, i32)> {
    (0..=48)
        .map(|k| {
            let a = k as f32 / 48.0 * std::f32::consts::TAU;
            to_px(x + radius * a.cos(), y + radius * a.sin())
        })
        .collect()
}

/// The outline colours of the obstacles' shapes.
pub const BOX_COLOUR: RGBColor = BLUE;
pub const PYRAMID_COLOUR: RGBColor = RGBColor(240, 140, 0);
pub const CYLINDER_COLOUR: RGBColor = RGBColor(0, 150, 60);

/// Each obstacle's outline in its shape's colour: boxes blue, pyramids orange, cylinders green.
pub fn draw_obstacles<'a>(
    root: &Area<'a>,
    obstacles: &[Obstacle],
    to_px: &impl Fn(f32, f32) -> (i32, i32),
) -> DrawResult<'a> {
    for o in obstacles {
        draw_obstacle(root, o, to_px)?;
    }
    Ok(())
}

fn draw_obstacle<'a>(
    root: &Area<'a>,
    o: &Obstacle,
    to_px: &impl Fn(f32, f32) -> (i32, i32),
) -> DrawResult<'a> {
    let (s, c) = o.yaw.sin_cos();
    let corners = |hx: f32, hy: f32| -> Vec<(i32, i32)> {
        [(-hx, -hy), (hx, -hy), (hx, hy), (-hx, hy), (-hx, -hy)]
            .iter()
            .map(|&(u, v)| to_px(o.x + c * u - s * v, o.y + s * u + c * v))
            .collect()
    };
    match o.shape {
        ObstacleShape::Box { hx, hy } => root.draw(&PathElement::new(
            corners(hx, hy),
            BOX_COLOUR.stroke_width(2),
        )),
        ObstacleShape::Pyramid { hx, hy } => {
            let ring = corners(hx, hy);
            root.draw(&PathElement::new(
                ring.clone(),
                PYRAMID_COLOUR.stroke_width(2),
            ))?;
            let apex = to_px(o.x, o.y);
            for p in &ring[..4] {
                root.draw(&PathElement::new(
                    vec![*p, apex],
                    PYRAMID_COLOUR.stroke_width(1),
                ))?;
            }
            Ok(())
        }
        ObstacleShape::Cylinder { radius } => root.draw(&PathElement::new(
            circle((o.x, o.y), radius, to_px),
            CYLINDER_COLOUR.stroke_width(2),
        )),
    }
}

/// A body's footprint at `(x, y, yaw)`, filled with `colour`, with a heading tick.
pub fn draw_body<'a>(
    root: &Area<'a>,
    b: &WheeledBody,
    (x, y, yaw): (f32, f32, f32),
    to_px: &impl Fn(f32, f32) -> (i32, i32),
    colour: RGBColor,
) -> DrawResult<'a> {
    let (s, c) = yaw.sin_cos();
    let at = |u: f32, v: f32| to_px(x + c * u - s * v, y + s * u + c * v);
    let outline: Vec<(i32, i32)> = match b.shape {
        WheeledShape::Box => {
            let (hx, hy) = (0.5 * b.length, 0.5 * b.width);
            vec![at(-hx, -hy), at(hx, -hy), at(hx, hy), at(-hx, hy)]
        }
        WheeledShape::Cylinder => circle((x, y), 0.5 * b.length, to_px),
    };
    root.draw(&Polygon::new(outline, colour.mix(0.8).filled()))?;
    root.draw(&PathElement::new(
        vec![at(0.0, 0.0), at(0.5 * b.length + 0.1, 0.0)],
        BLACK.stroke_width(2),
    ))
}
