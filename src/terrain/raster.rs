//! Height raster of one subfield and the Euclidean distance field of its obstacles: the O(1)
//! lookups that the height scan, the fast rays and the reachability checks read instead of the
//! physics engine.

use super::edt::squared_edt;
use super::obstacle::Obstacle;

/// A square raster of `n × n` cells of edge `cell`, row-major with x fastest; cell `(i, j)`
/// covers `[i·cell, (i+1)·cell) × [j·cell, (j+1)·cell)`.
#[derive(Clone, Debug)]
pub struct Raster {
    pub n: usize,
    pub cell: f32,
    /// Height over the floor at each cell centre, m.
    pub height: Vec<f32>,
    /// Distance from each cell centre to the nearest obstacle cell centre in whole cells,
    /// rounded down and capped at 255 (0 inside an obstacle): one byte a cell keeps the
    /// rasters of many subfields in cache for the ray tracer.
    pub dist: Vec<u8>,
    /// The index, among the obstacles it was built from, of the tallest obstacle over each
    /// cell, and for a cell beside an obstacle cell that of an obstacle beside it (whose true
    /// edge may reach into it); `NO_OWNER` elsewhere. For the raster camera's exact edges.
    pub owner: Vec<u16>,
}

/// `Raster::owner` of a cell no obstacle covers.
pub const NO_OWNER: u16 = u16::MAX;

impl Raster {
    /// Rasterises `obstacles` on a square of edge `size`; cells higher than `threshold` are
    /// obstacle cells.
    pub fn build(obstacles: &[Obstacle], size: f32, cell: f32, threshold: f32) -> Self {
        let n = (size / cell).round() as usize;
        let mut height = vec![0.0f32; n * n];
        let mut owner = vec![NO_OWNER; n * n];
        for (k, o) in obstacles.iter().enumerate() {
            let r = o.bounding_radius();
            let lo = |c: f32| (((c - r) / cell).floor().max(0.0)) as usize;
            let hi = |c: f32| (((c + r) / cell).ceil().max(0.0) as usize).min(n);
            for j in lo(o.y)..hi(o.y) {
                for i in lo(o.x)..hi(o.x) {
                    let h = o.height_at((i as f32 + 0.5) * cell, (j as f32 + 0.5) * cell);
                    let c = j * n + i;
                    if h > height[c] {
                        height[c] = h;
                        owner[c] = u16::try_from(k).unwrap_or(NO_OWNER);
                    }
                }
            }
        }
        let core = owner.clone();
        for j in 0..n {
            for i in 0..n {
                if core[j * n + i] != NO_OWNER {
                    continue;
                }
                let beside = [(1, 0), (-1, 0), (0, 1), (0, -1)]
                    .iter()
                    .find_map(|&(di, dj)| {
                        let (a, b) = (i as isize + di, j as isize + dj);
                        let inside = a >= 0 && b >= 0 && (a as usize) < n && (b as usize) < n;
                        inside
                            .then(|| core[b as usize * n + a as usize])
                            .filter(|&k| k != NO_OWNER)
                    });
                if let Some(k) = beside {
                    owner[j * n + i] = k;
                }
            }
        }
        let occupied: Vec<bool> = height.iter().map(|&h| h > threshold).collect();
        let dist: Vec<u8> = squared_edt(&occupied, n, n)
            .into_iter()
            .map(|d2| d2.sqrt().min(255.0) as u8)
            .collect();
        Raster {
            n,
            cell,
            height,
            dist,
            owner,
        }
    }

    /// Edge of the square, m.
    pub fn size(&self) -> f32 {
        self.n as f32 * self.cell
    }

    /// The cell holding `(x, y)`, or `None` off the raster.
    #[inline]
    pub fn cell_of(&self, x: f32, y: f32) -> Option<usize> {
        square_cell(self.n, self.cell, x, y)
    }

    /// Distance from the centre of cell `c` to the nearest obstacle cell centre, m, at most
    /// 255 cells (a lower bound, from the rounded-down field).
    #[inline]
    pub fn clearance(&self, c: usize) -> f32 {
        self.dist[c] as f32 * self.cell
    }

    /// Height of the cell holding `(x, y)` (nearest-sample, as legged_gym's height
    /// measurements read its height field); 0, the floor, off the raster.
    #[inline]
    pub fn height_at(&self, x: f32, y: f32) -> f32 {
        self.cell_of(x, y).map_or(0.0, |c| self.height[c])
    }

    /// The highest of the cells in the square of `reach` / cell cells (rounded) each side of
    /// the one holding `(x, y)`; at reach 0, `height_at`.
    pub fn highest_within(&self, x: f32, y: f32, reach: f32) -> f32 {
        let k = (reach / self.cell).round() as i32;
        let offsets = || (-k..=k).map(|i| i as f32 * self.cell);
        offsets()
            .flat_map(|dy| offsets().map(move |dx| self.height_at(x + dx, y + dy)))
            .fold(f32::NEG_INFINITY, f32::max)
    }
}

/// The cell holding `(x, y)` on a square grid of `n × n` cells of edge `cell` (row-major, x
/// fastest), or `None` off it.
#[inline]
pub fn square_cell(n: usize, cell: f32, x: f32, y: f32) -> Option<usize> {
    let size = n as f32 * cell;
    if x >= 0.0 && y >= 0.0 && x < size && y < size {
        let (i, j) = ((x / cell) as usize, (y / cell) as usize);
        Some(j.min(n - 1) * n + i.min(n - 1))
    } else {
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::terrain::ObstacleShape;

    #[test]
    fn a_box_fills_its_cells_and_the_field_measures_from_it() {
        let b = Obstacle {
            shape: ObstacleShape::Box { hx: 0.5, hy: 0.25 },
            x: 5.0,
            y: 5.0,
            yaw: 0.0,
            height: 0.4,
        };
        let r = Raster::build(&[b], 10.0, 0.05, 0.05);
        assert_eq!(r.height_at(5.0, 5.0), 0.4);
        assert_eq!(r.height_at(6.0, 5.0), 0.0);
        let at = |x: f32, y: f32| r.clearance(r.cell_of(x, y).unwrap());
        assert_eq!(at(5.2, 5.1), 0.0);
        // From the cell centred at 6.525 to the box's last cell, centred at 5.475: 21 cells.
        assert!((at(6.5, 5.0) - 1.05).abs() < 1e-5, "{}", at(6.5, 5.0));
    }

    /// A foot 8 cm short of a box's edge sees its top within a 10 cm reach, not within 5 cm.
    #[test]
    fn the_highest_ground_within_reach_sees_a_step_ahead() {
        let b = Obstacle {
            shape: ObstacleShape::Box { hx: 0.5, hy: 0.5 },
            x: 5.0,
            y: 5.0,
            yaw: 0.0,
            height: 0.15,
        };
        let r = Raster::build(&[b], 10.0, 0.05, 0.05);
        assert_eq!(r.highest_within(4.42, 5.0, 0.0), 0.0);
        assert_eq!(r.highest_within(4.42, 5.0, 0.05), 0.0);
        assert_eq!(r.highest_within(4.42, 5.0, 0.1), 0.15);
        assert_eq!(r.highest_within(5.0, 5.0, 0.1), 0.15);
    }
}
