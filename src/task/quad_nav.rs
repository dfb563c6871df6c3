//! The quadruped navigation experts' route command (paper §IV-A, with xnav's privileged route
//! hint): the velocity command a walker following the route hint would be given. It fills the
//! command slot of the locomotion observation, so that an expert warm-started from a
//! locomotion policy walks the route from its first iteration, and the locomotion reward
//! tracks it; the navigation reward (`task::reward`) pays for reaching the goal and resting.

/// Within this share of the goal tolerance of the goal's route, the command is zero: stand.
pub const STOP_SHARE: f32 = 0.5;
/// The forward command ramps from zero there up to v_ref over this share of the tolerance.
pub const RAMP_SHARE: f32 = 1.0;
/// Yaw-rate command per radian of heading error to the route, 1/s.
pub const YAW_GAIN: f32 = 2.0;

/// The command (v_x, v_y, ω_z) at `remaining` m of route from the goal, the route's
/// direction `direction` in the base frame (of any length; zero at the goal): v_x = v_ref ·
/// ramp · max(0, cos θ), θ the heading error, ramp rising from 0 at `STOP_SHARE` tolerances
/// of route to 1 at `STOP_SHARE + RAMP_SHARE`, and zero below `zero_below` (the locomotion
/// task's stand); ω_z = `YAW_GAIN` θ within ± `max_yaw_rate`, zero inside the tolerance (no
/// turning at the goal); v_y = 0.
pub fn route_command(
    remaining: f32,
    direction: (f32, f32),
    v_ref: f32,
    tolerance: f32,
    max_yaw_rate: f32,
    zero_below: f32,
) -> [f32; 3] {
    let theta = if direction.0 == 0.0 && direction.1 == 0.0 {
        0.0
    } else {
        direction.1.atan2(direction.0)
    };
    let ramp = ((remaining - STOP_SHARE * tolerance) / (RAMP_SHARE * tolerance)).clamp(0.0, 1.0);
    let v = v_ref * ramp * theta.cos().max(0.0);
    let v = if v < zero_below { 0.0 } else { v };
    let w = if remaining > tolerance {
        (YAW_GAIN * theta).clamp(-max_yaw_rate, max_yaw_rate)
    } else {
        0.0
    };
    [v, 0.0, w]
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Far from the goal and facing the route it walks at v_ref without turning; facing away it
    /// turns on the spot the short way; inside the tolerance it creeps on without turning, and
    /// stands once the ramped speed falls below the stand threshold.
    #[test]
    fn the_route_command_walks_turns_and_stands() {
        assert_eq!(
            route_command(3.0, (1.0, 0.0), 0.8, 0.5, 1.0, 0.2),
            [0.8, 0.0, 0.0]
        );
        let behind_left = route_command(3.0, (-0.6, 0.8), 0.8, 0.5, 1.0, 0.2);
        assert_eq!(behind_left, [0.0, 0.0, 1.0]);
        let right = route_command(3.0, (0.8, -0.6), 0.8, 0.5, 1.0, 0.2);
        assert!(
            (right[0] - 0.64).abs() < 1e-5 && right[2] == -1.0,
            "{right:?}"
        );
        // Inside the tolerance it creeps on without turning (0.3 of v_ref at 0.4 m), stands
        // where that falls below the stand threshold (0.8 of it, off the route), and stands
        // within half the tolerance.
        let creep = route_command(0.4, (1.0, 0.0), 0.8, 0.5, 1.0, 0.2);
        assert!(
            (creep[0] - 0.24).abs() < 1e-5 && creep[2] == 0.0,
            "{creep:?}"
        );
        assert_eq!(route_command(0.4, (0.8, 0.6), 0.8, 0.5, 1.0, 0.2), [0.0; 3]);
        assert_eq!(
            route_command(0.25, (1.0, 0.0), 0.8, 0.5, 1.0, 0.2),
            [0.0; 3]
        );
        assert_eq!(route_command(0.0, (0.0, 0.0), 0.8, 0.5, 1.0, 0.2), [0.0; 3]);
        // Ramping: half-way up the ramp, half of v_ref (above the stand threshold).
        let ramp = route_command(0.5, (1.0, 0.0), 0.8, 0.5, 1.0, 0.2);
        assert!((ramp[0] - 0.4).abs() < 1e-5 && ramp[2] == 0.0);
    }
}
