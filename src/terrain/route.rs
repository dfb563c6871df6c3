//! The privileged route hint: the geodesic distance from every cell of a subfield to one goal,
//! and from it the remaining path length and the direction of the shortest path at any point.
//!
//! It is Dijkstra's algorithm rooted at the goal on the grid that the SPL planner searches
//! (`grid_astar`: 8-connected cells, 100 per straight and 141 per diagonal move, no cutting
//! of a blocked corner), with a cost per cell graded by its clearance, as a costmap's
//! inflation layer grades it (DWA's `costmap.rs`):
//! - cells nearer an obstacle than the body's inscribed radius are blocked: no orientation
//!   fits the body through them (nearer than the goal's own clearance, for a goal in a tight
//!   spot, so that it still has a route);
//! - cells nearer than its circumscribed radius cost `TIGHT_COST` times as much: a box passes
//!   only when aligned with the gap;
//! - cells within `MARGIN_M` beyond that cost `MARGIN_COST` times as much, so that routes keep
//!   the clearance the oracle's routes keep where it costs little (`eval/oracle.rs`).
//!
//! The direction points down the route, at the farthest of the next `LOOKAHEAD_CELLS` cells
//! of steepest descent that the body sees along a straight line no dearer than the route up to
//! it, so that where the route bends round an obstacle the hint does not cut through it.
//!
//! Before the inscribed radius blocked cells (only obstacle cells did, and the rest cost 4×),
//! 81 % of the shipped expert's TurtleBot 2 trials that ended stuck and 93 % of those pressed
//! against an obstacle had been routed through a gap narrower than the body (500 trials).

use super::{grid_cell, square_cell, Raster, MOVES};
use std::cmp::Reverse;
use std::collections::BinaryHeap;

/// Cost factor of a cell within the body's circumscribed radius of an obstacle.
pub const TIGHT_COST: u32 = 4;
/// Cost factor of a cell within `MARGIN_M` beyond that radius, and that margin, m.
pub const MARGIN_COST: u32 = 2;
pub const MARGIN_M: f32 = 0.2;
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
    /// Clearances at or below which a cell is blocked, and below which it is tight, m.
    lethal: f32,
    radius: f32,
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
    /// Recomputes the field for `goal` and a body of `inscribed` and circumscribed `radius` on
    /// `raster`, reusing its buffers.
    pub fn build(&mut self, raster: &Raster, inscribed: f32, radius: f32, goal: (f32, f32)) {
        let n = raster.n;
        self.n = n;
        self.cell = raster.cell;
        self.goal = goal;
        self.cost.clear();
        self.cost.resize(n * n, UNREACHED);
        let Some(g) = raster.cell_of(goal.0, goal.1) else {
            return;
        };
        self.lethal = inscribed.min(raster.clearance(g) - raster.cell).max(0.0);
        self.radius = radius;
        let (lethal, radius) = (self.lethal, self.radius);
        let weight = |c: usize| weight(raster, c, lethal, radius);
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

    fn weight(&self, raster: &Raster, c: usize) -> Option<u32> {
        weight(raster, c, self.lethal, self.radius)
    }

    /// Whether the straight line from `a` to `b` crosses only cells of cost factor at most
    /// `worst` (sampled every cell).
    fn sees(&self, raster: &Raster, a: (f32, f32), b: (f32, f32), worst: u32) -> bool {
        let steps = ((b.0 - a.0).hypot(b.1 - a.1) / self.cell).ceil() as usize;
        (1..steps).all(|s| {
            let t = s as f32 / steps as f32;
            let q = (a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1));
            self.cell_of(q)
                .and_then(|c| self.weight(raster, c))
                .is_some_and(|w| w <= worst)
        })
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

    /// The remaining route and its direction at `p` on the `raster` the field was built on:
    /// the direction points at the farthest of the next `LOOKAHEAD_CELLS` cells of steepest
    /// descent (the goal for the cell it holds) that `p` sees (`sees`) at no more than the
    /// route's own cost factor up to that cell; at the next cell where it sees none.
    pub fn hint(&self, raster: &Raster, p: (f32, f32)) -> RouteHint {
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
        let point = |c: usize| {
            if self.cost[c] == 0 {
                self.goal
            } else {
                self.centre(c)
            }
        };
        // The descent's cells and the dearest cost factor of the route up to each.
        let mut worst = self.weight(raster, c).unwrap_or(TIGHT_COST);
        let mut path = [(c, worst); LOOKAHEAD_CELLS + 1];
        let mut len = 1;
        while len <= LOOKAHEAD_CELLS && self.cost[c] != 0 {
            let (x, y) = ((c % self.n) as isize, (c / self.n) as isize);
            let next = MOVES
                .iter()
                .filter_map(|&(dx, dy, _)| at(self.n, x + dx, y + dy))
                .min_by_key(|&nb| self.cost[nb]);
            match next {
                Some(nb) if self.cost[nb] < self.cost[c] => c = nb,
                _ => break,
            }
            worst = worst.max(self.weight(raster, c).unwrap_or(TIGHT_COST));
            path[len] = (c, worst);
            len += 1;
        }
        let target = (1..len)
            .rev()
            .map(|k| path[k])
            .find(|&(c, w)| self.sees(raster, p, point(c), w))
            .map_or(path[len.min(2) - 1].0, |(c, _)| c);
        let target = point(target);
        RouteHint {
            remaining: remaining.max(straight.min(remaining + self.cell)),
            direction: toward(target.0 - p.0, target.1 - p.1),
        }
    }
}

