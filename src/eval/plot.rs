//! `xnav eval --plot`: a grid of trials from above, one row per robot and one column per trial
//! (each robot's first `PLOTTED`), every policy's path overlaid in its own colour. Each panel
//! names the robot, trial, layout and level, marks the start (open circle), the goal (cross)
//! with its tolerance circle, where each contact began (triangles) and where each policy's
//! trial ended (filled dot: green on success, red not), and lists each policy's outcome. A
//! legend under the grid names the colours and marks.

use super::run::{Path, PLOTTED};
use crate::config::WheelConfig;
use crate::draw::{
    canvas, circle, draw_failed, draw_field, field_grey, field_panel, font, legend, to_pixels,
    Swatch, BOX_COLOUR, CYLINDER_COLOUR, PYRAMID_COLOUR,
};
use crate::error::Result;
use crate::terrain::TerrainGrid;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::sync::Arc;

const PANEL: u32 = 380;
const LEGEND_H: u32 = 92;
const PALETTE: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
    RGBColor(23, 190, 207),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
];

/// The paths that `evaluate` recorded, by policy and robot, and the layouts they ran on.
#[derive(Default)]
pub struct PathPlot {
    grid: Option<Arc<TerrainGrid>>,
    tolerance: f32,
    control_dt: f32,
    policies: Vec<String>,
    robots: Vec<String>,
    /// (policy index, robot index, that robot's first trials).
    paths: Vec<(usize, usize, Vec<Path>)>,
}

fn index_of(names: &mut Vec<String>, name: &str) -> usize {
    names.iter().position(|n| n == name).unwrap_or_else(|| {
        names.push(name.to_string());
        names.len() - 1
    })
}

impl PathPlot {
    /// An empty plot for trials run with `cfg`'s goal tolerance and control period.
    pub fn new(cfg: &WheelConfig) -> Self {
        PathPlot {
            tolerance: cfg.task.goal_tolerance,
            control_dt: cfg.env.control_dt,
            ..PathPlot::default()
        }
    }

    /// Keeps `paths` of `policy` on `robot`, run on `grid`'s layouts.
    pub fn add(&mut self, grid: &Arc<TerrainGrid>, policy: &str, robot: &str, paths: Vec<Path>) {
        self.grid.get_or_insert_with(|| grid.clone());
        let p = index_of(&mut self.policies, policy);
        let r = index_of(&mut self.robots, robot);
        self.paths.push((p, r, paths));
    }

    /// Draws the grid into the PNG `out`.
    pub fn draw(&self, out: &std::path::Path) -> Result<()> {
        let fail = draw_failed(out, "plot");
        let Some(grid) = &self.grid else {
            return Ok(());
        };
        let rows = self.robots.len().max(1);
        let width = PANEL * PLOTTED as u32;
        let root =
            canvas(out, (width, PANEL * rows as u32 + LEGEND_H + 34)).map_err(|e| fail(&e))?;
        let root = root
            .titled(
                "Trials from above: every policy on the same start, goal and layout",
                font(20),
            )
            .map_err(|e| fail(&e))?;
        let (panels, key) = root.split_vertically(PANEL * rows as u32);
        let areas = panels.split_evenly((rows, PLOTTED));
        for (k, area) in areas.iter().enumerate() {
            let (robot, column) = (k / PLOTTED, k % PLOTTED);
            self.draw_panel(area, grid, robot, column)
                .map_err(|e| fail(&e))?;
        }
        self.draw_key(&key).map_err(|e| fail(&e))?;
        root.present().map_err(|e| fail(&e))
    }

