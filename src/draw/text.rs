//! Words on the pictures: DejaVu Sans compiled into the binary (so a fresh machine needs no
//! system font), registered with plotters' ab_glyph renderer as "sans-serif", a legend row and
//! a colour scale.

use super::{Area, DrawResult};
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::sync::Once;

/// DejaVu Sans 2.37 (Bitstream Vera licence: `assets/fonts/LICENSE-DejaVu.txt`).
const DEJAVU_SANS: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans.ttf");

/// Registers the embedded font; every picture calls it (through `canvas`) before drawing text.
pub fn register_font() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        // Were the bytes not a font, the first text drawn would fail with "font unavailable",
        // as an error of that picture; the test below parses them.
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, DEJAVU_SANS);
    });
}

/// The embedded sans-serif font at `size` pixels, black.
pub fn font(size: u32) -> TextStyle<'static> {
    ("sans-serif", size).into_font().color(&BLACK)
}

/// The little picture in front of a legend entry's label.
#[derive(Clone, Copy)]
pub enum Swatch {
    Line(RGBColor),
    Dot(RGBColor),
    Ring(RGBColor),
    Cross(RGBColor),
    Square(RGBColor),
    Triangle(RGBColor),
}

/// Draws `entries` left to right from `(x, y)` (the row's vertical centre), each its swatch and
/// label; returns the x where the row ends.
pub fn legend<'a>(
    area: &Area<'a>,
    (x, y): (i32, i32),
    entries: &[(Swatch, &str)],
) -> DrawResult<'a> {
    let style = font(14);
    let mut x = x;
    for &(swatch, label) in entries {
        match swatch {
            Swatch::Line(c) => area.draw(&PathElement::new(
                vec![(x, y), (x + 22, y)],
                c.stroke_width(3),
            ))?,
            Swatch::Dot(c) => area.draw(&Circle::new((x + 11, y), 5, c.filled()))?,
            Swatch::Ring(c) => area.draw(&Circle::new((x + 11, y), 5, c.stroke_width(2)))?,
            Swatch::Cross(c) => area.draw(&Cross::new((x + 11, y), 5, c.stroke_width(2)))?,
            Swatch::Square(c) => {
                area.draw(&Rectangle::new(
                    [(x + 5, y - 6), (x + 17, y + 6)],
                    c.filled(),
                ))?;
                area.draw(&Rectangle::new([(x + 5, y - 6), (x + 17, y + 6)], BLACK))?
            }
            Swatch::Triangle(c) => area.draw(&TriangleMarker::new((x + 11, y), 5, c.filled()))?,
        }
        let label_style = style.pos(Pos::new(HPos::Left, VPos::Center));
        area.draw(&Text::new(label.to_string(), (x + 28, y), label_style))?;
        let (w, _) = area.estimate_text_size(label, &style)?;
        x += 28 + w as i32 + 18;
    }
    Ok(())
}

/// A vertical colour scale in the rectangle at `(x, y)`, `w` × `h` pixels: `colour(t)` from
/// t = 0 (bottom, value `lo`) to 1 (top, `hi`), with five ticks labelled in `unit` and the
/// scale's `title` above it.
#[allow(clippy::too_many_arguments)]
pub fn colour_scale<'a>(
    area: &Area<'a>,
    (x, y): (i32, i32),
    (w, h): (i32, i32),
    (lo, hi): (f32, f32),
    unit: &str,
    title: &str,
    colour: impl Fn(f32) -> RGBColor,
) -> DrawResult<'a> {
    for row in 0..h {
        let t = 1.0 - row as f32 / (h - 1).max(1) as f32;
        area.draw(&PathElement::new(
            vec![(x, y + row), (x + w, y + row)],
            colour(t),
        ))?;
    }
    area.draw(&Rectangle::new(
        [(x, y), (x + w, y + h)],
        BLACK.stroke_width(1),
    ))?;
    let tick_style = font(12).pos(Pos::new(HPos::Left, VPos::Center));
    for k in 0..=4 {
        let t = k as f32 / 4.0;
        let py = y + ((1.0 - t) * (h - 1) as f32) as i32;
        area.draw(&PathElement::new(vec![(x + w, py), (x + w + 4, py)], BLACK))?;
        let value = lo + t * (hi - lo);
        area.draw(&Text::new(
            format!("{value:.2} {unit}"),
            (x + w + 7, py),
            tick_style.clone(),
        ))?;
    }
    area.draw(&Text::new(
        title.to_string(),
        (x, y - 16),
        font(13).pos(Pos::new(HPos::Left, VPos::Center)),
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_embedded_font_parses_and_measures_text() {
        assert!(plotters::style::register_font("probe", FontStyle::Normal, DEJAVU_SANS).is_ok());
        register_font();
        let (w, h) = font(14)
            .font
            .box_size("iteration")
            .expect("a laid-out word");
        assert!(w > 40 && h > 8, "{w} x {h} px");
    }
}
