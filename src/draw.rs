//! Drawing on the PNG pictures (`xnav preview`, `xnav eval --plot`): a subfield from above, its
//! obstacles, and bodies' footprints.

use crate::embodiment::{WheeledBody, WheeledShape};
use crate::error::Error;
use crate::terrain::{Obstacle, ObstacleShape, Raster, Subfield};
use plotters::prelude::*;
use std::fmt::Display;
use std::path::Path;

pub type Area<'a> = DrawingArea<BitMapBackend<'a>, plotters::coord::Shift>;
pub type DrawResult<'a> =
    std::result::Result<(), DrawingAreaErrorKind<<BitMapBackend<'a> as DrawingBackend>::ErrorType>>;

/// The error for a picture (`what`: "preview", "plot", ...) that could not be drawn into `out`.
pub fn draw_failed<'p>(out: &'p Path, what: &'p str) -> impl Fn(&dyn Display) -> Error + 'p {
    move |e| Error::Output {
        file: out.to_path_buf(),
        message: format!("cannot draw the {what}: {e}"),
    }
}

/// Maps subfield coordinates of a field of edge `size` drawn `field_px` wide onto pixels.
pub fn to_pixels(size: f32, field_px: i32) -> impl Fn(f32, f32) -> (i32, i32) + Copy {
    let s = field_px as f32 / size;
    move |x: f32, y: f32| ((x * s) as i32, ((size - y) * s) as i32)
}

/// The height raster in grey, a frame, and every obstacle's outline, filling `root`.
pub fn draw_field<'a>(root: &Area<'a>, field: &Subfield, field_px: i32) -> DrawResult<'a> {
    draw_heights(root, &field.raster, field_px, |h| {
        let g = (245.0 - 150.0 * h.min(1.0)) as u8;
        RGBColor(g, g, g)
    })?;
    draw_obstacles(root, &field.obstacles, &to_pixels(field.size(), field_px))
}

/// Each pixel of a `field_px` square in `colour(height)` of the raster under it, and a frame.
pub fn draw_heights<'a>(
    root: &Area<'a>,
    raster: &Raster,
    field_px: i32,
    colour: impl Fn(f32) -> RGBColor,
) -> DrawResult<'a> {
    let size = raster.size();
    let s = field_px as f32 / size;
    for py in 0..field_px {
        for px in 0..field_px {
            let (x, y) = ((px as f32 + 0.5) / s, size - (py as f32 + 0.5) / s);
            root.draw_pixel((px, py), &colour(raster.height_at(x, y)))?;
        }
    }
    root.draw(&Rectangle::new(
        [(0, 0), (field_px - 1, field_px - 1)],
        BLACK.stroke_width(1),
    ))
}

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
        ObstacleShape::Box { hx, hy } => {
            root.draw(&PathElement::new(corners(hx, hy), BLUE.stroke_width(2)))
        }
        ObstacleShape::Pyramid { hx, hy } => {
            let ring = corners(hx, hy);
            root.draw(&PathElement::new(
                ring.clone(),
                RGBColor(240, 140, 0).stroke_width(2),
            ))?;
            let apex = to_px(o.x, o.y);
            for p in &ring[..4] {
                root.draw(&PathElement::new(
                    vec![*p, apex],
                    RGBColor(240, 140, 0).stroke_width(1),
                ))?;
            }
            Ok(())
        }
        ObstacleShape::Cylinder { radius } => {
            let ring: Vec<(i32, i32)> = (0..=32)
                .map(|k| {
                    let a = k as f32 / 32.0 * std::f32::consts::TAU;
                    to_px(o.x + radius * a.cos(), o.y + radius * a.sin())
                })
                .collect();
            root.draw(&PathElement::new(
                ring,
                RGBColor(0, 150, 60).stroke_width(2),
            ))
        }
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
        WheeledShape::Cylinder => (0..32)
            .map(|k| {
                let a = k as f32 / 32.0 * std::f32::consts::TAU;
                at(0.5 * b.length * a.cos(), 0.5 * b.length * a.sin())
            })
            .collect(),
    };
    root.draw(&Polygon::new(outline, colour.mix(0.8).filled()))?;
    root.draw(&PathElement::new(
        vec![at(0.0, 0.0), at(0.5 * b.length + 0.1, 0.0)],
        BLACK.stroke_width(2),
    ))
}