/// The cost factor of cell `c`, `None` where it is blocked (clearance at most `lethal`).
fn weight(raster: &Raster, c: usize, lethal: f32, radius: f32) -> Option<u32> {
    match raster.clearance(c) {
        d if d <= lethal => None,
        d if d <= radius => Some(TIGHT_COST),
        d if d <= radius + MARGIN_M => Some(MARGIN_COST),
        _ => Some(1),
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
        f.build(&r, 0.2, 0.2, (8.0, 5.0));
        let h = f.hint(&r, (2.0, 5.0));
        assert!((h.remaining - 6.0).abs() < 0.1, "{h:?}");
        assert!(h.direction.0 > 0.99, "{h:?}");
        let h = f.hint(&r, (8.0, 5.0));
        assert!(h.remaining < 0.05, "{h:?}");
    }

    #[test]
    fn behind_a_wall_the_hint_leads_around_it() {
        let r = wall();
        let mut f = RouteField::default();
        f.build(&r, 0.2, 0.2, (7.0, 5.0));
        let h = f.hint(&r, (3.0, 5.0));
        // Around either end: at least 2 · √(2² + 2.3²) ≈ 6.1 m, far more than the 4 m line.
        assert!(h.remaining > 6.0 && h.remaining < 7.5, "{h:?}");
        assert!(h.direction.1.abs() > 0.7, "points along the wall: {h:?}");
        // Past the wall's end the route turns toward the goal.
        let h = f.hint(&r, (5.0, 7.6));
        assert!(h.direction.0 > 0.5, "{h:?}");
    }

    #[test]
    fn the_direction_never_points_into_the_wall_it_leads_round() {
        let r = wall();
        let mut f = RouteField::default();
        f.build(&r, 0.2, 0.2, (7.0, 5.0));
        let blocked = |q: (f32, f32)| r.cell_of(q.0, q.1).is_none_or(|c| r.clearance(c) <= 0.2);
        let mut checked = 0;
        for i in 0..40 {
            for j in 0..40 {
                let p = (3.0 + 0.1 * i as f32, 2.0 + 0.15 * j as f32);
                if r.cell_of(p.0, p.1).is_none_or(|c| r.clearance(c) < 0.35) {
                    continue;
                }
                let h = f.hint(&r, p);
                let ahead = (p.0 + 0.3 * h.direction.0, p.1 + 0.3 * h.direction.1);
                assert!(!blocked(ahead), "at {p:?}: {h:?}");
                checked += 1;
            }
        }
        assert!(checked > 500, "{checked}");
    }

    #[test]
    fn a_gap_narrower_than_the_body_is_no_route_and_one_wider_is_taken() {
        // A wall across x = 5 from y = 1 to 9 with a 0.5 m gap at y = 5 (0.25 m of clearance
        // at its centre).
        let half = |y0: f32, y1: f32| Obstacle {
            shape: ObstacleShape::Box {
                hx: 0.1,
                hy: 0.5 * (y1 - y0),
            },
            x: 5.0,
            y: 0.5 * (y0 + y1),
            yaw: 0.0,
            height: 0.5,
        };
        let r = Raster::build(&[half(1.0, 4.75), half(5.25, 9.0)], 10.0, 0.05, 0.05);
        let mut f = RouteField::default();
        // A body 0.6 m wide does not fit: the route goes round an end of the wall, 4 m away.
        f.build(&r, 0.3, 0.4, (7.0, 5.0));
        let h = f.hint(&r, (3.0, 5.0));
        assert!(h.remaining > 8.0, "{h:?}");
        // A body 0.3 m wide fits and takes the gap, at the tight cells' cost.
        f.build(&r, 0.15, 0.2, (7.0, 5.0));
        let h = f.hint(&r, (3.0, 5.0));
        assert!(h.remaining < 6.0 && h.direction.0 > 0.9, "{h:?}");
    }

    #[test]
    fn a_point_on_an_obstacle_still_gets_a_route_and_an_enclosed_goal_the_line() {
        let r = wall();
        let mut f = RouteField::default();
        f.build(&r, 0.2, 0.2, (7.0, 5.0));
        let h = f.hint(&r, (4.92, 5.0));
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
        f.build(&r, 0.2, 0.2, (5.0, 5.0));
        let h = f.hint(&r, (2.0, 5.0));
        assert!(
            (h.remaining - 3.0).abs() < 1e-3 && h.direction.0 > 0.99,
            "{h:?}"
        );
    }
}
