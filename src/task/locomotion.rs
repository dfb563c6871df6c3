//! The locomotion task (legged_gym's `LeggedRobot`): velocity commands resampled every few
//! seconds, the reward as a weighted sum of small named terms (each a function below, its
//! weight in `[reward]` and multiplied by the control step, the sum clipped at zero with
//! `only_positive`), and the terrain curriculum by distance walked against the distance the
//! commands asked for (`CommandedPose`).

use super::curriculum::uniform_level;
use crate::config::{CommandConfig, LocoCurriculumConfig, LocoRewardConfig};
use crate::embodiment::{uniform, JOINTS, LEGS};
use crate::policy::wrap_angle;
use rand::Rng;

/// One control step of one quadruped, as the reward reads it. Velocities and gravity are in
/// the base frame.
#[derive(Clone, Debug, Default)]
pub struct LocoState {
    /// (v_x, v_y, ω_z), m/s and rad/s.
    pub command: [f32; 3],
    pub lin_vel: [f32; 3],
    pub ang_vel: [f32; 3],
    /// The projected gravity (unit vector).
    pub gravity: [f32; 3],
    /// Base height over the ground beneath it, and the body's standing height, m.
    pub base_height: f32,
    pub height_target: f32,
    /// Joint torques, angles, velocities now and one step before, and their limits.
    pub torques: [f32; JOINTS],
    pub q: [f32; JOINTS],
    pub qd: [f32; JOINTS],
    pub qd_last: [f32; JOINTS],
    pub limits: [[f32; 2]; JOINTS],
    /// The action now and one step before.
    pub action: [f32; JOINTS],
    pub action_last: [f32; JOINTS],
    /// Per knee (the thigh's far end): its height over the ground under it less the foot
    /// radius, m; below zero it is on the ground, which is a fall.
    pub knee_clearance: [f32; LEGS],
    /// Per foot: on the ground now, landing in this step, its time in the air before it did
    /// (s), and whether the gait clock wants it in stance.
    pub contact: [bool; LEGS],
    pub first_contact: [bool; LEGS],
    pub air_time: [f32; LEGS],
    pub stance: [bool; LEGS],
    /// The gait clock's swing time, half its period, s.
    pub swing_s: f32,
    /// Per foot: its lowest point's height over the ground under it, m, and the clock's
    /// swing phase, max(0, sin 2π(φ + offset)): 0 in stance, rising to 1 mid-swing.
    pub foot_clearance: [f32; LEGS],
    pub swing: [f32; LEGS],
    /// Per foot: its lowest point's height over the highest ground within the swing-height
    /// term's reach (`FeetClearanceConfig::reach`), m; the foot's clearance at reach 0.
    pub swing_clearance: [f32; LEGS],
    /// Whether this step ended the episode by a fall.
    pub fell: bool,
    pub dt: f32,
}

fn square(x: f32) -> f32 {
    x * x
}

fn moving(s: &LocoState, zero_below: f32) -> bool {
    s.command[0].hypot(s.command[1]) >= zero_below
}

/// exp(−|c_xy − v_xy|² / σ).
pub fn tracking_lin_vel(s: &LocoState, sigma: f32) -> f32 {
    let e = square(s.command[0] - s.lin_vel[0]) + square(s.command[1] - s.lin_vel[1]);
    (-e / sigma).exp()
}

/// exp(−(c_ω − ω_z)² / σ).
pub fn tracking_ang_vel(s: &LocoState, sigma: f32) -> f32 {
    (-square(s.command[2] - s.ang_vel[2]) / sigma).exp()
}

/// v_z².
pub fn lin_vel_z(s: &LocoState) -> f32 {
    square(s.lin_vel[2])
}

/// ω_x² + ω_y².
pub fn ang_vel_xy(s: &LocoState) -> f32 {
    square(s.ang_vel[0]) + square(s.ang_vel[1])
}

