//! Action-chunk labels along the student's own trajectory (paper §IV-B3): the label of step t
//! is the expert's actions for steps t … t+S_a−1 of the same episode. A step waits until its
//! chunk is full, or until its episode ends, when the rest of its chunk is masked out.

use crate::obs::UNIFIED_ACTION;
use std::collections::VecDeque;

/// One labelled sample: the student's memory at step t, the expert's chunk from t, and which
/// entries of the chunk count (the steps inside the episode, the action dims the body reads).
#[derive(Clone, Debug, PartialEq)]
pub struct Sample {
    pub window: Vec<f32>,
    pub labels: Vec<f32>,
    pub mask: Vec<f32>,
}

struct Pending {
    sample: Sample,
    filled: usize,
}

/// Every env's steps still waiting for the rest of their chunk.
pub struct ChunkLabels {
    chunk: usize,
    pending: Vec<VecDeque<Pending>>,
}

impl ChunkLabels {
    pub fn new(envs: usize, chunk: usize) -> Self {
        ChunkLabels {
            chunk,
            pending: (0..envs).map(|_| VecDeque::new()).collect(),
        }
    }

    /// Env `env` took a step from memory `window`, where the expert's action is `label`; `part`
    /// is 1 on the action dims its body reads. Returns the samples whose chunks are now full.
    pub fn push(
        &mut self,
        env: usize,
        window: &[f32],
        label: &[f32; UNIFIED_ACTION],
        part: &[f32; UNIFIED_ACTION],
    ) -> Vec<Sample> {
        let n = self.chunk * UNIFIED_ACTION;
        let queue = &mut self.pending[env];
        queue.push_back(Pending {
            sample: Sample {
                window: window.to_vec(),
                labels: vec![0.0; n],
                mask: vec![0.0; n],
            },
            filled: 0,
        });
        for p in queue.iter_mut() {
            let at = p.filled * UNIFIED_ACTION..(p.filled + 1) * UNIFIED_ACTION;
            p.sample.labels[at.clone()].copy_from_slice(label);
            p.sample.mask[at].copy_from_slice(part);
            p.filled += 1;
        }
        let mut done = Vec::new();
        while queue.front().is_some_and(|p| p.filled == self.chunk) {
            done.push(queue.pop_front().expect("checked").sample);
        }
        done
    }

    /// Env `env`'s episode ended: its waiting samples, each chunk masked after the last step.
    pub fn end_episode(&mut self, env: usize) -> Vec<Sample> {
        self.pending[env].drain(..).map(|p| p.sample).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn action(x: f32) -> [f32; UNIFIED_ACTION] {
        let mut a = [0.0; UNIFIED_ACTION];
        a[0] = x;
        a
    }

    #[test]
    fn each_chunk_holds_the_expert_actions_of_its_own_and_the_next_steps() {
        let mut part = [0.0; UNIFIED_ACTION];
        part[..2].fill(1.0);
        let mut labels = ChunkLabels::new(2, 3);
        let mut out = Vec::new();
        for t in 0..5 {
            // The step number is both the memory and the expert's action.
            out.extend(labels.push(0, &[t as f32], &action(t as f32), &part));
            // Another env's steps never mix in.
            assert!(labels.push(1, &[-1.0], &action(-1.0), &part).len() <= 1);
        }
        assert_eq!(out.len(), 3, "steps 0, 1, 2 have full chunks");
        for (t, s) in out.iter().enumerate() {
            assert_eq!(s.window, vec![t as f32]);
            let firsts: Vec<f32> = s.labels.chunks(UNIFIED_ACTION).map(|a| a[0]).collect();
            assert_eq!(firsts, vec![t as f32, t as f32 + 1.0, t as f32 + 2.0]);
            assert!(s.mask.chunks(UNIFIED_ACTION).all(|m| m == part));
        }
        let tail = labels.end_episode(0);
        assert_eq!(tail.len(), 2, "steps 3 and 4 end with the episode");
        let s = &tail[0];
        assert_eq!(s.window, vec![3.0]);
        assert_eq!(s.labels[0], 3.0);
        assert_eq!(s.labels[UNIFIED_ACTION], 4.0);
        let valid: Vec<f32> = s.mask.chunks(UNIFIED_ACTION).map(|m| m[0]).collect();
        assert_eq!(
            valid,
            vec![1.0, 1.0, 0.0],
            "past the episode's end is masked"
        );
        assert_eq!(labels.end_episode(0).len(), 0);
    }
}
