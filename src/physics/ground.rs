//! The colliders of a hard-terrain subfield: on level ground a half-space and each obstacle's
//! own collider; on stairs and blocks where `vertical_edges` is set, one compound of the
//! raster's flat-topped columns, every riser and block edge the vertical wall the raster and
//! the height scan say it is (legged_gym's meshes turn slopes past its `slope_treshold` of
//! 0.75 vertical); elsewhere a rapier heightfield of the raster, its vertices the cell
//! centres, so that a step ramps over one cell. Built once per subfield; a world takes
//! clones, which share the shapes' data.

use super::world::{ground_groups, obstacle_collider};
use crate::terrain::{HardField, Raster, Surface};
use rapier3d::parry::shape::HeightFieldFlags;
use rapier3d::parry::utils::Array2;
use rapier3d::prelude::*;
use std::collections::BTreeMap;
use std::f32::consts::FRAC_PI_2;

/// Friction of the ground; a foot's own friction decides the contact (`CoefficientCombineRule::Min`).
const GROUND_FRICTION: f32 = 3.0;

/// The colliders of `field`, in its coordinates.
pub fn ground_colliders(field: &HardField) -> Vec<Collider> {
    let r = &field.raster;
    match field.surface {
        Surface::Plane => std::iter::once(ground(SharedShape::halfspace(Vector::Z)).build())
            .chain(field.obstacles.iter().map(obstacle_collider))
            .collect(),
        Surface::Heightfield => vec![heightfield(r)],
        Surface::Columns => vec![ground(SharedShape::compound(columns(r))).build()],
    }
}

/// The raster as a parry heightfield. One is y-up with rows along z; turned +90° about x its
/// rows run along −y, so row i holds raster row n − 1 − i. Its vertices are the raster's cell
/// centres.
fn heightfield(r: &Raster) -> Collider {
    let n = r.n;
    // Column-major: entry (i, col) at i + col·n.
    let data = (0..n * n)
        .map(|k| r.height[(n - 1 - k % n) * n + k / n])
        .collect();
    let heights = Array2::new(n, n, data);
    let span = (n - 1) as f32 * r.cell;
    let centre = 0.5 * r.size();
    let shape = SharedShape::heightfield_with_flags(
        heights,
        Vector::new(span, 1.0, span),
        HeightFieldFlags::FIX_INTERNAL_EDGES,
    );
    ground(shape)
        .translation(Vector::new(centre, centre, 0.0))
        .rotation(Vector::new(FRAC_PI_2, 0.0, 0.0))
        .build()
}

/// A ground collider of `shape`.
fn ground(shape: SharedShape) -> ColliderBuilder {
    ColliderBuilder::new(shape)
        .friction(GROUND_FRICTION)
        .collision_groups(ground_groups())
}

/// Depth of the columns under the lowest cell of a field, m.
const COLUMN_FOOT: f32 = 0.2;

/// The raster as boxes: each a rectangle of cells of one height, from `COLUMN_FOOT` under
/// the lowest cell up to its own, grown row by row (a run of equal cells in a row extends
/// the rectangle of the same run in the row before).
fn columns(r: &Raster) -> Vec<(Pose, SharedShape)> {
    let n = r.n;
    let floor = r.height.iter().copied().fold(f32::INFINITY, f32::min) - COLUMN_FOOT;
    let mut boxes = Vec::new();
    let mut emit = |(x0, x1, y0, y1): (usize, usize, usize, usize), top: f32| {
        let (hx, hy, hz) = (
            0.5 * (x1 - x0) as f32 * r.cell,
            0.5 * (y1 - y0) as f32 * r.cell,
            0.5 * (top - floor),
        );
        let centre = Vector::new(x0 as f32 * r.cell + hx, y0 as f32 * r.cell + hy, floor + hz);
        boxes.push((
            Pose::from_translation(centre),
            SharedShape::cuboid(hx, hy, hz),
        ));
    };
    // The open rectangles by their run (first cell, end cell, height bits): the row each began on.
    let mut open: BTreeMap<(usize, usize, u32), usize> = BTreeMap::new();
    for j in 0..=n {
        let mut next = BTreeMap::new();
        let mut i = 0;
        while j < n && i < n {
            let (start, h) = (i, r.height[j * n + i]);
            while i < n && r.height[j * n + i] == h {
                i += 1;
            }
            let run = (start, i, h.to_bits());
            next.insert(run, open.remove(&run).unwrap_or(j));
        }
        for ((x0, x1, h), y0) in open {
            emit((x0, x1, y0, j), f32::from_bits(h));
        }
        open = next;
    }
    boxes
}