/// g_x² + g_y²: zero when the base is level.
pub fn orientation(s: &LocoState) -> f32 {
    square(s.gravity[0]) + square(s.gravity[1])
}

/// (h − h_standing)².
pub fn base_height(s: &LocoState) -> f32 {
    square(s.base_height - s.height_target)
}

/// Σ τ².
pub fn torques(s: &LocoState) -> f32 {
    s.torques.iter().map(|t| t * t).sum()
}

/// Σ ((q̇ − q̇_last) / dt)².
pub fn dof_acc(s: &LocoState) -> f32 {
    s.qd.iter()
        .zip(&s.qd_last)
        .map(|(a, b)| square((a - b) / s.dt))
        .sum()
}

/// Σ (a − a_last)².
pub fn action_rate(s: &LocoState) -> f32 {
    s.action
        .iter()
        .zip(&s.action_last)
        .map(|(a, b)| square(a - b))
        .sum()
}

/// Knees on the ground.
pub fn collision(s: &LocoState) -> f32 {
    s.knee_clearance.iter().filter(|&&c| c < 0.0).count() as f32
}

/// Σ clamp(1 − c / m, 0, 1)² over the knees, c each knee's clearance and m = `height` × the
/// standing height: zero while every knee is at least m over the ground beneath it, rising to
/// one per knee as it comes down onto a tread or a block, where it would fell the body. A
/// dense lead-in to the knee fall, which the termination alone marks only when it happens
/// (legged_gym penalises thigh and calf contacts, `penalize_contacts_on`, where rigid
/// links push back; here the legs pass through the ground but for the feet).
pub fn knee_clearance(s: &LocoState, height: f32) -> f32 {
    let m = height * s.height_target;
    s.knee_clearance
        .iter()
        .map(|&c| square((1.0 - c / m).clamp(0.0, 1.0)))
        .sum()
}

/// Σ (t_air − t_swing) over the feet landing now, while the command moves the body:
/// legged_gym's term with its fixed 0.5 s target replaced by the swing time of the episode's
/// gait clock, so that the two ask for the same stride.
pub fn feet_air_time(s: &LocoState, zero_below: f32) -> f32 {
    if !moving(s, zero_below) {
        return 0.0;
    }
    (0..LEGS)
        .filter(|&f| s.first_contact[f])
        .map(|f| s.air_time[f] - s.swing_s)
        .sum()
}

/// Σ of how far each joint is outside the middle `soft` share of its range, rad.
pub fn dof_pos_limits(s: &LocoState, soft: f32) -> f32 {
    s.q.iter()
        .zip(&s.limits)
        .map(|(&q, &[lo, hi])| {
            let (mid, half) = (0.5 * (lo + hi), 0.5 * (hi - lo) * soft);
            (mid - half - q).max(0.0) + (q - mid - half).max(0.0)
        })
        .sum()
}

/// The share of feet whose contact is what the gait clock asks: in stance or in swing by the
/// trot's phase while the command moves the body, all in stance when it is zero (Walk These
/// Ways' contact tracking, with contacts read as on/off).
pub fn gait(s: &LocoState, zero_below: f32) -> f32 {
    let go = moving(s, zero_below);
    let hits = (0..LEGS)
        .filter(|&f| s.contact[f] == (s.stance[f] || !go))
        .count();
    hits as f32 / LEGS as f32
}

/// Σ swing · (clearance − h · swing)² over the feet while the command moves the body, with
/// h = `height` × the standing height and the clearance over the highest ground within the
/// term's reach (`swing_clearance`): each swinging foot follows the clock up to h and back
/// (Walk These Ways' `_reward_feet_clearance_cmd_linear`, its target a share of the body's
/// height here so that one value fits every body of a class). With `at_least` only a foot
/// below the clock's height counts, so that one may rise higher, over a riser taller than h.
pub fn feet_clearance(s: &LocoState, zero_below: f32, height: f32, at_least: bool) -> f32 {
    if !moving(s, zero_below) {
        return 0.0;
    }
    let h = height * s.height_target;
    (0..LEGS)
        .map(|f| {
            let above = s.swing_clearance[f] - h * s.swing[f];
            let err = if at_least { above.min(0.0) } else { above };
            s.swing[f] * square(err)
        })
        .sum()
}

