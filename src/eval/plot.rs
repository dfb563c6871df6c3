//! `xnav eval --plot`: a grid of trials from above, one row per robot and one column per trial
//! (each robot's first `PLOTTED`), every policy's path overlaid in its own colour. Each panel
//! names the robot, trial, layout and level, marks the start (open circle), the goal (cross)
//! with its tolerance circle, where each contact began (triangles) and where each policy's
//! trial ended (filled dot: green on success, red not), and lists each policy's outcome. A
//! legend under the grid names the colours and marks. Wheeled layouts are drawn in grey with
//! each obstacle's outline, the quadrupeds' hard terrains in colour by height, with a scale.

use super::run::{Path, PLOTTED};
use crate::config::WheelConfig;
use crate::draw::{
    canvas, circle, colour_scale, draw_failed, draw_field, draw_heights, draw_obstacles,
    field_grey, field_panel, font, heat, legend, to_pixels, Swatch, BOX_COLOUR, CYLINDER_COLOUR,
    PYRAMID_COLOUR,
};
use crate::error::Result;
use crate::terrain::{HardGrid, TerrainGrid};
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

/// The layouts a robot's trials ran on.
#[derive(Clone)]
pub enum Layouts {
    Wheeled(Arc<TerrainGrid>),
    Legged(Arc<HardGrid>),
}

/// The paths that `evaluate` and `evaluate_legs` recorded, by policy and robot, and the
/// layouts they ran on.
#[derive(Default)]
pub struct PathPlot {
    /// By robot index.
    layouts: Vec<Layouts>,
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

    /// Keeps `paths` of `policy` on `robot`, run on `layouts`.
    pub fn add(&mut self, layouts: Layouts, policy: &str, robot: &str, paths: Vec<Path>) {
        let p = index_of(&mut self.policies, policy);
        let r = index_of(&mut self.robots, robot);
        if r == self.layouts.len() {
            self.layouts.push(layouts);
        }
        self.paths.push((p, r, paths));
    }

    /// The range of the ground heights of the hard-terrain layouts that panels show, m.
    fn height_range(&self) -> Option<(f32, f32)> {
        let heights = self
            .paths
            .iter()
            .flat_map(|(_, r, paths)| match &self.layouts[*r] {
                Layouts::Legged(grid) => paths
                    .iter()
                    .flat_map(|p| grid.fields[p.result.layout].raster.height.iter().copied())
                    .collect(),
                Layouts::Wheeled(_) => Vec::new(),
            });
        let (lo, hi) = heights.fold((f32::INFINITY, f32::NEG_INFINITY), |(lo, hi), h| {
            (lo.min(h), hi.max(h))
        });
        (lo <= hi).then_some((lo, hi.max(lo + 1e-3)))
    }

    /// Draws the grid into the PNG `out`.
    pub fn draw(&self, out: &std::path::Path) -> Result<()> {
        let fail = draw_failed(out, "plot");
        if self.layouts.is_empty() {
            return Ok(());
        }
        let heights = self.height_range();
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
            self.draw_panel(area, robot, column, heights)
                .map_err(|e| fail(&e))?;
        }
        self.draw_key(&key, heights).map_err(|e| fail(&e))?;
        root.present().map_err(|e| fail(&e))
    }

    /// The `column`-th trial of `robot` with every policy's path on it; hard terrains in
    /// `heat` over `heights`.
    fn draw_panel<'a>(
        &self,
        area: &crate::draw::Area<'a>,
        robot: usize,
        column: usize,
        heights: Option<(f32, f32)>,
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
        let (layout, level) = (first.result.layout, first.result.level);
        let head = format!(
            "{}, trial {}: layout {layout}",
            self.robots[robot], first.trial
        );
        let e = |e: DrawingAreaErrorKind<_>| e.to_string();
        let (plot, size) = match &self.layouts[robot] {
            Layouts::Wheeled(grid) => {
                let field = &grid.subfields[layout];
                let caption = format!("{head}, level {level}");
                let (plot, dims) = field_panel(area, field.size(), &caption).map_err(e)?;
                draw_field(&plot, field, dims).map_err(e)?;
                (plot, (field.size(), dims))
            }
            Layouts::Legged(grid) => {
                let field = &grid.fields[layout];
                let r = &field.raster;
                let caption = format!("{head}, {} level {level}", field.kind.name());
                let (plot, dims) = field_panel(area, r.size(), &caption).map_err(e)?;
                let (lo, hi) = heights.unwrap_or((0.0, 1.0));
                draw_heights(&plot, r, dims, |h| heat((h - lo) / (hi - lo))).map_err(e)?;
                draw_obstacles(&plot, &field.obstacles, &to_pixels(r.size(), dims)).map_err(e)?;
                (plot, (r.size(), dims))
            }
        };
        let to_px = to_pixels(size.0, size.1);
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

    /// The legend rows: the policies' colours, the marks, then the grounds (with a scale of
    /// `heights` where hard terrains were drawn).
    fn draw_key<'a>(
        &self,
        key: &crate::draw::Area<'a>,
        heights: Option<(f32, f32)>,
    ) -> std::result::Result<(), String> {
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
        if let Some(range) = heights {
            let x = key.dim_in_pixel().0 as i32 - 150;
            colour_scale(key, (x, 24), (16, 60), range, "m", "ground height", heat).map_err(e)?;
        }
        if !self
            .layouts
            .iter()
            .any(|l| matches!(l, Layouts::Wheeled(_)))
        {
            return Ok(());
        }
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
