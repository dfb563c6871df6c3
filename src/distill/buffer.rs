//! DAgger's aggregated dataset (Ross et al. 2011), bounded: once full, each new sample replaces
//! the oldest, so the data of the latest students stay and the first ones age out.

use super::chunks::Sample;
use rand::Rng;

pub struct Aggregate {
    capacity: usize,
    window: usize,
    chunk: usize,
    windows: Vec<f32>,
    labels: Vec<f32>,
    masks: Vec<f32>,
    len: usize,
    next: usize,
}

/// A minibatch, row-major: windows `[n, window]`, labels and masks `[n, chunk]`.
pub struct Batch {
    pub windows: Vec<f32>,
    pub labels: Vec<f32>,
    pub masks: Vec<f32>,
    pub n: usize,
}

impl Aggregate {
    /// Room for `capacity` samples of `window` and `chunk` floats.
    pub fn new(capacity: usize, window: usize, chunk: usize) -> Self {
        Aggregate {
            capacity,
            window,
            chunk,
            windows: Vec::new(),
            labels: Vec::new(),
            masks: Vec::new(),
            len: 0,
            next: 0,
        }
    }

    pub fn len(&self) -> usize {
        self.len
    }

    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    pub fn push(&mut self, s: &Sample) {
        if self.len < self.capacity {
            self.windows.extend_from_slice(&s.window);
            self.labels.extend_from_slice(&s.labels);
            self.masks.extend_from_slice(&s.mask);
            self.len += 1;
        } else {
            let k = self.next;
            self.windows[k * self.window..(k + 1) * self.window].copy_from_slice(&s.window);
            self.labels[k * self.chunk..(k + 1) * self.chunk].copy_from_slice(&s.labels);
            self.masks[k * self.chunk..(k + 1) * self.chunk].copy_from_slice(&s.mask);
        }
        self.next = (self.next + 1) % self.capacity;
    }

    /// `n` samples drawn uniformly with replacement.
    pub fn sample(&self, n: usize, rng: &mut impl Rng) -> Batch {
        let mut b = Batch {
            windows: Vec::with_capacity(n * self.window),
            labels: Vec::with_capacity(n * self.chunk),
            masks: Vec::with_capacity(n * self.chunk),
            n,
        };
        for _ in 0..n {
            let k = rng.random_range(0..self.len);
            b.windows
                .extend_from_slice(&self.windows[k * self.window..(k + 1) * self.window]);
            b.labels
                .extend_from_slice(&self.labels[k * self.chunk..(k + 1) * self.chunk]);
            b.masks
                .extend_from_slice(&self.masks[k * self.chunk..(k + 1) * self.chunk]);
        }
        b
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    fn sample(x: f32) -> Sample {
        Sample {
            window: vec![x, x],
            labels: vec![x],
            mask: vec![1.0],
        }
    }

    #[test]
    fn a_full_buffer_replaces_its_oldest_samples() {
        let mut a = Aggregate::new(3, 2, 1);
        for x in 0..5 {
            a.push(&sample(x as f32));
        }
        assert_eq!(a.len(), 3);
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(0);
        let b = a.sample(200, &mut rng);
        let mut seen: Vec<f32> = b.labels.clone();
        seen.sort_by(f32::total_cmp);
        seen.dedup();
        assert_eq!(seen, vec![2.0, 3.0, 4.0]);
        for k in 0..b.n {
            assert_eq!(
                b.windows[2 * k],
                b.labels[k],
                "a sample's parts stay together"
            );
        }
    }
}