/// The step's reward, and its linear tracking kernel (the task score an episode averages):
/// the terms' weighted sum × dt, clipped at zero where `only_positive`, and the termination
/// penalty on a fall added after the clip, as legged_gym adds it.
pub fn reward(w: &LocoRewardConfig, zero_below: f32, s: &LocoState) -> (f32, f32) {
    let lin = tracking_lin_vel(s, w.tracking_sigma);
    let sum = w.tracking_lin_vel * lin
        + w.tracking_ang_vel * tracking_ang_vel(s, w.tracking_sigma)
        + w.lin_vel_z * lin_vel_z(s)
        + w.ang_vel_xy * ang_vel_xy(s)
        + w.orientation * orientation(s)
        + w.base_height * base_height(s)
        + w.torques * torques(s)
        + w.dof_acc * dof_acc(s)
        + w.action_rate * action_rate(s)
        + w.collision * collision(s)
        + w.feet_air_time * feet_air_time(s, zero_below)
        + w.dof_pos_limits * dof_pos_limits(s, w.soft_limit)
        + w.gait * gait(s, zero_below)
        + w.feet_clearance.as_ref().map_or(0.0, |f| {
            f.weight * feet_clearance(s, zero_below, f.height, f.at_least)
        })
        + w.knee_clearance
            .as_ref()
            .map_or(0.0, |k| k.weight * knee_clearance(s, k.height));
    let r = sum * s.dt;
    let r = if w.only_positive { r.max(0.0) } else { r };
    let termination = if s.fell { w.termination * s.dt } else { 0.0 };
    (r + termination, lin)
}

/// A command drawn uniformly from the ranges; a planar part slower than `zero_below` is zero.
/// A `standing_share` of the commands are all zero (drawn only when the share is set, so that
/// the files without it draw the streams they drew).
pub fn sample_command(cfg: &CommandConfig, rng: &mut impl Rng) -> [f32; 3] {
    if cfg.standing_share > 0.0 && rng.random::<f32>() < cfg.standing_share {
        return [0.0; 3];
    }
    let mut c = [
        uniform(rng, cfg.lin_vel_x),
        uniform(rng, cfg.lin_vel_y),
        uniform(rng, cfg.ang_vel_z),
    ];
    if c[0].hypot(c[1]) < cfg.zero_below {
        c[0] = 0.0;
        c[1] = 0.0;
    }
    c
}

/// legged_gym's heading gain: the yaw-rate command per radian of heading error, 1/s
/// (`_post_physics_step_callback`: `0.5 * wrap_to_pi(heading - yaw)`).
pub const HEADING_GAIN: f32 = 0.5;

/// The world heading a command of `command.heading` walks toward (legged_gym's
/// `commands[:, 3]`), drawn after `command`; none where the file has no heading range or the
/// command is to stand still. No draw is made without the range, so a file without it keeps
/// its random streams.
pub fn sample_heading(cfg: &CommandConfig, command: [f32; 3], rng: &mut impl Rng) -> Option<f32> {
    let range = cfg.heading?;
    let heading = uniform(rng, range);
    (command != [0.0; 3]).then_some(heading)
}

/// The yaw-rate command of a heading command: `HEADING_GAIN` × the heading error `target −
/// yaw` wrapped to [−π, π), within `ang_vel_z` (legged_gym clips it to ±1 rad/s).
pub fn heading_rate(target: f32, yaw: f32, ang_vel_z: [f32; 2]) -> f32 {
    (HEADING_GAIN * wrap_angle(target - yaw)).clamp(ang_vel_z[0], ang_vel_z[1])
}

