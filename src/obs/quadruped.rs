//! The quadruped observation row: what `env::QuadrupedEnv` writes and the locomotion policy
//! reads (legged_gym's observation with Walk These Ways' gait clock and GenLoco's body
//! parameters).

use super::RAYS;
use crate::embodiment::JOINTS;
use serde::{Deserialize, Serialize};
use std::ops::Range;

/// The velocity command (v_x, v_y, ω_z): base frame, m/s and rad/s.
pub const COMMAND: usize = 3;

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
    /// The 128 unified rays from the front camera, level, along the base's heading; empty
    /// where the envs cast none (the locomotion policy does not read them).
    pub rays: Range<usize>,
    pub len: usize,
}

impl QuadLayout {
    /// A row with a height scan of `scan_points` points, and the rays if `rays`.
    pub fn new(scan_points: usize, rays: bool) -> Self {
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
        let rays = take(if rays { RAYS } else { 0 });
        QuadLayout {
            proprio,
            command,
            gait,
            body,
            action,
            height_scan,
            rays,
            len: at,
        }
    }
}
