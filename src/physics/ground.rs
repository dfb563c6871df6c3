//! The colliders of a hard-terrain subfield: a rapier heightfield of its raster, or on level
//! ground a half-space and each obstacle's own collider. Built once per subfield; a world
//! takes clones, which share the heightfield's data.

use super::world::{ground_groups, obstacle_collider};
use crate::terrain::HardField;
use rapier3d::parry::shape::HeightFieldFlags;
use rapier3d::parry::utils::Array2;
use rapier3d::prelude::*;
use std::f32::consts::FRAC_PI_2;

/// Friction of the ground; a foot's own friction decides the contact (`CoefficientCombineRule::Min`).
const GROUND_FRICTION: f32 = 3.0;

/// The colliders of `field`, in its coordinates.
pub fn ground_colliders(field: &HardField) -> Vec<Collider> {
    let r = &field.raster;
    if !field.is_heightfield() {
        let floor = ColliderBuilder::new(SharedShape::halfspace(Vector::Z))
            .friction(GROUND_FRICTION)
            .collision_groups(ground_groups())
            .build();
        return std::iter::once(floor)
            .chain(field.obstacles.iter().map(obstacle_collider))
            .collect();
    }
    // A parry heightfield is y-up with rows along z; turned +90° about x its rows run along
    // −y, so row i holds raster row n − 1 − i. Its vertices are the raster's cell centres.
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
    vec![ColliderBuilder::new(shape)
        .translation(Vector::new(centre, centre, 0.0))
        .rotation(Vector::new(FRAC_PI_2, 0.0, 0.0))
        .friction(GROUND_FRICTION)
        .collision_groups(ground_groups())
        .build()]
}
