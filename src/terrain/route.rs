//! The privileged route hint: the geodesic distance from every cell of a subfield to one goal,
//! and from it the remaining path length and the direction of the shortest path at any point.
//!
//! It is Dijkstra's algorithm rooted at the goal on the grid that the SPL planner searches
//! (`grid_astar`: 8-connected cells, 100 per straight and 141 per diagonal move, no cutting
//! of a blocked corner). Obstacle cells are blocked. Cells nearer an obstacle than the body's
//! radius cost `TIGHT_COST` times as much instead of being blocked, so that a body grazing an
//! obstacle, or a large body whose goal lies in a tight spot, still has a route, and routes
//! keep the body's clearance wherever they can.

use super::{grid_cell, square_cell, Raster, MOVES};
use std::cmp::Reverse;
use std::collections::BinaryHeap;

/// Cost factor of a cell within the body's radius of an obstacle.
pub const TIGHT_COST: u32 = 4;
/// The direction is taken toward the point this many cells down the route.
const LOOKAHEAD_CELLS: usize = 20;
/// Unreached cells.
const UNREACHED: u32 = u32::MAX;

/// Geodesic distances to one goal, in hundredths of a cell.
#[derive(Clone, Debug, Default)]
pub struct RouteField {
    n: usize,
    cell: f32,
    goal: (f32, f32),
    cost: Vec<u32>,
    heap: BinaryHeap<Reverse<(u32, u32)>>,
}

/// What the hint says at one point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RouteHint {
    /// Length of the remaining route, m (the straight line where no route exists).
    pub remaining: f32,
    /// Unit direction of the route in the world frame (zero at the goal).
    pub direction: (f32, f32),
}

impl RouteField {
    /// Recomputes the field for `goal` and a body of `radius` on `raster`, reusing its buffers.
    pub fn build(&mut self, raster: &Raster, radius: f32, goal: (f32, f32)) {
        let n = raster.n;
        self.n = n;
        self.cell = raster.cell;
        self.goal = goal;
        self.cost.clear();
        self.cost.resize(n * n, UNREACHED);
        let Some(g) = raster.cell_of(goal.0, goal.1) else {
            return;
        };
        let weight = |c: usize| match raster.clearance(c) {
            d if d <= 0.0 => None,
            d if d <= radius => Some(TIGHT_COST),
            _ => Some(1),
        };
        self.heap.clear();
        self.cost[g] = 0;
        self.heap.push(Reverse((0, g as u32)));
        while let Some(Reverse((d, c))) = self.heap.pop() {
            let c = c as usize;
            if d > self.cost[c] {
                continue;
            }
            let (x, y) = ((c % n) as isize, (c / n) as isize);
            for &(dx, dy, step) in &MOVES {
                let Some(nb) = at(n, x + dx, y + dy) else {
                    continue;
                };
                let Some(w) = weight(nb) else {
                    continue;
                };
                if dx != 0 && dy != 0 {
                    let sides = [at(n, x + dx, y), at(n, x, y + dy)];
                    if sides.iter().any(|s| s.and_then(weight).is_none()) {
                        continue;
                    }
                }
                let nd = d + step * w;
                if nd < self.cost[nb] {
                    self.cost[nb] = nd;
                    self.heap.push(Reverse((nd, nb as u32)));
                }
            }
        }
    }

    fn cell_of(&self, (x, y): (f32, f32)) -> Option<usize> {
        square_cell(self.n, self.cell, x, y)
    }

    fn centre(&self, c: usize) -> (f32, f32) {
        (
            ((c % self.n) as f32 + 0.5) * self.cell,
            ((c / self.n) as f32 + 0.5) * self.cell,
        )
    }

    /// The reached cell nearest `p` within two cells, for a point on a blocked cell.
    fn entry(&self, p: (f32, f32)) -> Option<usize> {
        let c = self.cell_of(p)?;
        if self.cost[c] != UNREACHED {
            return Some(c);
        }
        let (x, y) = ((c % self.n) as isize, (c / self.n) as isize);
        (-2..=2)
            .flat_map(|dy| (-2..=2).map(move |dx| (dx, dy)))
            .filter_map(|(dx, dy)| at(self.n, x + dx, y + dy))
            .filter(|&nb| self.cost[nb] != UNREACHED)
            .min_by_key(|&nb| self.cost[nb])
    }

