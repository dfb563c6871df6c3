//! The wheeled body in rapier: it tracks commands within its limits, mass slows it, obstacles
//! stop it, and it stays upright.

use xnav::config::SubstepMode;
use xnav::embodiment::{WheeledBody, WheeledShape};
use xnav::physics::WheeledSim;
use xnav::terrain::{Obstacle, ObstacleShape};

fn sim(body: &WheeledBody, mode: SubstepMode) -> WheeledSim {
    let mut s = WheeledSim::new(body, mode, 0.02, 4);
    s.set_dynamics(body.mass, 1.0);
    s.place(5.0, 5.0, 0.0);
    s
}

fn body(mass: f32, lin_acc: f32) -> WheeledBody {
    WheeledBody::new(
        WheeledShape::Box,
        mass,
        0.42,
        0.31,
        0.18,
        2.0,
        4.0,
        lin_acc,
        20.0,
    )
}

/// Stated: a body rated for acceleration `a` reaches 95 % of a 1 m/s command within
/// `1/a + 0.2 s` (the ramp plus four time constants of the velocity loop), and overshoots by
/// less than 5 %.
#[test]
fn reaches_one_metre_per_second_within_the_stated_time() {
    for mode in [SubstepMode::Steps, SubstepMode::Solver] {
        for (mass, acc) in [(2.8, 0.9), (10.3, 1.0), (18.4, 20.0), (30.0, 3.0)] {
            let mut s = sim(&body(mass, acc), mode);
            let mut reached = None;
            let mut peak = 0.0f32;
            for k in 1..=200 {
                s.step((1.0, 0.0));
                let v = s.velocity().0;
                peak = peak.max(v);
                if reached.is_none() && v >= 0.95 {
                    reached = Some(k as f32 * 0.02);
                }
            }
            let limit = 1.0 / acc + 0.2;
            let t = reached.unwrap_or_else(|| panic!("{mode:?} {mass} kg never reached 1 m/s"));
            assert!(t <= limit, "{mode:?} {mass} kg: {t} s > {limit} s");
            assert!(peak < 1.05, "{mode:?} {mass} kg overshoots to {peak}");
            assert!((s.velocity().0 - 1.0).abs() < 0.01, "settles at 1 m/s");
        }
    }
}

#[test]
fn a_heavier_body_accelerates_more_slowly_under_the_same_motor_limit() {
    let speed_after = |mass: f32| {
        let mut b = body(mass, 10.0);
        b.max_force = 10.0;
        let mut s = sim(&b, SubstepMode::Solver);
        for _ in 0..10 {
            s.step((2.0, 0.0));
        }
        s.velocity().0
    };
    let (light, heavy) = (speed_after(5.0), speed_after(20.0));
    assert!(
        heavy < 0.5 * light,
        "5 kg: {light} m/s, 20 kg: {heavy} m/s after 0.2 s"
    );
    // F = m a: 10 N on 20 kg for 0.2 s gives 0.1 m/s.
    assert!((heavy - 0.1).abs() < 0.02, "20 kg under 10 N: {heavy} m/s");
}

#[test]
fn added_mass_slows_the_response() {
    let b = body(10.0, 2.0);
    let speed = |mass: f32| {
        let mut s = WheeledSim::new(&b, SubstepMode::Solver, 0.02, 4);
        s.set_dynamics(mass, 1.0);
        s.place(5.0, 5.0, 0.0);
        for _ in 0..10 {
            s.step((2.0, 0.0));
        }
        s.velocity().0
    };
    assert!(speed(15.0) < 0.8 * speed(10.0));
}

#[test]
fn a_body_driven_into_a_box_stops_at_it_and_stays_upright() {
    let wall = Obstacle {
        shape: ObstacleShape::Box { hx: 0.5, hy: 2.0 },
        x: 7.0,
        y: 5.0,
        yaw: 0.0,
        height: 0.5,
    };
    for mode in [SubstepMode::Steps, SubstepMode::Solver] {
        let b = body(18.4, 20.0);
        let mut s = WheeledSim::new(&b, mode, 0.02, 4);
        s.set_dynamics(b.mass, 1.25);
        s.set_obstacles(&[wall]);
        s.place(4.0, 5.0, 0.3);
        let mut touched = false;
        let mut front = 0.0f32;
        for _ in 0..300 {
            touched |= s.step((2.0, 0.0));
            let (x, y, yaw) = s.pose();
            // The box's front face is at x = 6.5; the body's corners reach this far ahead.
            let reach = 0.5 * (b.length * yaw.cos().abs() + b.width * yaw.sin().abs());
            front = front.max(x + reach);
            assert!(y.is_finite());
        }
        assert!(touched, "{mode:?}: the contact was reported");
        assert!(front <= 6.5 + 0.02, "{mode:?}: front reached {front}");
        let (x, _, _) = s.pose();
        assert!(x < 6.5, "{mode:?}: the centre stays before the face");
        let q = *s.world().bodies[s.base_handle()].rotation();
        assert!(
            q.x.abs() < 1e-4 && q.y.abs() < 1e-4,
            "{mode:?}: tilted {q:?}"
        );
    }
}

#[test]
fn turns_in_place_at_the_commanded_rate() {
    let mut s = sim(&body(10.0, 2.0), SubstepMode::Solver);
    for _ in 0..100 {
        s.step((0.0, 1.5));
    }
    let (vx, _, wz) = s.velocity();
    assert!((wz - 1.5).abs() < 0.02, "ω = {wz}");
    assert!(vx.abs() < 0.01);
}
