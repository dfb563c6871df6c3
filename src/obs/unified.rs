//! The unified observation and action of Nav-ACT (paper eq. 4), the same for every body:
//! o^uni_t = [l_g, v_ref, o_s, o^uni_prio, o^uni_hist, o_ray] and a^uni = [v, ω, q*_1..12].
//! A body writes and reads only its own part; the rest stays zero.

use super::{QuadLayout, SensorLayout, RAYS};
use serde::{Deserialize, Serialize};
use std::ops::Range;

/// a^uni: `[v, ω]` for a wheeled body, then 12 joint targets for a quadruped.
pub const UNIFIED_ACTION: usize = 14;
/// o^uni_prio: a quadruped's 30-D proprioception; a wheeled body's (v, ω) zero-padded.
pub const UNIFIED_PROPRIO: usize = 30;
/// One history frame: the action taken and the proprioception it was taken from.
const FRAME: usize = UNIFIED_ACTION + UNIFIED_PROPRIO;
/// Where a quadruped's 12 joint targets sit in a^uni.
pub const JOINT_TARGETS: Range<usize> = 2..UNIFIED_ACTION;

/// The entries of a^uni a body of each kind reads, 1 or 0: the action part of the chunk
/// loss's mask (eq. 5 over the dims the body has).
pub const WHEELED_PART: [f32; UNIFIED_ACTION] = part(0..2);
pub const QUADRUPED_PART: [f32; UNIFIED_ACTION] = part(JOINT_TARGETS);

const fn part(dims: Range<usize>) -> [f32; UNIFIED_ACTION] {
    let mut p = [0.0; UNIFIED_ACTION];
    let mut i = dims.start;
    while i < dims.end {
        p[i] = 1.0;
        i += 1;
    }
    p
}

/// Where the parts of a unified observation sit in one body kind's sensor row.
pub struct SourceParts {
    pub goal: Range<usize>,
    pub v_ref: usize,
    /// Proprioception, at most `UNIFIED_PROPRIO` values (the rest is zero-padded).
    pub proprio: Range<usize>,
    pub rays: Range<usize>,
}

/// A body kind's sensor row that a unified observation is written from.
pub trait UnifiedSource {
    /// Floats in one row.
    fn row_len(&self) -> usize;
    fn parts(&self) -> SourceParts;
}

/// A wheeled row: (v, ω) as the proprioception.
impl UnifiedSource for SensorLayout {
    fn row_len(&self) -> usize {
        self.len
    }

    fn parts(&self) -> SourceParts {
        SourceParts {
            goal: self.goal.clone(),
            v_ref: self.v_ref,
            proprio: self.proprio.clone(),
            rays: self.rays.clone(),
        }
    }
}

/// A quadruped navigation row with its rays: the goal and v_ref of its navigation inputs,
/// its 30-D proprioception.
impl UnifiedSource for QuadLayout {
    fn row_len(&self) -> usize {
        self.len
    }

    fn parts(&self) -> SourceParts {
        assert!(
            self.nav.len() >= 3 && self.rays.len() == RAYS,
            "a unified observation needs the row's navigation inputs and rays"
        );
        SourceParts {
            goal: self.nav.start..self.nav.start + 2,
            v_ref: self.nav.start + 2,
            proprio: self.proprio.clone(),
            rays: self.rays.clone(),
        }
    }
}

/// Offsets of one unified observation (one token of Nav-ACT's memory).
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct UnifiedLayout {
    /// The goal in the base frame, m.
    pub goal: Range<usize>,
    /// The reference speed, m/s.
    pub v_ref: usize,
    /// o_s: the base's length and width, m.
    pub size: Range<usize>,
    pub proprio: Range<usize>,
    /// The last `history_frames` frames, newest first, each `[a^uni, o^uni_prio]`.
    pub history: Range<usize>,
    pub history_frames: usize,
    pub rays: Range<usize>,
    pub len: usize,
}

impl UnifiedLayout {
    /// The layout with `history_frames` frames of history (N_hist).
    pub fn new(history_frames: usize) -> Self {
        let goal = 0..2;
        let v_ref = goal.end;
        let size = v_ref + 1..v_ref + 3;
        let proprio = size.end..size.end + UNIFIED_PROPRIO;
        let history = proprio.end..proprio.end + history_frames * FRAME;
        let rays = history.end..history.end + RAYS;
        let len = rays.end;
        UnifiedLayout {
            goal,
            v_ref,
            size,
            proprio,
            history,
            history_frames,
            rays,
            len,
        }
    }

