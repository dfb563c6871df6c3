//! The learning curve: one panel per metric of `metrics.csv` over the iterations (light: each
//! iteration, dark: a moving average of 25), each scaled to its own range, with grey lines at
//! quarters of it. The picture has no text (the build has no fonts); the provenance file names
//! the panels and their ranges.

use super::metrics::read_columns;
use crate::draw::draw_failed;
use crate::error::Result;
use plotters::prelude::*;
use std::path::Path;

const W: u32 = 900;
const PANEL_H: u32 = 220;
/// Iterations in the moving average drawn over each raw series.
const SMOOTH: usize = 25;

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

/// Draws the columns `panels` of `metrics` (x: iteration) into the PNG `out`, top to bottom.
pub fn draw_curve(metrics: &Path, panels: &[&str], out: &Path) -> Result<()> {
    let fail = draw_failed(out, "learning curve");
    let cols = read_columns(metrics, panels)?;
    let root = BitMapBackend::new(out, (W, PANEL_H * panels.len() as u32)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| fail(&e))?;
    let areas = root.split_evenly((panels.len(), 1));
    for (area, ys) in areas.iter().zip(&cols) {
        let finite: Vec<f32> = ys.iter().copied().filter(|v| v.is_finite()).collect();
        if finite.is_empty() {
            continue;
        }
        let lo = finite.iter().copied().fold(f32::INFINITY, f32::min);
        let hi = finite.iter().copied().fold(f32::NEG_INFINITY, f32::max);
        let hi = if hi > lo { hi } else { lo + 1.0 };
        let mut chart = ChartBuilder::on(area)
            .margin(12)
            .build_cartesian_2d(0f32..ys.len().max(2) as f32, lo..hi)
            .map_err(|e| fail(&e))?;
        let x_end = ys.len().max(2) as f32;
        for k in 0..=4 {
            let y = lo + (hi - lo) * k as f32 / 4.0;
            chart
                .draw_series(std::iter::once(PathElement::new(
                    vec![(0.0, y), (x_end, y)],
                    RGBColor(210, 210, 210),
                )))
                .map_err(|e| fail(&e))?;
        }
        let points = ys
            .iter()
            .enumerate()
            .filter(|(_, v)| v.is_finite())
            .map(|(i, &v)| (i as f32, v))
            .collect::<Vec<_>>();
        let smooth = moving_average(&points, SMOOTH);
        chart
            .draw_series([
                PathElement::new(points, RGBColor(170, 190, 235).stroke_width(1)),
                PathElement::new(smooth, BLUE.stroke_width(2)),
            ])
            .map_err(|e| fail(&e))?;
    }
    root.present().map_err(|e| fail(&e))
}
