//! The DWA's local obstacle map: a grid in its odometry frame that ray endpoints mark and ray
//! segments clear, as move_base's costmap does with a laser scan.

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
        let (ci, cj) = (((x + half) / self.cell) as isize, ((y + half) / self.cell) as isize);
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
}
