//! The quadrupeds' hard terrains (paper §IV-A5, Fig. 5): stairs, a random grid of blocks, rough
//! ground with large elevation changes, and the obstacle fields on level or rough ground. Each
//! subfield is one height raster: `physics` turns it into a rapier heightfield (or, on level
//! ground, a half-space and the obstacles' own colliders), and the height scan and the rays
//! read the same numbers. Difficulty grows with the level as in legged_gym's terrain grid.

use super::generate::{difficulty, obstacles};
use super::{layout_seed, Obstacle, Raster};
use crate::config::{HardTerrainConfig, TerrainConfig, TerrainKind};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use std::f32::consts::TAU;

/// A raster cell higher than this over the ground is an obstacle cell, m.
const OBSTACLE_THRESHOLD: f32 = 0.05;

/// The rough ground's bump lattice, m: legged_gym's `downsampled_scale` (its
/// `terrain.py`, the rough slopes' `random_uniform_terrain`).
const BUMP_PITCH: f32 = 0.2;

/// One hard-terrain subfield, in its own coordinates `[0, size]²`.
#[derive(Clone, Debug)]
pub struct HardField {
    pub kind: TerrainKind,
    pub level: usize,
    /// Obstacles that physics builds as their own colliders (only on level ground; on rough
    /// ground they are part of the heights).
    pub obstacles: Vec<Obstacle>,
    /// Heights of everything (ground and obstacles); the distance field measures from the
    /// obstacles only.
    pub raster: Raster,
    /// How physics builds its ground.
    pub surface: Surface,
}

/// The collider a subfield's ground is built as (`physics::ground`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Surface {
    /// Level ground: a half-space, each obstacle its own collider.
    Plane,
    /// A heightfield whose vertices are the raster's cell centres, so a step ramps over one cell.
    Heightfield,
    /// The raster's flat-topped columns, vertical walls between them (stairs and blocks where
    /// the file's `vertical_edges` asks for it).
    Columns,
}

impl HardField {
    /// Generates subfield `kind` at `level` of `rows` from its own seed.
    pub fn generate(
        t: &TerrainConfig,
        h: &HardTerrainConfig,
        kind: TerrainKind,
        level: usize,
        seed: u64,
    ) -> Self {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let d = difficulty(level, t.rows);
        let lerp = |[a, b]: [f32; 2]| a + (b - a) * d;
        let n = (t.subfield_size / t.cell).round() as usize;
        let grid = Grid {
            n,
            cell: t.cell,
            centre: 0.5 * t.subfield_size,
        };
        let obstacles = match kind {
            TerrainKind::Obstacles | TerrainKind::RoughObstacles => obstacles(t, level, &mut rng),
            _ => Vec::new(),
        };
        // The obstacles alone: their heights and the distance field the rays read.
        let on_obstacles = Raster::build(&obstacles, t.subfield_size, t.cell, OBSTACLE_THRESHOLD);
        let ground = match kind {
            TerrainKind::Flat | TerrainKind::Obstacles => vec![0.0; n * n],
            TerrainKind::StairsUp => grid.stairs(h, -lerp(h.stair_height)),
            TerrainKind::StairsDown => grid.stairs(h, lerp(h.stair_height)),
            TerrainKind::Blocks => grid.blocks(h, lerp(h.block_height), &mut rng),
            TerrainKind::Rough | TerrainKind::RoughObstacles => {
                grid.rough(h, lerp(h.rough_noise), lerp(h.rough_elevation), &mut rng)
            }
        };
        let height = ground
            .iter()
            .zip(&on_obstacles.height)
            .map(|(g, o)| g + o)
            .collect();
        let level_ground = is_level(kind);
        HardField {
            kind,
            level,
            surface: match kind {
                _ if level_ground => Surface::Plane,
                TerrainKind::StairsUp | TerrainKind::StairsDown | TerrainKind::Blocks
                    if h.vertical_edges =>
                {
                    Surface::Columns
                }
                _ => Surface::Heightfield,
            },
            obstacles: if level_ground { obstacles } else { Vec::new() },
            raster: Raster {
                height,
                owner: if level_ground {
                    on_obstacles.owner
                } else {
                    Vec::new()
                },
                ..on_obstacles
            },
        }
    }

