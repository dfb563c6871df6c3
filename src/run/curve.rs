//! The learning curve: one titled panel per metric of `metrics.csv` over the iterations, each
//! with its axes (iteration on x, the metric in its unit on y) and tick values, under a title
//! row naming the file with the legend (light: each iteration, dark: a moving average of 25).

use super::metrics::read_columns;
use crate::draw::{canvas, draw_failed, font, legend, Swatch};
use crate::error::Result;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::path::Path;

const W: u32 = 900;
const PANEL_H: u32 = 250;
const TITLE_H: u32 = 34;
/// Iterations in the moving average drawn over each raw series.
const SMOOTH: usize = 25;
const RAW: RGBColor = RGBColor(170, 190, 235);

/// One panel: the `metrics.csv` column it plots, its title and the y axis' label with unit.
#[derive(Clone, Copy, Debug)]
pub struct Panel {
    pub column: &'static str,
    pub title: &'static str,
    pub y: &'static str,
}

/// The panel every run has: the share of ended episodes that succeeded, as the task judges it
/// (`Transition::success`).
pub const SUCCESS_PANEL: Panel = Panel {
    column: "success",
    title: "Success: share of the ended episodes that succeeded (navigation: at the goal; locomotion: no fall)",
    y: "share (0-1)",
};

/// The panel every run has: the mean curriculum level.
pub const LEVEL_PANEL: Panel = Panel {
    column: "level",
    title: "Curriculum level: mean over the iteration's env-steps",
    y: "level",
};

/// The mean of each point's last `window` points (fewer at the start).
fn moving_average(points: &[(f32, f32)], window: usize) -> Vec<(f32, f32)> {
    let mut sum = 0.0;
    points
        .iter()
        .enumerate()
        .map(|(i, &(x, y))| {
            sum += y;
            if i >= window {
                sum -= points[i - window].1;
            }
            (x, sum / (i + 1).min(window) as f32)
        })
        .collect()
}

/// Draws `panels` of `metrics` (x: iteration) into the PNG `out`, top to bottom.
pub fn draw_curve(metrics: &Path, panels: &[Panel], out: &Path) -> Result<()> {
    let fail = draw_failed(out, "learning curve");
    let columns: Vec<&str> = panels.iter().map(|p| p.column).collect();
    let cols = read_columns(metrics, &columns)?;
    let iterations = read_columns(metrics, &["iteration"])?.remove(0);
    let root = canvas(out, (W, TITLE_H + PANEL_H * panels.len() as u32)).map_err(|e| fail(&e))?;
    let (title, body) = root.split_vertically(TITLE_H);
    title
        .draw(&Text::new(
            format!("Learning curve of {}", metrics.display()),
            (12, (TITLE_H / 2) as i32),
            font(17).pos(Pos::new(HPos::Left, VPos::Center)),
        ))
        .map_err(|e| fail(&e))?;
    legend(
        &title,
        (W as i32 - 300, (TITLE_H / 2) as i32),
        &[
            (Swatch::Line(RAW), "each iteration"),
            (Swatch::Line(BLUE), "mean of 25"),
        ],
    )
    .map_err(|e| fail(&e))?;
    let areas = body.split_evenly((panels.len(), 1));
    let x_end = iterations.last().copied().unwrap_or(1.0).max(2.0);
    for ((area, ys), panel) in areas.iter().zip(&cols).zip(panels) {
        let points: Vec<(f32, f32)> = iterations
            .iter()
            .zip(ys)
            .filter(|(_, v)| v.is_finite())
            .map(|(&i, &v)| (i, v))
            .collect();
        let lo = points.iter().map(|p| p.1).fold(f32::INFINITY, f32::min);
        let hi = points.iter().map(|p| p.1).fold(f32::NEG_INFINITY, f32::max);
        let (lo, hi) = match (lo.is_finite(), hi > lo) {
            (false, _) => (0.0, 1.0),
            (true, true) => (lo - 0.05 * (hi - lo), hi + 0.05 * (hi - lo)),
            (true, false) => (lo - 0.5, lo + 0.5),
        };
        let mut chart = ChartBuilder::on(area)
            .caption(panel.title, font(17))
            .margin(10)
            .margin_right(34)
            .x_label_area_size(40)
            .y_label_area_size(70)
            .build_cartesian_2d(0f32..x_end, lo..hi)
            .map_err(|e| fail(&e))?;
        chart
            .configure_mesh()
            .x_desc("iteration")
            .x_label_formatter(&|x| format!("{x:.0}"))
            .y_desc(panel.y)
            .label_style(font(12))
            .axis_desc_style(font(14))
            .light_line_style(RGBColor(238, 238, 238))
            .draw()
            .map_err(|e| fail(&e))?;
        if points.is_empty() {
            continue;
        }
        // One point of the 2-px average per 2 px at most: plotters draws a wide segment whose
        // ends share a pixel column as a spike.
        let average = moving_average(&points, SMOOTH);
        let stride = (average.len() / (W as usize / 2)).max(1);
        let mut smooth: Vec<(f32, f32)> = average.iter().copied().step_by(stride).collect();
        if let (Some(&last), Some(&kept)) = (average.last(), smooth.last()) {
            if last != kept {
                smooth.push(last);
            }
        }
        chart
            .draw_series([
                PathElement::new(points, RAW.stroke_width(1)),
                PathElement::new(smooth, BLUE.stroke_width(2)),
            ])
            .map_err(|e| fail(&e))?;
    }
    root.present().map_err(|e| fail(&e))
}
