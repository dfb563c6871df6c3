//! The curriculum terrain: a grid of `rows × cols` square subfields, the row being the
//! difficulty level. Each subfield exists twice, as obstacle descriptions (which `physics`
//! turns into rapier colliders) and as a height raster with a distance field (which the fast
//! sensors read), built from the same numbers.

mod edt;
mod generate;
mod grid_path;
mod hard;
mod obstacle;
mod raster;
mod reach;
mod route;

pub use edt::squared_edt;
pub use generate::difficulty;
pub use grid_path::{grid_astar, grid_cell, MOVES};
pub use hard::{HardField, HardGrid, Surface};
pub use obstacle::{Obstacle, ObstacleShape};
pub use raster::{square_cell, Raster, NO_OWNER};
pub use route::{RouteField, RouteHint};

use crate::config::TerrainConfig;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;

/// One subfield of the curriculum, in its own coordinates: `[0, size]²`, floor at z = 0.
#[derive(Clone, Debug)]
pub struct Subfield {
    pub level: usize,
    pub obstacles: Vec<Obstacle>,
    pub raster: Raster,
    /// Cells a robot of the configured clearance can reach from the start zone, sorted.
    reachable: Vec<u32>,
    start_radius: f32,
    clearance: f32,
}

impl Subfield {
    /// Generates the subfield at `level` from its own seed.
    pub fn generate(cfg: &TerrainConfig, level: usize, seed: u64, threshold: f32) -> Self {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let obstacles = generate::obstacles(cfg, level, &mut rng);
        Self::from_obstacles(cfg, level, obstacles, threshold)
    }

    /// A subfield with the given obstacles (tests and hand-made scenes use this directly).
    pub fn from_obstacles(
        cfg: &TerrainConfig,
        level: usize,
        obstacles: Vec<Obstacle>,
        threshold: f32,
    ) -> Self {
        let raster = Raster::build(&obstacles, cfg.subfield_size, cfg.cell, threshold);
        let c = 0.5 * cfg.subfield_size;
        let mut reachable = reach::reachable_cells(&raster, cfg.clearance, c, c);
        reachable.sort_unstable();
        Subfield {
            level,
            obstacles,
            raster,
            reachable,
            start_radius: cfg.start_radius,
            clearance: cfg.clearance,
        }
    }

    /// Edge of the square, m.
    pub fn size(&self) -> f32 {
        self.raster.size()
    }

    /// Radius of the obstacle-free start zone around the centre, m.
    pub fn start_radius(&self) -> f32 {
        self.start_radius
    }

    /// Whether `(x, y)` lies on the subfield.
    pub fn contains(&self, x: f32, y: f32) -> bool {
        (0.0..self.size()).contains(&x) && (0.0..self.size()).contains(&y)
    }

    /// A start position in the start zone, far enough inside it that a body of `radius` stands
    /// clear of every obstacle.
    pub fn sample_start(&self, radius: f32, rng: &mut impl Rng) -> (f32, f32) {
        let r_max = (self.start_radius + self.clearance - radius - 0.05).max(0.0);
        let r = r_max * rng.random::<f32>().sqrt();
        let a = rng.random_range(0.0..std::f32::consts::TAU);
        let c = 0.5 * self.size();
        (c + r * a.cos(), c + r * a.sin())
    }

    /// A goal reachable from the start zone, at least `clearance` from obstacles and from the
    /// subfield's edges, preferably at a distance from `from` within `distance`. When no
    /// reachable cell at that distance turns up in a bounded number of draws (a crowded level),
    /// the last reachable cell drawn is used.
    pub fn sample_goal(
        &self,
        from: (f32, f32),
        distance: [f32; 2],
        rng: &mut impl Rng,
    ) -> (f32, f32) {
        let n = self.raster.n;
        let cell = self.raster.cell;
        let margin = self.clearance;
        let size = self.size();
        let mut fallback = from;
        if self.reachable.is_empty() {
            return fallback;
        }
        for _ in 0..256 {
            let c = self.reachable[rng.random_range(0..self.reachable.len())] as usize;
            let (x, y) = (((c % n) as f32 + 0.5) * cell, ((c / n) as f32 + 0.5) * cell);
            if x < margin || y < margin || x > size - margin || y > size - margin {
                continue;
            }
            fallback = (x, y);
            let d = (x - from.0).hypot(y - from.1);
            if d >= distance[0] && d <= distance[1] {
                return (x, y);
            }
        }
        fallback
    }

    /// Whether a goal at `(x, y)` could have been sampled: reachable and clear of obstacles.
    pub fn is_reachable(&self, x: f32, y: f32) -> bool {
        self.raster
            .cell_of(x, y)
            .is_some_and(|c| self.reachable.binary_search(&(c as u32)).is_ok())
    }
}

/// The seed of layout `k` drawn from `seed`: training layouts have the top bit clear and
/// held-out (evaluation) layouts have it set, so no evaluation layout is ever a training one.
pub fn layout_seed(seed: u64, k: usize, held_out: bool) -> u64 {
    let mix = |mut z: u64| {
        // SplitMix64's finaliser (Steele, Lea & Flood 2014).
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    };
    let s = mix(seed ^ mix(k as u64 + 1));
    if held_out {
        s | 1 << 63
    } else {
        s & !(1 << 63)
    }
}

/// The whole curriculum grid, subfield `row * cols + col` at level `row`.
#[derive(Clone, Debug)]
pub struct TerrainGrid {
    pub rows: usize,
    pub cols: usize,
    pub subfields: Vec<Subfield>,
}

impl TerrainGrid {
    /// Generates every subfield, in parallel; subfield `k` draws from its own seeded stream, so
    /// the grid does not depend on the thread count.
    pub fn generate(cfg: &TerrainConfig, threshold: f32) -> Self {
        let subfields = (0..cfg.rows * cfg.cols)
            .into_par_iter()
            .map(|k| {
                Subfield::generate(
                    cfg,
                    k / cfg.cols,
                    layout_seed(cfg.seed, k, false),
                    threshold,
                )
            })
            .collect();
        TerrainGrid {
            rows: cfg.rows,
            cols: cfg.cols,
            subfields,
        }
    }

    /// `count` held-out layouts in one row, layout `k` at level `k mod rows`, so the levels are
    /// drawn evenly (the evaluation protocol, paper §VI-A).
    pub fn held_out(cfg: &TerrainConfig, count: usize, seed: u64, threshold: f32) -> Self {
        let subfields = (0..count)
            .into_par_iter()
            .map(|k| Subfield::generate(cfg, k % cfg.rows, layout_seed(seed, k, true), threshold))
            .collect();
        TerrainGrid {
            rows: 1,
            cols: count,
            subfields,
        }
    }

    /// Index of the subfield at `level` and `col`.
    pub fn index(&self, level: usize, col: usize) -> usize {
        level * self.cols + col
    }
}
