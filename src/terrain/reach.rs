//! Where a robot may start and where a goal may go: the free cells of the obstacle map inflated
//! by the clearance that a flood fill from the start zone reaches, so every sampled goal has a
//! path to it.

use super::raster::Raster;
use std::collections::VecDeque;

/// Cells of `raster` farther than `clearance` from every obstacle and 4-connected to the cell
/// at `(cx, cy)`, as a list of cell indices.
pub fn reachable_cells(raster: &Raster, clearance: f32, cx: f32, cy: f32) -> Vec<u32> {
    let n = raster.n;
    let free = |c: usize| raster.clearance(c) > clearance;
    let mut seen = vec![false; n * n];
    let mut out = Vec::new();
    let Some(start) = raster.cell_of(cx, cy).filter(|&c| free(c)) else {
        return out;
    };
    let mut queue = VecDeque::from([start]);
    seen[start] = true;
    while let Some(c) = queue.pop_front() {
        out.push(c as u32);
        let (i, j) = (c % n, c / n);
        let neighbours = [
            (i > 0).then(|| c - 1),
            (i + 1 < n).then(|| c + 1),
            (j > 0).then(|| c - n),
            (j + 1 < n).then(|| c + n),
        ];
        for nb in neighbours.into_iter().flatten() {
            if !seen[nb] && free(nb) {
                seen[nb] = true;
                queue.push_back(nb);
            }
        }
    }
    out
}
