//! The DWA's local obstacle map: a grid in its odometry frame that ray endpoints mark and ray
//! segments clear, as move_base's costmap does with a laser scan.

use crate::terrain::{grid_astar, squared_edt};

/// Edge of the square the map covers around the first pose, m: a subfield's diagonal fits.
const EXTENT: f32 = 30.0;

pub struct Costmap {
    cell: f32,
    n: usize,
    occupied: Vec<bool>,
}

impl Costmap {
    pub fn new(cell: f32) -> Self {
        let n = (EXTENT / cell).ceil() as usize;
        Costmap {
            cell,
            n,
            occupied: vec![false; n * n],
        }
    }

    fn index(&self, x: f32, y: f32) -> Option<usize> {
        let half = 0.5 * EXTENT;
        let (i, j) = ((x + half) / self.cell, (y + half) / self.cell);
        let n = self.n as f32;
        (i >= 0.0 && j >= 0.0 && i < n && j < n).then(|| j as usize * self.n + i as usize)
    }

    /// One ray from `origin` along the unit `dir`: the cells before `length` are free; its end
    /// is an obstacle when `hit`.
    pub fn ray(&mut self, origin: (f32, f32), dir: (f32, f32), length: f32, hit: bool) {
        let step = 0.5 * self.cell;
        let mut t = 0.0;
        while t < length - self.cell {
            if let Some(c) = self.index(origin.0 + t * dir.0, origin.1 + t * dir.1) {
                self.occupied[c] = false;
            }
            t += step;
        }
        if hit {
            if let Some(c) = self.index(origin.0 + length * dir.0, origin.1 + length * dir.1) {
                self.occupied[c] = true;
            }
        }
    }

    /// The centres of the obstacle cells within `range` of `(x, y)`, appended to `out`.
    pub fn obstacles_near(&self, (x, y): (f32, f32), range: f32, out: &mut Vec<(f32, f32)>) {
        let half = 0.5 * EXTENT;
        let k = (range / self.cell).ceil() as isize;
        let (ci, cj) = (
            ((x + half) / self.cell) as isize,
            ((y + half) / self.cell) as isize,
        );
        for j in (cj - k).max(0)..=(cj + k).min(self.n as isize - 1) {
            for i in (ci - k).max(0)..=(ci + k).min(self.n as isize - 1) {
                if self.occupied[j as usize * self.n + i as usize] {
                    let p = (
                        (i as f32 + 0.5) * self.cell - half,
                        (j as f32 + 0.5) * self.cell - half,
                    );
                    if (p.0 - x).hypot(p.1 - y) <= range {
                        out.push(p);
                    }
                }
            }
        }
    }

    /// A shortest path from `from` to `to` on the map within `window` metres of `from`, unseen
    /// cells taken as free (move_base's global planner on its costmap): A* on the 8-connected
    /// cells of that window (`grid_astar`), where cells nearer an obstacle than `lethal` (the robot's inscribed
    /// radius) are blocked and cells nearer than `inflated` (its circumscribed radius) cost
    /// ten times as much, so routes keep clear wherever they can. The waypoints run from
    /// `from` to `to`; `None` when no path exists in the window.
    pub fn global_path(
        &self,
        from: (f32, f32),
        to: (f32, f32),
        lethal: f32,
        inflated: f32,
        window: f32,
    ) -> Option<Vec<(f32, f32)>> {
        let half = 0.5 * EXTENT;
        let k = (window / self.cell).ceil() as isize;
        let cell_of = |p: (f32, f32)| {
            (
                ((p.0 + half) / self.cell) as isize,
                ((p.1 + half) / self.cell) as isize,
            )
        };
        let (ci, cj) = cell_of(from);
        let (i0, j0) = ((ci - k).max(0), (cj - k).max(0));
        let (i1, j1) = (
            (ci + k).min(self.n as isize - 1),
            (cj + k).min(self.n as isize - 1),
        );
        let (w, h) = ((i1 - i0 + 1) as usize, (j1 - j0 + 1) as usize);
        let occupied: Vec<bool> = (0..w * h)
            .map(|c| self.occupied[(j0 as usize + c / w) * self.n + i0 as usize + c % w])
            .collect();
        let d2 = squared_edt(&occupied, w, h);
        let (lethal, inflated) = ((lethal / self.cell).powi(2), (inflated / self.cell).powi(2));
        let local = |(i, j): (isize, isize)| -> Option<usize> {
            (i >= i0 && i <= i1 && j >= j0 && j <= j1)
                .then(|| (j - j0) as usize * w + (i - i0) as usize)
        };
        let start = local((ci, cj))?;
        // A goal outside the window is approached through the window cell nearest to it.
        let (gi, gj) = cell_of(to);
        let goal = local((gi.clamp(i0, i1), gj.clamp(j0, j1)))?;
        let weight = |c: usize| {
            if d2[c] <= lethal {
                None
            } else if d2[c] <= inflated {
                Some(10)
            } else {
                Some(1)
            }
        };
        let cells = grid_astar(w, h, start, goal, weight)?;
        let centre = |c: usize| {
            (
                ((i0 as usize + c % w) as f32 + 0.5) * self.cell - half,
                ((j0 as usize + c / w) as f32 + 0.5) * self.cell - half,
            )
        };
        let mut path: Vec<(f32, f32)> = cells.into_iter().map(centre).collect();
        path.push(to);
        Some(path)
    }
}