    /// Writes one unified observation from `row` (a body's sensor row in `source`) of a body
    /// of `size` (length, width); `history` holds the frames, newest first, as `push_frame`
    /// made them.
    pub fn fill<S: UnifiedSource>(
        &self,
        source: &S,
        row: &[f32],
        size: [f32; 2],
        history: &[f32],
        out: &mut [f32],
    ) {
        out.fill(0.0);
        let parts = source.parts();
        out[self.goal.clone()].copy_from_slice(&row[parts.goal]);
        out[self.v_ref] = row[parts.v_ref];
        out[self.size.clone()].copy_from_slice(&size);
        out[self.proprio.start..self.proprio.start + parts.proprio.len()]
            .copy_from_slice(&row[parts.proprio]);
        out[self.history.clone()].copy_from_slice(history);
        out[self.rays.clone()].copy_from_slice(&row[parts.rays]);
    }

    /// Floats in the history.
    pub fn history_len(&self) -> usize {
        self.history.len()
    }

    /// Shifts `history` by one frame and writes the newest: the action taken at this step and
    /// the proprioception of the observation `obs` it was taken from.
    pub fn push_frame(&self, history: &mut [f32], action: &[f32], obs: &[f32]) {
        history.copy_within(0..history.len() - FRAME, FRAME);
        history[..UNIFIED_ACTION].copy_from_slice(action);
        history[UNIFIED_ACTION..FRAME].copy_from_slice(&obs[self.proprio.clone()]);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_and_offsets_follow_eq_4() {
        let l = UnifiedLayout::new(5);
        assert_eq!(l.goal, 0..2);
        assert_eq!(l.v_ref, 2);
        assert_eq!(l.size, 3..5);
        assert_eq!(l.proprio, 5..35);
        assert_eq!(l.history, 35..35 + 5 * 44);
        assert_eq!(l.rays, 255..383);
        assert_eq!(l.len, 2 + 1 + 2 + 30 + 5 * (14 + 30) + 128);
    }

    #[test]
    fn a_wheeled_row_fills_its_part_and_pads_the_rest() {
        let l = UnifiedLayout::new(2);
        let s = SensorLayout::wheeled(3);
        let row: Vec<f32> = (0..s.len).map(|i| 1.0 + i as f32).collect();
        let history: Vec<f32> = (0..l.history_len()).map(|i| -(i as f32)).collect();
        let mut out = vec![9.0; l.len];
        l.fill(&s, &row, [0.5, 0.4], &history, &mut out);
        assert_eq!(&out[l.goal.clone()], &[3.0, 4.0]);
        assert_eq!(out[l.v_ref], 5.0);
        assert_eq!(&out[l.size.clone()], &[0.5, 0.4]);
        assert_eq!(&out[l.proprio.start..l.proprio.start + 2], &[1.0, 2.0]);
        assert!(out[l.proprio.start + 2..l.proprio.end]
            .iter()
            .all(|&x| x == 0.0));
        assert_eq!(&out[l.history.clone()], &history[..]);
        assert_eq!(out[l.rays.start], 7.0);
        assert_eq!(out[l.rays.end - 1], 7.0 + 127.0);
    }

    #[test]
    fn a_quadruped_row_fills_goal_speed_proprioception_and_rays() {
        let l = UnifiedLayout::new(1);
        let q = QuadLayout::new(4, true, true);
        let row: Vec<f32> = (0..q.len).map(|i| 1.0 + i as f32).collect();
        let history = vec![0.5; l.history_len()];
        let mut out = vec![9.0; l.len];
        l.fill(&q, &row, [0.6, 0.3], &history, &mut out);
        assert_eq!(&out[l.goal.clone()], &row[q.nav.start..q.nav.start + 2]);
        assert_eq!(out[l.v_ref], row[q.nav.start + 2]);
        assert_eq!(&out[l.proprio.clone()], &row[q.proprio.clone()]);
        assert_eq!(&out[l.rays.clone()], &row[q.rays.clone()]);
        assert_eq!(&out[l.size.clone()], &[0.6, 0.3]);
    }

    #[test]
    fn each_kind_reads_its_own_action_dims() {
        assert_eq!(&WHEELED_PART[..2], &[1.0, 1.0]);
        assert_eq!(WHEELED_PART.iter().sum::<f32>(), 2.0);
        assert_eq!(QUADRUPED_PART.iter().sum::<f32>(), 12.0);
        assert!(WHEELED_PART
            .iter()
            .zip(&QUADRUPED_PART)
            .all(|(w, q)| w + q == 1.0));
    }

    #[test]
    fn history_frames_shift_newest_first() {
        let l = UnifiedLayout::new(3);
        let mut history = vec![0.0; l.history_len()];
        let mut obs = vec![0.0; l.len];
        for step in 1..=4 {
            obs[l.proprio.start] = 10.0 * step as f32;
            let mut action = [0.0; UNIFIED_ACTION];
            action[0] = step as f32;
            l.push_frame(&mut history, &action, &obs);
        }
        // Frames 4, 3, 2 remain; frame 1 has dropped out.
        for (k, step) in [4.0, 3.0, 2.0].iter().enumerate() {
            assert_eq!(history[k * FRAME], *step);
            assert_eq!(history[k * FRAME + UNIFIED_ACTION], 10.0 * step);
        }
    }
}
