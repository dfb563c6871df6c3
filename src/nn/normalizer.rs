//! Empirical observation normalisation (rsl_rl's `EmpiricalNormalization`): running mean and
//! variance over every observation seen in training, applied as (o − μ)/(σ + ε). It is saved
//! with the policy, which applies it frozen.

use serde::{Deserialize, Serialize};

/// Added to the standard deviation (rsl_rl: 1e-2), so constant inputs stay finite.
const EPS: f32 = 1e-2;

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Normalizer {
    pub mean: Vec<f32>,
    pub var: Vec<f32>,
    pub count: u64,
    /// The first this many values keep their moments: the inputs a warm-started policy read,
    /// standardised as it learned them (`train.keep_normalizer`). 0 in files made before.
    #[serde(default)]
    pub frozen: usize,
}

impl Normalizer {
    pub fn new(dim: usize) -> Self {
        Normalizer {
            mean: vec![0.0; dim],
            var: vec![1.0; dim],
            count: 0,
            frozen: 0,
        }
    }

    pub fn dim(&self) -> usize {
        self.mean.len()
    }

    /// What is wrong with a loaded normaliser for observations of `len` values, if anything:
    /// the sizes, a value that is not finite, a negative variance.
    pub fn fault(&self, len: usize) -> Option<String> {
        if self.mean.len() != len || self.var.len() != len {
            return Some(format!(
                "its normaliser has {} means and {} variances for an observation of {len} values",
                self.mean.len(),
                self.var.len()
            ));
        }
        let bad = |v: &f32| !v.is_finite();
        if self.mean.iter().any(bad) || self.var.iter().any(|v| bad(v) || *v < 0.0) {
            return Some(
                "its normaliser holds a value that is not finite or a negative variance".into(),
            );
        }
        None
    }

    /// Folds a batch of rows into the running moments (Chan et al.'s parallel update), all
    /// but the `frozen` first values.
    pub fn update(&mut self, rows: &[f32]) {
        let d = self.dim();
        let n = rows.len() / d;
        if n == 0 {
            return;
        }
        let mut batch_mean = vec![0.0f64; d];
        for row in rows.chunks_exact(d) {
            for (m, &x) in batch_mean.iter_mut().zip(row) {
                *m += x as f64;
            }
        }
        batch_mean.iter_mut().for_each(|m| *m /= n as f64);
        let mut batch_var = vec![0.0f64; d];
        for row in rows.chunks_exact(d) {
            for ((v, &m), &x) in batch_var.iter_mut().zip(&batch_mean).zip(row) {
                *v += (x as f64 - m).powi(2);
            }
        }
        batch_var.iter_mut().for_each(|v| *v /= n as f64);
        let total = self.count + n as u64;
        let w = n as f64 / total as f64;
        for k in self.frozen.min(d)..d {
            let delta = batch_mean[k] - self.mean[k] as f64;
            let mean = self.mean[k] as f64 + w * delta;
            let var =
                (1.0 - w) * self.var[k] as f64 + w * batch_var[k] + w * (1.0 - w) * delta * delta;
            self.mean[k] = mean as f32;
            self.var[k] = var as f32;
        }
        self.count = total;
    }

    /// σ + ε per value, what `apply` divides by.
    pub fn scale(&self) -> Vec<f32> {
        self.var.iter().map(|v| v.sqrt() + EPS).collect()
    }

    /// Normalises rows in place.
    pub fn apply(&self, rows: &mut [f32]) {
        for row in rows.chunks_exact_mut(self.dim()) {
            for ((x, &m), &v) in row.iter_mut().zip(&self.mean).zip(&self.var) {
                *x = (*x - m) / (v.sqrt() + EPS);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn batches_give_the_moments_of_all_rows() {
        let rows: Vec<f32> = (0..40)
            .map(|i| ((i * 7) % 11) as f32 + 0.5 * (i % 2) as f32)
            .collect();
        let mut whole = Normalizer::new(2);
        whole.update(&rows);
        let mut parts = Normalizer::new(2);
        parts.update(&rows[..10]);
        parts.update(&rows[10..]);
        for k in 0..2 {
            let xs: Vec<f32> = rows.iter().skip(k).step_by(2).copied().collect();
            let m = xs.iter().sum::<f32>() / xs.len() as f32;
            let v = xs.iter().map(|x| (x - m).powi(2)).sum::<f32>() / xs.len() as f32;
            assert!((whole.mean[k] - m).abs() < 1e-5 && (parts.mean[k] - m).abs() < 1e-5);
            assert!((whole.var[k] - v).abs() < 1e-4 && (parts.var[k] - v).abs() < 1e-4);
        }
        let mut x = vec![whole.mean[0], whole.mean[1]];
        whole.apply(&mut x);
        assert!(x.iter().all(|v| v.abs() < 1e-6));
    }

    #[test]
    fn frozen_values_keep_their_moments() {
        let mut n = Normalizer::new(3);
        n.mean = vec![5.0, 5.0, 5.0];
        n.var = vec![4.0, 4.0, 4.0];
        n.frozen = 2;
        n.update(&[0.0, 0.0, 0.0, 1.0, 1.0, 1.0]);
        assert_eq!(
            (&n.mean[..2], &n.var[..2]),
            (&[5.0, 5.0][..], &[4.0, 4.0][..])
        );
        assert!((n.mean[2] - 0.5).abs() < 1e-6 && (n.var[2] - 0.25).abs() < 1e-6);
    }
}