    /// Ground height at the subfield's centre, where bodies start.
    pub fn start_height(&self) -> f32 {
        let c = 0.5 * self.raster.size();
        self.raster.height_at(c, c)
    }
}

/// Whether `kind` is level ground (bare, or with obstacles standing on it).
fn is_level(kind: TerrainKind) -> bool {
    matches!(kind, TerrainKind::Flat | TerrainKind::Obstacles)
}

/// Cell geometry shared by the generators.
struct Grid {
    n: usize,
    cell: f32,
    centre: f32,
}

impl Grid {
    /// Cell `k`'s centre (column `k % n`, row `k / n`) relative to the subfield's centre.
    fn at(&self, k: usize) -> (f32, f32) {
        let (i, j) = (k % self.n, k / self.n);
        (
            (i as f32 + 0.5) * self.cell - self.centre,
            (j as f32 + 0.5) * self.cell - self.centre,
        )
    }

    /// Square rings of stairs around the central platform: each tread `stair_width` deep and
    /// `rise` higher (a pyramid, walked down from the platform) or lower (a pit, walked up
    /// out of it) than the next ring out, which ends at height 0 at the subfield's edge.
    fn stairs(&self, h: &HardTerrainConfig, rise: f32) -> Vec<f32> {
        let steps = ((self.centre - h.platform) / h.stair_width).floor();
        (0..self.n * self.n)
            .map(|k| {
                let (x, y) = self.at(k);
                let out = ((x.abs().max(y.abs()) - h.platform) / h.stair_width)
                    .ceil()
                    .clamp(0.0, steps);
                rise * (steps - out)
            })
            .collect()
    }

    /// A grid of square blocks of edge `block_size`, each of a height uniform in
    /// `[0, top]`; the central platform stays level.
    fn blocks(&self, h: &HardTerrainConfig, top: f32, rng: &mut impl Rng) -> Vec<f32> {
        let per = (2.0 * self.centre / h.block_size).ceil() as usize;
        let tops: Vec<f32> = (0..per * per).map(|_| rng.random::<f32>() * top).collect();
        (0..self.n * self.n)
            .map(|k| {
                let (x, y) = self.at(k);
                if x.abs().max(y.abs()) < h.platform {
                    return 0.0;
                }
                let bi = (((x + self.centre) / h.block_size) as usize).min(per - 1);
                let bj = (((y + self.centre) / h.block_size) as usize).min(per - 1);
                tops[bj * per + bi]
            })
            .collect()
    }