/// Where a body that followed its velocity commands exactly would stand: the base-frame
/// command (v_x, v_y, ω_z) integrated from the episode's start pose. legged_gym's curriculum
/// demotes a body that walked less than half of |v| · T from its start; under its heading
/// commands a perfect tracker turns once and walks straight, so |v| · T is its distance. Under
/// yaw-rate commands, as here, a perfect tracker walks arcs: with ω_z uniform in ±1 rad/s a
/// body that tracks every command exactly ends less than half its path length from its start
/// in 52 % of 20 s episodes (`tools/curriculum_bias.py`). The distance of this pose
/// from the start is what the curriculum compares with.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct CommandedPose {
    pub x: f32,
    pub y: f32,
    pub yaw: f32,
}

impl CommandedPose {
    /// One step of `dt` under `command`, the yaw advanced first.
    pub fn advance(&mut self, command: [f32; 3], dt: f32) {
        self.yaw += command[2] * dt;
        let (s, c) = self.yaw.sin_cos();
        self.x += (c * command[0] - s * command[1]) * dt;
        self.y += (s * command[0] + c * command[1]) * dt;
    }

    /// Its planar distance from `(x, y)`, m.
    pub fn distance_from(&self, (x, y): (f32, f32)) -> f32 {
        (self.x - x).hypot(self.y - y)
    }
}

/// legged_gym's `_update_terrain_curriculum`: the level after an episode on `level` of `rows`
/// in which the body walked `walked` m from its start, its commands asked for `commanded` m
/// (`CommandedPose`), on a subfield of half-size `half`. Past the last level it goes to a
/// random one; a `uniform_share` of the episodes draw a random one instead of the rule
/// (`task::curriculum::uniform_level`).
pub fn next_level(
    cfg: &LocoCurriculumConfig,
    (level, rows): (usize, usize),
    walked: f32,
    commanded: f32,
    half: f32,
    rng: &mut impl Rng,
) -> usize {
    if let Some(level) = uniform_level(cfg.uniform_share, rows, rng) {
        level
    } else if walked > cfg.promote * half {
        if level + 1 < rows {
            level + 1
        } else {
            rng.random_range(0..rows)
        }
    } else if walked < cfg.demote * commanded {
        level.saturating_sub(1)
    } else {
        level
    }
}

/// The terrain row a body standing `standing` m tall walks at curriculum `level` of `rows`:
/// the level itself, or with a `size_reference` h_ref the level scaled by standing / h_ref
/// and clamped to the grid. The rows' risers, blocks and bumps grow linearly with the level,
/// so a body half as tall meets about half the height at the same level (10 cm stairs are
/// 0.8 of a 12 cm stance, 0.3 of Go2's). A warm-started probe with it (README, "Rows in
/// proportion to the legs") did not lower the falls on the upper levels.
pub fn terrain_row(cfg: &LocoCurriculumConfig, level: usize, rows: usize, standing: f32) -> usize {
    match cfg.size_reference {
        Some(h) => ((level as f32 * standing / h).round() as usize).min(rows - 1),
        None => level.min(rows - 1),
    }
}

