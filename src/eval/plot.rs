//! `xnav eval --plot`: the first layout from above with a few trials' paths, each start (open
//! circle), goal (cross) and where the trial ended (filled dot: green on success, red not),
//! one colour per robot.

use super::run::Path;
use crate::draw::{draw_failed, draw_field, to_pixels};
use crate::error::Result;
use crate::terrain::Subfield;
use plotters::prelude::*;

const PX: i32 = 700;
const PALETTE: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
    RGBColor(23, 190, 207),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
];

/// Draws `paths` (one list per robot) on `field` into the PNG `out`.
pub fn draw(field: &Subfield, paths: &[Vec<Path>], out: &std::path::Path) -> Result<()> {
    let fail = draw_failed(out, "plot");
    let root = BitMapBackend::new(out, (PX as u32, PX as u32)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| fail(&e))?;
    draw_field(&root, field, PX).map_err(|e| fail(&e))?;
    let to_px = to_pixels(field.size(), PX);
    for (k, robot) in paths.iter().enumerate() {
        let colour = PALETTE[k % PALETTE.len()];
        for p in robot {
            let line: Vec<(i32, i32)> = p.points.iter().map(|&(x, y)| to_px(x, y)).collect();
            root.draw(&PathElement::new(line, colour.stroke_width(2)))
                .map_err(|e| fail(&e))?;
            let start = to_px(p.points[0].0, p.points[0].1);
            root.draw(&Circle::new(start, 5, colour.stroke_width(2)))
                .map_err(|e| fail(&e))?;
            root.draw(&Cross::new(
                to_px(p.goal.0, p.goal.1),
                6,
                BLACK.stroke_width(2),
            ))
            .map_err(|e| fail(&e))?;
            let end = p.points[p.points.len() - 1];
            let marker = if p.success { GREEN } else { RED };
            root.draw(&Circle::new(to_px(end.0, end.1), 4, marker.filled()))
                .map_err(|e| fail(&e))?;
        }
    }
    root.present().map_err(|e| fail(&e))
}
