//! The geodesic shortest path ℓ of SPL (Anderson et al. 2018): the shortest path from start to
//! goal on the obstacle raster inflated by the robot's radius. A* on the grid finds the
//! corridor; pulling the path taut (each waypoint joined to the farthest one it sees) turns
//! it into an any-angle path, so that in free space ℓ is exactly the straight line.

use crate::terrain::grid_astar;
use crate::terrain::Raster;

/// The length of the polyline through `points`, m.
pub fn route_length(points: &[(f32, f32)]) -> f32 {
    points
        .windows(2)
        .map(|s| (s[1].0 - s[0].0).hypot(s[1].1 - s[0].1))
        .sum()
}

/// The free cells of `raster` for a robot of `radius`.
pub struct FreeMap<'a> {
    raster: &'a Raster,
    radius: f32,
    edge: f32,
}

impl<'a> FreeMap<'a> {
    pub fn new(raster: &'a Raster, radius: f32) -> Self {
        FreeMap {
            raster,
            radius,
            edge: 0.0,
        }
    }

    /// The same map, where cells whose centres lie nearer the raster's edge than `margin` are
    /// not free either (a route that keeps the body on its subfield).
    pub fn off_edges(self, margin: f32) -> Self {
        FreeMap {
            edge: margin,
            ..self
        }
    }

    /// The centre of cell `c`.
    fn centre(&self, c: usize) -> (f32, f32) {
        let r = self.raster;
        (
            ((c % r.n) as f32 + 0.5) * r.cell,
            ((c / r.n) as f32 + 0.5) * r.cell,
        )
    }

    fn free(&self, c: usize) -> bool {
        let (x, y) = self.centre(c);
        let size = self.raster.size();
        self.raster.clearance(c) > self.radius && x.min(y).min(size - x).min(size - y) >= self.edge
    }

    /// Whether the straight segment from `a` to `b` stays on free cells (the cells holding `a`
    /// and `b` themselves excepted, so a start or goal at the margin still has a path).
    pub fn sees(&self, a: (f32, f32), b: (f32, f32)) -> bool {
        let (ca, cb) = (self.raster.cell_of(a.0, a.1), self.raster.cell_of(b.0, b.1));
        let len = (b.0 - a.0).hypot(b.1 - a.1);
        let steps = (len / (0.25 * self.raster.cell)).ceil().max(1.0) as usize;
        (0..=steps).all(|k| {
            let t = k as f32 / steps as f32;
            match self
                .raster
                .cell_of(a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1))
            {
                Some(c) => {
                    c == ca.unwrap_or(usize::MAX) || c == cb.unwrap_or(usize::MAX) || self.free(c)
                }
                None => false,
            }
        })
    }

    /// Length of the shortest path from `start` to `goal`, m, or `None` when none exists.
    pub fn shortest_path(&self, start: (f32, f32), goal: (f32, f32)) -> Option<f32> {
        Some(route_length(&self.shortest_route(start, goal)?))
    }

    /// The shortest path from `start` to `goal` as its taut waypoints, `start` first and `goal`
    /// last, each in sight of the next; `None` when none exists.
    pub fn shortest_route(&self, start: (f32, f32), goal: (f32, f32)) -> Option<Vec<(f32, f32)>> {
        if self.sees(start, goal) {
            return Some(vec![start, goal]);
        }
        let r = self.raster;
        let n = r.n;
        let (s, g) = (r.cell_of(start.0, start.1)?, r.cell_of(goal.0, goal.1)?);
        let cells = grid_astar(n, n, s, g, |c| self.free(c).then_some(1))?;
        let mut points: Vec<(f32, f32)> = Vec::with_capacity(cells.len() + 2);
        points.push(start);
        points.extend(
            cells[1..cells.len().saturating_sub(1)]
                .iter()
                .map(|&c| self.centre(c)),
        );
        points.push(goal);
        Some(self.taut(&points))
    }

    /// `points` pulled taut: from each kept point, jump to the farthest point in sight.
    fn taut(&self, points: &[(f32, f32)]) -> Vec<(f32, f32)> {
        let mut kept = vec![points[0]];
        let mut i = 0;
        while i + 1 < points.len() {
            let mut j = points.len() - 1;
            while j > i + 1 && !self.sees(points[i], points[j]) {
                j -= 1;
            }
            kept.push(points[j]);
            i = j;
        }
        kept
    }
}
