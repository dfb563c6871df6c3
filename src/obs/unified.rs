//! The unified observation and action of Nav-ACT (paper eq. 4), the same for every body:
//! o^uni_t = [l_g, v_ref, o_s, o^uni_prio, o^uni_hist, o_ray] and a^uni = [v, ω, q*_1..12].
//! A body writes and reads only its own part; the rest stays zero.

use super::{SensorLayout, RAYS, WHEELED_PROPRIO};
use serde::{Deserialize, Serialize};
use std::ops::Range;

/// a^uni: `[v, ω]` for a wheeled body, then 12 joint targets for a quadruped.
pub const UNIFIED_ACTION: usize = 14;
/// o^uni_prio: a quadruped's 30-D proprioception; a wheeled body's (v, ω) zero-padded.
pub const UNIFIED_PROPRIO: usize = 30;
/// One history frame: the action taken and the proprioception it was taken from.
const FRAME: usize = UNIFIED_ACTION + UNIFIED_PROPRIO;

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

    /// Writes one unified observation of a wheeled body of `size` (length, width) from its
    /// sensor row; `history` holds the frames, newest first, as `history_frame` made them.
    pub fn fill_wheeled(
        &self,
        sensors: &SensorLayout,
        row: &[f32],
        size: [f32; 2],
        history: &[f32],
        out: &mut [f32],
    ) {
        out.fill(0.0);
        out[self.goal.clone()].copy_from_slice(&row[sensors.goal.clone()]);
        out[self.v_ref] = row[sensors.v_ref];
        out[self.size.clone()].copy_from_slice(&size);
        out[self.proprio.start..self.proprio.start + WHEELED_PROPRIO]
            .copy_from_slice(&row[sensors.proprio.clone()]);
        out[self.history.clone()].copy_from_slice(history);
        out[self.rays.clone()].copy_from_slice(&row[sensors.rays.clone()]);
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
        l.fill_wheeled(&s, &row, [0.5, 0.4], &history, &mut out);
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