    /// Three plane waves of the configured wavelength (±50 %) in random directions, of total
    /// amplitude `elevation`, plus bumps: heights uniform in ±`noise` on a lattice of
    /// `BUMP_PITCH`, interpolated bilinearly between its nodes (legged_gym's
    /// `random_uniform_terrain` with its `downsampled_scale` of 0.2 m); zero at the centre and
    /// blended to level over the central platform.
    fn rough(
        &self,
        h: &HardTerrainConfig,
        noise: f32,
        elevation: f32,
        rng: &mut impl Rng,
    ) -> Vec<f32> {
        let waves: Vec<(f32, f32, f32, f32)> = (0..3)
            .map(|_| {
                let dir = rng.random_range(0.0..TAU);
                let k = TAU / (h.rough_wavelength * rng.random_range(0.5..1.5));
                (
                    k * dir.cos(),
                    k * dir.sin(),
                    rng.random_range(0.0..TAU),
                    elevation / 3.0,
                )
            })
            .collect();
        let swell = |x: f32, y: f32| -> f32 {
            waves
                .iter()
                .map(|&(kx, ky, phase, a)| a * (kx * x + ky * y + phase).sin())
                .sum()
        };
        let at_centre = swell(0.0, 0.0);
        let nodes = (2.0 * self.centre / BUMP_PITCH).ceil() as usize + 1;
        let lattice: Vec<f32> = (0..nodes * nodes)
            .map(|_| rng.random_range(-1.0..=1.0) * noise)
            .collect();
        // The lattice node at or before `p` along an axis, and how far past it (0..1).
        let node = |p: f32| {
            let u = (p + self.centre) / BUMP_PITCH;
            let i = (u.floor() as usize).min(nodes - 2);
            (i, u - i as f32)
        };
        let bump = |x: f32, y: f32| -> f32 {
            let ((i, fx), (j, fy)) = (node(x), node(y));
            let at = |a: usize, b: usize| lattice[b * nodes + a];
            let near = at(i, j) + fx * (at(i + 1, j) - at(i, j));
            let far = at(i, j + 1) + fx * (at(i + 1, j + 1) - at(i, j + 1));
            near + fy * (far - near)
        };
        (0..self.n * self.n)
            .map(|k| {
                let (x, y) = self.at(k);
                let r = x.abs().max(y.abs());
                let blend = ((r - h.platform) / h.platform).clamp(0.0, 1.0);
                blend * (swell(x, y) - at_centre + bump(x, y))
            })
            .collect()
    }
}

/// The quadrupeds' curriculum grid: row = level, column `c` of kind `kinds[c % kinds.len()]`.
#[derive(Clone, Debug)]
pub struct HardGrid {
    pub rows: usize,
    pub cols: usize,
    pub fields: Vec<HardField>,
}

impl HardGrid {
    /// Generates every subfield in parallel, each from its own seed.
    pub fn generate(t: &TerrainConfig, h: &HardTerrainConfig) -> Self {
        let fields = (0..t.rows * t.cols)
            .into_par_iter()
            .map(|k| {
                let kind = h.kinds[(k % t.cols) % h.kinds.len()];
                HardField::generate(t, h, kind, k / t.cols, layout_seed(t.seed, k, false))
            })
            .collect();
        HardGrid {
            rows: t.rows,
            cols: t.cols,
            fields,
        }
    }

    /// The held-out layouts of the quadrupeds' evaluation (the paper's protocol for legs):
    /// even layouts are obstacle fields on rough ground, odd ones the hard terrains in turn
    /// (stairs up, stairs down, blocks, rough ground); levels spread evenly over the layouts,
    /// each from a held-out seed (disjoint from training's).
    pub fn held_out_legs(
        t: &TerrainConfig,
        h: &HardTerrainConfig,
        layouts: usize,
        seed: u64,
    ) -> Self {
        const HARD: [TerrainKind; 4] = [
            TerrainKind::StairsUp,
            TerrainKind::StairsDown,
            TerrainKind::Blocks,
            TerrainKind::Rough,
        ];
        let fields = (0..layouts)
            .into_par_iter()
            .map(|k| {
                let kind = if k % 2 == 0 {
                    TerrainKind::RoughObstacles
                } else {
                    HARD[(k / 2) % HARD.len()]
                };
                let level = k * t.rows / layouts;
                HardField::generate(t, h, kind, level, layout_seed(seed, k, true))
            })
            .collect();
        HardGrid {
            rows: 1,
            cols: layouts,
            fields,
        }
    }

    /// One field of `kind` per level (for previews and benchmarks).
    pub fn of_kind(t: &TerrainConfig, h: &HardTerrainConfig, kind: TerrainKind) -> Self {
        let fields = (0..t.rows)
            .into_par_iter()
            .map(|level| HardField::generate(t, h, kind, level, layout_seed(t.seed, level, false)))
            .collect();
        HardGrid {
            rows: t.rows,
            cols: 1,
            fields,
        }
    }
}
