//! Per-trial outcomes and their aggregates: success rate, SPL (Anderson et al. 2018,
//! "On evaluation of embodied navigation agents": (1/N) Σ Sᵢ ℓᵢ / max(pᵢ, ℓᵢ)), collisions,
//! time to goal and path length.

use super::failure::TrialClass;
use crate::config::TerrainKind;
use crate::embodiment::LegLayout;
use crate::task::Fall;
use serde::Serialize;

/// One trial's outcome.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct TrialResult {
    pub trial: usize,
    pub layout: usize,
    pub level: usize,
    /// The layout's terrain kind (the quadrupeds' trials; none on wheels).
    pub kind: Option<TerrainKind>,
    /// The quadruped that walked the trial (none on wheels): on random bodies, which body of
    /// the class it was.
    pub body: Option<TrialBody>,
    /// The trial's reference speed, m/s.
    pub v_ref: f32,
    pub success: bool,
    /// Geodesic shortest path ℓ and the path driven p, m.
    pub geodesic: f32,
    pub path_length: f32,
    /// Control steps with a contact, and separate contacts (a contact begun).
    pub collision_steps: u32,
    pub collisions: u32,
    /// When the robot first came within the goal tolerance, s.
    pub time_to_goal: Option<f32>,
    /// When a fall ended the trial, s.
    pub time_to_fall: Option<f32>,
    pub final_distance: f32,
    pub out_of_bounds: bool,
    /// What felled a quadruped that fell (which ends its trial as a failure).
    pub fall: Option<Fall>,
    /// Ended early, having rested at the goal for 1 s.
    pub rested: bool,
    pub steps: u32,
    /// Why it ended as it did (`failure`).
    pub class: TrialClass,
}

/// A quadruped trial's body, as its trial reports it.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct TrialBody {
    pub legs: LegLayout,
    /// Total mass, kg, and standing height, m.
    pub mass: f32,
    pub standing_height: f32,
}

impl TrialResult {
    pub fn fell(&self) -> bool {
        self.fall.is_some()
    }

    /// This trial's term of SPL: Sᵢ ℓᵢ / max(pᵢ, ℓᵢ).
    pub fn spl(&self) -> f32 {
        if self.success {
            self.geodesic / self.path_length.max(self.geodesic)
        } else {
            0.0
        }
    }
}

/// Success rate over a set of trials, in [0, 1] (0 for none).
pub fn success_rate(trials: &[TrialResult]) -> f64 {
    mean(trials.iter().map(|t| t.success as u8 as f64))
}

/// SPL over a set of trials, in [0, 1].
pub fn spl(trials: &[TrialResult]) -> f64 {
    mean(trials.iter().map(|t| t.spl() as f64))
}

/// The median of `values` (the mean of the middle two for an even count), none if empty.
pub fn median(values: impl Iterator<Item = f32>) -> Option<f64> {
    let mut v: Vec<f32> = values.collect();
    v.sort_by(f32::total_cmp);
    let n = v.len();
    (n > 0).then(|| 0.5 * (v[(n - 1) / 2] as f64 + v[n / 2] as f64))
}

/// The mean of `values`, 0 for none.
pub fn mean(values: impl Iterator<Item = f64>) -> f64 {
    let (sum, n) = values.fold((0.0, 0usize), |(s, n), v| (s + v, n + 1));
    if n == 0 {
        0.0
    } else {
        sum / n as f64
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn trial(success: bool, geodesic: f32, path_length: f32) -> TrialResult {
        TrialResult {
            success,
            geodesic,
            path_length,
            ..TrialResult::default()
        }
    }

    #[test]
    fn spl_on_hand_made_cases() {
        // A straight free corridor: ℓ/p exactly.
        assert_eq!(trial(true, 4.0, 5.0).spl(), 0.8);
        // A path shorter than ℓ (the goal reached within its tolerance) counts as 1.
        assert_eq!(trial(true, 4.0, 3.6).spl(), 1.0);
        // A failure counts 0 however good its path.
        assert_eq!(trial(false, 4.0, 4.0).spl(), 0.0);
        let set = [
            trial(true, 4.0, 5.0),
            trial(false, 3.0, 1.0),
            trial(true, 2.0, 2.0),
        ];
        assert!((spl(&set) - (0.8 + 0.0 + 1.0) / 3.0).abs() < 1e-6);
        assert!((success_rate(&set) - 2.0 / 3.0).abs() < 1e-6);
        assert_eq!(spl(&[]), 0.0);
    }
}