/// The grid column env `index` of `num_envs` walks this episode: with `fixed_columns`
/// legged_gym's `terrain_types`, the envs in equal blocks over the `cols` columns, each block
/// keeping its column; else a random column per episode.
pub fn terrain_column(
    cfg: &LocoCurriculumConfig,
    (index, num_envs): (usize, usize),
    cols: usize,
    rng: &mut impl Rng,
) -> usize {
    if cfg.fixed_columns {
        index * cols / num_envs.max(1)
    } else {
        rng.random_range(0..cols)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::LocoConfig;

    fn weights() -> LocoRewardConfig {
        crate::config::parse::<LocoConfig>(
            include_str!("../../configs/quad_loco_small.toml"),
            std::path::Path::new("configs/quad_loco_small.toml"),
        )
        .unwrap()
        .reward
    }

    fn standing() -> LocoState {
        LocoState {
            gravity: [0.0, 0.0, -1.0],
            base_height: 0.3,
            height_target: 0.3,
            limits: [[-1.0, 1.0]; JOINTS],
            contact: [true; LEGS],
            knee_clearance: [0.15; LEGS],
            dt: 0.02,
            ..LocoState::default()
        }
    }

    /// A `standing_share` of the commands stand still, turning included; the others keep
    /// their ranges.
    #[test]
    fn a_share_of_the_commands_stands_still() {
        use rand::SeedableRng;
        let mut cfg = crate::config::parse::<LocoConfig>(
            include_str!("../../configs/quad_loco_small.toml"),
            std::path::Path::new("configs/quad_loco_small.toml"),
        )
        .unwrap()
        .command;
        cfg.standing_share = 0.3;
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        let draws: Vec<[f32; 3]> = (0..10_000)
            .map(|_| sample_command(&cfg, &mut rng))
            .collect();
        let still = draws.iter().filter(|c| **c == [0.0; 3]).count() as f32 / 1e4;
        assert!((still - 0.3).abs() < 0.02, "{still}");
        let turning = draws
            .iter()
            .filter(|c| c[2] != 0.0)
            .all(|c| c[2].abs() <= 1.0);
        assert!(turning);
        cfg.standing_share = 0.0;
        assert!((0..1000).all(|_| sample_command(&cfg, &mut rng)[2] != 0.0));
    }

    /// A heading command turns the short way at half a radian per second per radian of
    /// error, within the yaw-rate range; a body that tracks it ends facing its heading and
    /// walks straight there. Without the range no heading is drawn and the stream is as it was.
    #[test]
    fn heading_commands_turn_the_short_way_and_then_walk_straight() {
        use rand::SeedableRng;
        use std::f32::consts::PI;
        let range = [-1.0, 1.0];
        assert!((heading_rate(0.4, 0.0, range) - 0.2).abs() < 1e-6);
        assert!((heading_rate(-2.5, 2.5, range) - 0.5 * (2.0 * PI - 5.0)).abs() < 1e-5);
        assert!((heading_rate(PI - 0.1, -PI + 0.1, range) + 0.1).abs() < 1e-5);
        assert_eq!(heading_rate(3.0, 0.0, range), 1.0);
        let mut pose = CommandedPose::default();
        for _ in 0..1000 {
            let w = heading_rate(1.0, pose.yaw, range);
            pose.advance([0.5, 0.0, w], 0.02);
        }
        assert!((pose.yaw - 1.0).abs() < 1e-3, "{}", pose.yaw);
        let mut cfg = crate::config::parse::<LocoConfig>(
            include_str!("../../configs/quad_loco_small.toml"),
            std::path::Path::new("configs/quad_loco_small.toml"),
        )
        .unwrap()
        .command;
        cfg.heading = None;
        let mut a = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        let mut b = a.clone();
        assert_eq!(sample_heading(&cfg, [0.5, 0.0, 0.0], &mut a), None);
        assert_eq!(a.random::<u64>(), b.random::<u64>());
        cfg.heading = Some([-PI, PI]);
        let h = sample_heading(&cfg, [0.5, 0.0, 0.0], &mut a);
        assert!(h.is_some_and(|h| (-PI..=PI).contains(&h)), "{h:?}");
        assert_eq!(sample_heading(&cfg, [0.0; 3], &mut a), None);
    }

    /// A body that does what it is told earns both tracking kernels in full; one that walks
    /// at 1 m/s against a zero command earns exp(−1/σ) of the linear one.
    #[test]
    fn tracking_is_one_on_command_and_falls_off_with_the_error() {
        let mut s = standing();
        s.command = [0.6, -0.2, 0.5];
        s.lin_vel = [0.6, -0.2, 0.0];
        s.ang_vel = [0.0, 0.0, 0.5];
        assert_eq!(tracking_lin_vel(&s, 0.25), 1.0);
        assert_eq!(tracking_ang_vel(&s, 0.25), 1.0);
        s.command = [0.0; 3];
        s.lin_vel = [1.0, 0.0, 0.0];
        assert!((tracking_lin_vel(&s, 0.25) - (-4.0f32).exp()).abs() < 1e-6);
    }

    /// Each penalty is zero for a level body standing still at rest inside its limits, and
    /// positive for the motion it names.
    #[test]
    fn penalties_are_zero_at_rest_and_grow_with_what_they_name() {
        let s = standing();
        for f in [
            lin_vel_z,
            ang_vel_xy,
            orientation,
            base_height,
            torques,
            dof_acc,
        ] {
            assert_eq!(f(&s), 0.0);
        }
        assert_eq!(action_rate(&s), 0.0);
        assert_eq!(dof_pos_limits(&s, 0.9), 0.0);
        let mut m = standing();
        m.lin_vel[2] = 0.5;
        m.ang_vel = [0.3, -0.4, 0.0];
        m.gravity = [0.6, 0.0, -0.8];
        m.base_height = 0.2;
        m.torques[3] = 2.0;
        m.qd[5] = 0.1;
        m.action[7] = 0.5;
        m.q[0] = 0.95;
        m.knee_clearance = [-0.01, 0.1, -0.001, 0.1];
        assert!((lin_vel_z(&m) - 0.25).abs() < 1e-6);
        assert!((ang_vel_xy(&m) - 0.25).abs() < 1e-6);
        assert!((orientation(&m) - 0.36).abs() < 1e-6);
        assert!((base_height(&m) - 0.01).abs() < 1e-6);
        assert_eq!(torques(&m), 4.0);
        assert!((dof_acc(&m) - 25.0).abs() < 1e-3);
        assert_eq!(action_rate(&m), 0.25);
        assert!((dof_pos_limits(&m, 0.9) - 0.05).abs() < 1e-6);
        assert_eq!(collision(&m), 2.0);
    }

    /// Feet landing after 0.7 s in the air earn 0.2 s each over a 0.5 s swing, only while the
    /// body is told to move; the gait term counts feet in the phase the clock asks.
    #[test]
    fn air_time_pays_at_landing_and_gait_follows_the_clock() {
        let mut s = standing();
        s.command = [0.5, 0.0, 0.0];
        s.first_contact = [true, false, false, true];
        s.air_time = [0.7, 0.0, 0.0, 0.7];
        s.swing_s = 0.5;
        assert!((feet_air_time(&s, 0.2) - 0.4).abs() < 1e-6);
        s.stance = [true, false, false, true];
        s.contact = [true, false, true, true];
        assert_eq!(gait(&s, 0.2), 0.75);
        s.command = [0.0; 3];
        assert_eq!(feet_air_time(&s, 0.2), 0.0);
        assert_eq!(gait(&s, 0.2), 0.75);
        s.contact = [true; LEGS];
        assert_eq!(gait(&s, 0.2), 1.0);
    }

    /// A swinging foot at the clock's height costs nothing, one dragged along the ground
    /// costs swing · (h · swing)², and a body told to stand is not asked.
    #[test]
    fn clearance_follows_the_clock_while_moving() {
        let mut s = standing();
        s.command = [0.5, 0.0, 0.0];
        s.swing = [1.0, 0.0, 0.0, 0.5];
        s.swing_clearance = [0.06, 0.0, 0.0, 0.03];
        assert!(feet_clearance(&s, 0.2, 0.2, false).abs() < 1e-9);
        s.swing_clearance = [0.0; LEGS];
        let want = 1.0 * 0.06f32.powi(2) + 0.5 * 0.03f32.powi(2);
        assert!((feet_clearance(&s, 0.2, 0.2, false) - want).abs() < 1e-7);
        assert!((feet_clearance(&s, 0.2, 0.2, true) - want).abs() < 1e-7);
        s.command = [0.0; 3];
        assert_eq!(feet_clearance(&s, 0.2, 0.2, false), 0.0);
    }

    /// Tracking pulls a foot lifted over the clock's height back down; `at_least` lets it be.
    #[test]
    fn a_floor_lets_a_foot_rise_over_the_clock() {
        let mut s = standing();
        s.command = [0.5, 0.0, 0.0];
        s.swing = [1.0, 0.0, 0.0, 0.5];
        s.swing_clearance = [0.16, 0.0, 0.0, 0.03];
        assert!((feet_clearance(&s, 0.2, 0.2, false) - 0.1f32.powi(2)).abs() < 1e-7);
        assert!(feet_clearance(&s, 0.2, 0.2, true) < 1e-12);
    }

    /// Knees a standing-height margin over the ground cost nothing; one half-way down costs a
    /// quarter, one on the ground one, one below it no more.
    #[test]
    fn knee_clearance_rises_as_a_knee_comes_down() {
        let mut s = standing();
        s.knee_clearance = [0.06, 0.2, 0.0, 0.03];
        let want = 1.0 + 0.25;
        assert!((knee_clearance(&s, 0.2) - want).abs() < 1e-6);
        s.knee_clearance[2] = -0.05;
        assert!((knee_clearance(&s, 0.2) - want).abs() < 1e-6);
        s.knee_clearance = [0.15; LEGS];
        assert_eq!(knee_clearance(&s, 0.2), 0.0);
    }

    /// The shipped weights pay a body tracking its command while standing level, and clip a
    /// falling, flailing one at zero.
    #[test]
    fn the_shipped_sum_pays_tracking_and_clips_at_zero() {
        let w = weights();
        let mut s = standing();
        s.command = [0.5, 0.0, 0.0];
        s.lin_vel = [0.5, 0.0, 0.0];
        let (r, lin) = reward(&w, 0.2, &s);
        assert!(r > 0.0 && lin == 1.0);
        s.lin_vel = [-1.0, 1.0, 2.0];
        s.ang_vel = [5.0, 5.0, 0.0];
        s.knee_clearance = [-0.01; LEGS];
        assert_eq!(reward(&w, 0.2, &s).0, 0.0);
    }

    /// The termination penalty is paid on the step of a fall, below the `only_positive` clip
    /// (a flailing step clipped at zero pays it in full), and not at all where it is 0.
    #[test]
    fn a_fall_pays_the_termination_penalty_below_the_clip() {
        let mut w = weights();
        w.termination = -400.0;
        let mut s = standing();
        s.command = [0.5, 0.0, 0.0];
        s.lin_vel = [-1.0, 1.0, 2.0];
        s.ang_vel = [5.0, 5.0, 0.0];
        assert_eq!(reward(&w, 0.2, &s).0, 0.0);
        s.fell = true;
        assert!((reward(&w, 0.2, &s).0 + 400.0 * s.dt).abs() < 1e-6);
        w.termination = 0.0;
        assert_eq!(reward(&w, 0.2, &s).0, 0.0);
    }

    #[test]
    fn curriculum_promotes_far_walkers_and_demotes_short_ones() {
        let cfg = LocoCurriculumConfig {
            promote: 1.0,
            demote: 0.5,
            size_reference: None,
            fixed_columns: false,
            uniform_share: 0.0,
        };
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(0);
        use rand::SeedableRng;
        assert_eq!(next_level(&cfg, (3, 10), 6.0, 10.0, 5.0, &mut rng), 4);
        assert_eq!(next_level(&cfg, (3, 10), 4.0, 10.0, 5.0, &mut rng), 2);
        assert_eq!(next_level(&cfg, (3, 10), 4.0, 6.0, 5.0, &mut rng), 3);
        assert!(next_level(&cfg, (9, 10), 6.0, 10.0, 5.0, &mut rng) < 10);
        let uniform = LocoCurriculumConfig {
            uniform_share: 1.0,
            ..cfg
        };
        let drawn: Vec<usize> = (0..200)
            .map(|_| next_level(&uniform, (3, 10), 0.0, 10.0, 5.0, &mut rng))
            .collect();
        assert!(drawn.contains(&0) && drawn.contains(&9), "{drawn:?}");
    }

    /// Without a reference every body walks its level's row; with one, a body half as tall
    /// walks half the level's row, a taller one a harder row, never past the last.
    #[test]
    fn terrain_rows_scale_with_the_bodys_height() {
        let mut cfg = LocoCurriculumConfig {
            promote: 0.8,
            demote: 0.5,
            size_reference: None,
            fixed_columns: false,
            uniform_share: 0.0,
        };
        assert_eq!(terrain_row(&cfg, 6, 10, 0.15), 6);
        assert_eq!(terrain_row(&cfg, 12, 10, 0.3), 9);
        cfg.size_reference = Some(0.3);
        assert_eq!(terrain_row(&cfg, 6, 10, 0.3), 6);
        assert_eq!(terrain_row(&cfg, 6, 10, 0.15), 3);
        assert_eq!(terrain_row(&cfg, 6, 10, 0.39), 8);
        assert_eq!(terrain_row(&cfg, 6, 10, 0.6), 9);
        assert_eq!(terrain_row(&cfg, 0, 10, 0.6), 0);
    }

    /// With fixed columns an env walks the same column in every episode and the envs fill
    /// the columns in equal blocks; without, one env's episodes visit many columns.
    #[test]
    fn fixed_columns_keep_each_env_on_one_kind() {
        use rand::SeedableRng;
        let mut cfg = LocoCurriculumConfig {
            promote: 0.8,
            demote: 0.5,
            size_reference: None,
            fixed_columns: true,
            uniform_share: 0.0,
        };
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(0);
        let mut per_column = [0; 10];
        for i in 0..1000 {
            let c = terrain_column(&cfg, (i, 1000), 10, &mut rng);
            assert_eq!(terrain_column(&cfg, (i, 1000), 10, &mut rng), c);
            per_column[c] += 1;
        }
        assert_eq!(per_column, [100; 10]);
        cfg.fixed_columns = false;
        let seen: std::collections::HashSet<usize> = (0..50)
            .map(|_| terrain_column(&cfg, (3, 1000), 10, &mut rng))
            .collect();
        assert!(seen.len() > 5, "{seen:?}");
    }

    /// A body told to walk a circle was asked to end where it began; one told to walk
    /// straight, |v| · T away; one told to walk sideways while turning, on an arc's chord.
    #[test]
    fn the_commanded_pose_follows_arcs_not_path_length() {
        let walk = |command: [f32; 3], seconds: f32| {
            let mut p = CommandedPose::default();
            for _ in 0..(seconds / 0.02).round() as usize {
                p.advance(command, 0.02);
            }
            p.distance_from((0.0, 0.0))
        };
        let circle = walk([0.5, 0.0, std::f32::consts::TAU / 10.0], 10.0);
        assert!(circle < 0.05, "{circle}");
        let straight = walk([0.6, -0.3, 0.0], 10.0);
        assert!(
            (straight - 0.6f32.hypot(0.3) * 10.0).abs() < 1e-3,
            "{straight}"
        );
        let chord = 2.0 * (0.5 / 0.5) * (0.5f32 * 4.0 / 2.0).sin();
        let arc = walk([0.0, 0.5, 0.5], 4.0);
        assert!((arc - chord).abs() < 0.02, "{arc} against {chord}");
    }
}