    /// The remaining route and its direction at `p`: the direction points at the cell
    /// `LOOKAHEAD_CELLS` steps of steepest descent ahead (or the goal, when nearer).
    pub fn hint(&self, p: (f32, f32)) -> RouteHint {
        let (gx, gy) = (self.goal.0 - p.0, self.goal.1 - p.1);
        let straight = gx.hypot(gy);
        let toward = |dx: f32, dy: f32| {
            let l = dx.hypot(dy);
            if l > 1e-6 {
                (dx / l, dy / l)
            } else {
                (0.0, 0.0)
            }
        };
        let Some(mut c) = self.entry(p) else {
            return RouteHint {
                remaining: straight,
                direction: toward(gx, gy),
            };
        };
        let remaining = self.cost[c] as f32 * self.cell / 100.0;
        for _ in 0..LOOKAHEAD_CELLS {
            if self.cost[c] == 0 {
                break;
            }
            let (x, y) = ((c % self.n) as isize, (c / self.n) as isize);
            let next = MOVES
                .iter()
                .filter_map(|&(dx, dy, _)| at(self.n, x + dx, y + dy))
                .min_by_key(|&nb| self.cost[nb]);
            match next {
                Some(nb) if self.cost[nb] < self.cost[c] => c = nb,
                _ => break,
            }
        }
        let target = if self.cost[c] == 0 {
            self.goal
        } else {
            self.centre(c)
        };
        RouteHint {
            remaining: remaining.max(straight.min(remaining + self.cell)),
            direction: toward(target.0 - p.0, target.1 - p.1),
        }
    }
}

fn at(n: usize, x: isize, y: isize) -> Option<usize> {
    grid_cell(n, n, x, y)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::terrain::{Obstacle, ObstacleShape};

    fn wall() -> Raster {
        // A wall 4 m long across x = 5, from y = 3 to 7, between start (3, 5) and goal (7, 5).
        let wall = Obstacle {
            shape: ObstacleShape::Box { hx: 0.1, hy: 2.0 },
            x: 5.0,
            y: 5.0,
            yaw: 0.0,
            height: 0.5,
        };
        Raster::build(&[wall], 10.0, 0.05, 0.05)
    }

    #[test]
    fn in_free_space_the_hint_is_the_straight_line() {
        let r = Raster::build(&[], 10.0, 0.05, 0.05);
        let mut f = RouteField::default();
        f.build(&r, 0.2, (8.0, 5.0));
        let h = f.hint((2.0, 5.0));
        assert!((h.remaining - 6.0).abs() < 0.1, "{h:?}");
        assert!(h.direction.0 > 0.99, "{h:?}");
        let h = f.hint((8.0, 5.0));
        assert!(h.remaining < 0.05, "{h:?}");
    }

    #[test]
    fn behind_a_wall_the_hint_leads_around_it() {
        let r = wall();
        let mut f = RouteField::default();
        f.build(&r, 0.2, (7.0, 5.0));
        let h = f.hint((3.0, 5.0));
        // Around either end: at least 2 · √(2² + 2.3²) ≈ 6.1 m, far more than the 4 m line.
        assert!(h.remaining > 6.0 && h.remaining < 7.5, "{h:?}");
        assert!(h.direction.1.abs() > 0.7, "points along the wall: {h:?}");
        // Past the wall's end the route turns toward the goal.
        let h = f.hint((5.0, 7.6));
        assert!(h.direction.0 > 0.5, "{h:?}");
    }

    #[test]
    fn a_point_on_an_obstacle_still_gets_a_route_and_an_enclosed_goal_the_line() {
        let r = wall();
        let mut f = RouteField::default();
        f.build(&r, 0.2, (7.0, 5.0));
        let h = f.hint((4.92, 5.0));
        assert!(h.remaining.is_finite() && h.remaining > 2.0, "{h:?}");
        let ring: Vec<Obstacle> = (0..64)
            .map(|k| {
                let a = k as f32 * std::f32::consts::TAU / 64.0;
                Obstacle {
                    shape: ObstacleShape::Cylinder { radius: 0.15 },
                    x: 5.0 + 1.0 * a.cos(),
                    y: 5.0 + 1.0 * a.sin(),
                    yaw: 0.0,
                    height: 0.5,
                }
            })
            .collect();
        let r = Raster::build(&ring, 10.0, 0.05, 0.05);
        f.build(&r, 0.2, (5.0, 5.0));
        let h = f.hint((2.0, 5.0));
        assert!(
            (h.remaining - 3.0).abs() < 1e-3 && h.direction.0 > 0.99,
            "{h:?}"
        );
    }
}
