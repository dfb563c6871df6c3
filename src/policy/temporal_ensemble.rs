//! The temporal ensemble of ACT (Zhao et al. 2023), paper eq. 6: at every step the policy
//! predicts a chunk of S_a actions; the action executed at step t averages every stored chunk's
//! prediction for t with weights w_i = exp(−k·i), i = 0 the oldest prediction. Which chunks
//! exist is an explicit validity mask, cleared at the start of an episode.

/// One env's last S_a chunks.
#[derive(Clone, Debug)]
pub struct TemporalEnsemble {
    horizon: usize,
    dims: usize,
    k: f32,
    /// Slot `s` holds a chunk, `horizon × dims` each.
    chunks: Vec<f32>,
    valid: Vec<bool>,
    /// The slot of the newest chunk.
    newest: usize,
}

impl TemporalEnsemble {
    /// An empty ensemble for chunks of `horizon` actions of `dims` floats.
    pub fn new(horizon: usize, dims: usize, k: f32) -> Self {
        TemporalEnsemble {
            horizon,
            dims,
            k,
            chunks: vec![0.0; horizon * horizon * dims],
            valid: vec![false; horizon],
            newest: 0,
        }
    }

    /// Forgets every chunk (a new episode).
    pub fn clear(&mut self) {
        self.valid.fill(false);
    }

    /// Stores the chunk predicted now and writes the action to execute now into `out`.
    pub fn step(&mut self, chunk: &[f32], out: &mut [f32]) {
        let (h, d) = (self.horizon, self.dims);
        self.newest = (self.newest + 1) % h;
        let slot = self.newest;
        self.chunks[slot * h * d..(slot + 1) * h * d].copy_from_slice(chunk);
        self.valid[slot] = true;
        out.fill(0.0);
        let (mut i, mut total) = (0, 0.0);
        // The chunk made `age` steps ago predicts this step at its index `age`; oldest first.
        for age in (0..h).rev() {
            let s = (slot + h - age) % h;
            if !self.valid[s] {
                continue;
            }
            let w = (-self.k * i as f32).exp();
            let a = &self.chunks[(s * h + age) * d..(s * h + age + 1) * d];
            for (o, &x) in out.iter_mut().zip(a) {
                *o += w * x;
            }
            total += w;
            i += 1;
        }
        out.iter_mut().for_each(|o| *o /= total);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A chunk made at step `t` of 3 one-float actions predicting `100 t + j` for step t + j.
    fn chunk(t: usize) -> Vec<f32> {
        (0..3).map(|j| (100 * t + j) as f32).collect()
    }

    #[test]
    fn worked_example_of_eq_6() {
        let k = 0.5;
        let mut te = TemporalEnsemble::new(3, 1, k);
        let mut out = [0.0];
        te.step(&chunk(0), &mut out);
        assert_eq!(out[0], 0.0, "one chunk: its first action");
        te.step(&chunk(1), &mut out);
        // Step 1: chunk 0 predicts 1 (i = 0, w = 1), chunk 1 predicts 100 (i = 1, w = e^-k).
        let w = (-k).exp();
        assert!((out[0] - (1.0 + w * 100.0) / (1.0 + w)).abs() < 1e-4);
        te.step(&chunk(2), &mut out);
        // Step 2: chunks 0, 1, 2 predict 2, 101, 200 with weights 1, e^-k, e^-2k.
        let (w1, w2) = ((-k).exp(), (-2.0 * k).exp());
        let expected = (2.0 + w1 * 101.0 + w2 * 200.0) / (1.0 + w1 + w2);
        assert!((out[0] - expected).abs() < 1e-3);
        te.step(&chunk(3), &mut out);
        // Chunk 0 no longer reaches step 3: chunks 1, 2, 3 predict 102, 201, 300.
        let expected = (102.0 + w1 * 201.0 + w2 * 300.0) / (1.0 + w1 + w2);
        assert!((out[0] - expected).abs() < 1e-3);
    }

    #[test]
    fn cleared_chunks_are_masked_even_when_they_hold_zeros() {
        let mut te = TemporalEnsemble::new(3, 1, 0.01);
        let mut out = [0.0];
        te.step(&[5.0, 5.0, 5.0], &mut out);
        te.clear();
        te.step(&[7.0, 7.0, 7.0], &mut out);
        assert_eq!(out[0], 7.0, "a chunk from the last episode leaked in");
        // A valid chunk of zeros counts: "non-zero" is never the test of validity.
        te.step(&[0.0, 0.0, 0.0], &mut out);
        assert!((out[0] - 7.0 / (1.0 + (-0.01f32).exp())).abs() < 1e-4);
    }
}
