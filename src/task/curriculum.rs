//! The game-inspired curriculum (paper §IV-A5): at the end of an episode a robot that reached
//! within σ_close of its goal moves one level up, one that ended farther than σ_far (or left
//! its subfield) one level down. Past the last level it goes to a random level, as in
//! legged_gym's terrain curriculum, so that no level is forgotten.

use crate::config::CurriculumConfig;
use rand::Rng;

/// The level for the next episode of a robot that ended on `level` of `rows`.
pub fn next_level(
    cfg: &CurriculumConfig,
    level: usize,
    rows: usize,
    final_distance: f32,
    out_of_bounds: bool,
    rng: &mut impl Rng,
) -> usize {
    if out_of_bounds || final_distance > cfg.sigma_far {
        level.saturating_sub(1)
    } else if final_distance < cfg.sigma_close {
        if level + 1 < rows {
            level + 1
        } else {
            rng.random_range(0..rows)
        }
    } else {
        level
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn promotes_demotes_and_wraps() {
        let cfg = CurriculumConfig {
            sigma_close: 0.5,
            sigma_far: 2.0,
        };
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(0);
        assert_eq!(next_level(&cfg, 2, 6, 0.3, false, &mut rng), 3);
        assert_eq!(next_level(&cfg, 2, 6, 1.0, false, &mut rng), 2);
        assert_eq!(next_level(&cfg, 2, 6, 3.0, false, &mut rng), 1);
        assert_eq!(next_level(&cfg, 2, 6, 0.3, true, &mut rng), 1);
        assert_eq!(next_level(&cfg, 0, 6, 3.0, false, &mut rng), 0);
        let wrapped: Vec<usize> = (0..50)
            .map(|_| next_level(&cfg, 5, 6, 0.1, false, &mut rng))
            .collect();
        assert!(wrapped.iter().all(|&l| l < 6) && wrapped.iter().any(|&l| l < 5));
    }
}
