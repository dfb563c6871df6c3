//! Shortest paths on a grid of cells: A* over the 8-connected cells, diagonal moves not cutting
//! the corner of a blocked cell, with integer costs in hundredths of a cell (100 straight, 141
//! diagonal) times each entered cell's weight, and the octile distance as the heuristic.

use pathfinding::prelude::astar;

/// The 8 moves between neighbouring cells, `(dx, dy, cost)` in hundredths of a cell.
pub const MOVES: [(isize, isize, u32); 8] = [
    (1, 0, 100),
    (-1, 0, 100),
    (0, 1, 100),
    (0, -1, 100),
    (1, 1, 141),
    (1, -1, 141),
    (-1, 1, 141),
    (-1, -1, 141),
];

/// The index of cell `(x, y)` on a `w × h` row-major grid, or `None` off it.
pub fn grid_cell(w: usize, h: usize, x: isize, y: isize) -> Option<usize> {
    (x >= 0 && y >= 0 && x < w as isize && y < h as isize).then(|| y as usize * w + x as usize)
}

/// The cells of a shortest path from `start` to `goal` on a `w × h` row-major grid, both ends
/// included; `weight(c)` is `None` for a blocked cell (the two ends are never blocked).
pub fn grid_astar(
    w: usize,
    h: usize,
    start: usize,
    goal: usize,
    weight: impl Fn(usize) -> Option<u32>,
) -> Option<Vec<usize>> {
    let cost = |c: usize| {
        if c == start || c == goal {
            Some(1)
        } else {
            weight(c)
        }
    };
    let (gx, gy) = (goal % w, goal / w);
    let heuristic = |c: &usize| {
        let (dx, dy) = ((c % w).abs_diff(gx), (c / w).abs_diff(gy));
        (100 * dx.max(dy) + 41 * dx.min(dy)) as u32
    };
    let successors = |&c: &usize| {
        let (x, y) = ((c % w) as isize, (c / w) as isize);
        let at = |a: isize, b: isize| grid_cell(w, h, a, b);
        let mut out = Vec::with_capacity(8);
        for (dx, dy, step) in MOVES {
            let Some(nb) = at(x + dx, y + dy) else {
                continue;
            };
            let diagonal = dx != 0 && dy != 0;
            if diagonal {
                let sides = [at(x + dx, y), at(x, y + dy)];
                if sides.iter().any(|s| s.and_then(cost).is_none()) {
                    continue;
                }
            }
            if let Some(wt) = cost(nb) {
                out.push((nb, step * wt));
            }
        }
        out
    };
    astar(&start, successors, heuristic, |&c| c == goal).map(|(cells, _)| cells)
}