    /// The `column`-th trial of `robot` with every policy's path on it.
    fn draw_panel<'a>(
        &self,
        area: &crate::draw::Area<'a>,
        grid: &TerrainGrid,
        robot: usize,
        column: usize,
    ) -> std::result::Result<(), String> {
        let runs: Vec<(usize, &Path)> = self
            .paths
            .iter()
            .filter(|(_, r, _)| *r == robot)
            .filter_map(|(p, _, paths)| paths.get(column).map(|path| (*p, path)))
            .collect();
        let Some(&(_, first)) = runs.first() else {
            return Ok(());
        };
        let field = &grid.subfields[first.result.layout];
        let caption = format!(
            "{}, trial {}: layout {}, level {}",
            self.robots[robot], first.trial, first.result.layout, first.result.level
        );
        let e = |e: DrawingAreaErrorKind<_>| e.to_string();
        let (plot, dims) = field_panel(area, field.size(), &caption).map_err(e)?;
        draw_field(&plot, field, dims).map_err(e)?;
        let to_px = to_pixels(field.size(), dims);
        let (gx, gy) = first.goal;
        let ring = circle((gx, gy), self.tolerance, &to_px);
        plot.draw(&PathElement::new(ring, BLACK.stroke_width(1)))
            .map_err(e)?;
        plot.draw(&Cross::new(to_px(gx, gy), 6, BLACK.stroke_width(2)))
            .map_err(e)?;
        let start = first.points[0];
        plot.draw(&Circle::new(
            to_px(start.0, start.1),
            6,
            BLACK.stroke_width(2),
        ))
        .map_err(e)?;
        for (line, &(p, path)) in runs.iter().enumerate() {
            let colour = PALETTE[p % PALETTE.len()];
            let points: Vec<(i32, i32)> = path.points.iter().map(|&(x, y)| to_px(x, y)).collect();
            plot.draw(&PathElement::new(points, colour.stroke_width(2)))
                .map_err(e)?;
            for &(x, y) in &path.collisions {
                plot.draw(&TriangleMarker::new(to_px(x, y), 5, colour.filled()))
                    .map_err(e)?;
            }
            let end = path.points[path.points.len() - 1];
            let marker = if path.result.success { GREEN } else { RED };
            plot.draw(&Circle::new(to_px(end.0, end.1), 4, marker.filled()))
                .map_err(e)?;
            let r = &path.result;
            let outcome = format!(
                "{}: {}, {:.0} s, {} contact{}",
                self.policies[p],
                r.class.name().replace('_', " "),
                r.steps as f32 * self.control_dt,
                r.collisions,
                if r.collisions == 1 { "" } else { "s" }
            );
            let y = 10 + 16 * line as i32;
            let style = font(12)
                .color(&colour)
                .pos(Pos::new(HPos::Left, VPos::Center));
            let (w, _) = plot.estimate_text_size(&outcome, &style).map_err(e)?;
            plot.draw(&Rectangle::new(
                [(3, y - 8), (8 + w as i32, y + 8)],
                WHITE.mix(0.8).filled(),
            ))
            .map_err(e)?;
            plot.draw(&Text::new(outcome, (6, y), style)).map_err(e)?;
        }
        Ok(())
    }

    /// The legend row: the policies' colours, then the marks.
    fn draw_key<'a>(&self, key: &crate::draw::Area<'a>) -> std::result::Result<(), String> {
        let e = |e: DrawingAreaErrorKind<_>| e.to_string();
        let policies: Vec<(Swatch, &str)> = self
            .policies
            .iter()
            .enumerate()
            .map(|(k, name)| (Swatch::Line(PALETTE[k % PALETTE.len()]), name.as_str()))
            .collect();
        legend(key, (12, 16), &policies).map_err(e)?;
        let tolerance = format!("goal, {} m tolerance", self.tolerance);
        legend(
            key,
            (12, 44),
            &[
                (Swatch::Ring(BLACK), "start"),
                (Swatch::Cross(BLACK), &tolerance),
                (Swatch::Triangle(RGBColor(90, 90, 90)), "a contact begins"),
                (Swatch::Dot(GREEN), "end: success"),
                (Swatch::Dot(RED), "end: failure"),
            ],
        )
        .map_err(e)?;
        legend(
            key,
            (12, 72),
            &[
                (Swatch::Square(field_grey(0.0)), "floor"),
                (
                    Swatch::Square(field_grey(1.0)),
                    "obstacle (darker: higher, 1 m and up)",
                ),
                (Swatch::Square(BOX_COLOUR), "box"),
                (Swatch::Square(PYRAMID_COLOUR), "pyramid"),
                (Swatch::Square(CYLINDER_COLOUR), "cylinder"),
            ],
        )
        .map_err(e)
    }
}
