//! The quadruped observation row: what `env::QuadrupedEnv` writes and the locomotion policy
//! reads (legged_gym's observation with Walk These Ways' gait clock and GenLoco's body
//! parameters).

use super::RAYS;
use crate::embodiment::JOINTS;
use serde::{Deserialize, Serialize};
use std::ops::Range;

/// The velocity command (v_x, v_y, ω_z): base frame, m/s and rad/s.
pub const COMMAND: usize = 3;
/// A navigation expert's task inputs: the goal in the base frame (m), v_ref (m/s), λ_t, and the
/// privileged route hint (`super::ROUTE_HINT`: the remaining geodesic, m, and the route's unit
/// direction in the base frame).
pub const QUAD_NAV: usize = 4 + super::ROUTE_HINT;

/// Where each part of a quadruped observation row sits.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct QuadLayout {
    /// The 30-D proprioception.
    pub proprio: Range<usize>,
    /// The velocity command.
    pub command: Range<usize>,
    /// sin 2π(φ + offset) per foot: the gait clock t_gait.
    pub gait: Range<usize>,
    /// `QuadrupedBody::features` with the episode's mass and gains: the privileged body
    /// parameters.
    pub body: Range<usize>,
    /// The last action.
    pub action: Range<usize>,
    /// Base height over each scan point, less the standing height, m.
    pub height_scan: Range<usize>,
    /// The navigation task's inputs (`QUAD_NAV`); empty for locomotion, whose checkpoints
    /// predate the field.
    #[serde(default)]
    pub nav: Range<usize>,
    /// The 128 unified rays from the front camera, level, along the base's heading; empty
    /// where the envs cast none (the locomotion policy does not read them).
    pub rays: Range<usize>,
    pub len: usize,
}

impl QuadLayout {
    /// Whether rows of `self` are rows of `base` with the navigation inputs after them: what
    /// a navigation expert warm-started from the locomotion policy `base` reads.
    pub fn extends(&self, base: &QuadLayout) -> bool {
        base.nav.is_empty()
            && base.rays.is_empty()
            && self.nav.start == base.len
            && *base
                == QuadLayout {
                    nav: 0..0,
                    rays: base.len..base.len,
                    len: base.len,
                    ..self.clone()
                }
    }

    /// A row with a height scan of `scan_points` points, the navigation inputs if `nav`, and
    /// the rays if `rays`.
    pub fn new(scan_points: usize, nav: bool, rays: bool) -> Self {
        let mut at = 0;
        let mut take = |n: usize| {
            let r = at..at + n;
            at += n;
            r
        };
        let proprio = take(30);
        let command = take(COMMAND);
        let gait = take(4);
        let body = take(12);
        let action = take(JOINTS);
        let height_scan = take(scan_points);
        // Empty at 0 without navigation, as in checkpoints made before the field.
        let nav = if nav { take(QUAD_NAV) } else { 0..0 };
        let rays = take(if rays { RAYS } else { 0 });
        QuadLayout {
            proprio,
            command,
            gait,
            body,
            action,
            height_scan,
            nav,
            rays,
            len: at,
        }
    }
}
