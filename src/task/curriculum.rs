//! The game-inspired curriculum (paper §IV-A5): at the end of an episode a robot that reached
//! within σ_close of its goal moves one level up, one that ended farther than σ_far (or left
//! its subfield) one level down. Past the last level it goes to a random level, as in
//! legged_gym's terrain curriculum, so that no level is forgotten. A share of the episodes may
//! instead draw their level uniformly, as the held-out trials do (`uniform_share`; not in the
//! paper), so that a warm-started policy trains on the distribution it is judged on.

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
    if let Some(level) = uniform_level(cfg.uniform_share, rows, rng) {
        level
    } else if out_of_bounds || final_distance > cfg.sigma_far {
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

/// With probability `share`, a level drawn uniformly from `0..rows` in place of a curriculum's
/// move (the navigation rule above and the locomotion one, `task::locomotion::next_level`);
/// no draw is made at a share of 0, so that runs without it keep their random streams.
pub fn uniform_level(share: f32, rows: usize, rng: &mut impl Rng) -> Option<usize> {
    (share > 0.0 && rng.random::<f32>() < share).then(|| rng.random_range(0..rows))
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
            uniform_share: 0.0,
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

    #[test]
    fn a_uniform_share_draws_every_level_whatever_the_outcome() {
        let cfg = CurriculumConfig {
            sigma_close: 0.5,
            sigma_far: 2.0,
            uniform_share: 1.0,
        };
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(0);
        let mut seen = [0usize; 10];
        for _ in 0..2000 {
            seen[next_level(&cfg, 0, 10, 9.0, true, &mut rng)] += 1;
        }
        assert!(seen.iter().all(|&n| (150..250).contains(&n)), "{seen:?}");
    }
}
