//! `xnav run`'s protocol: malformed, truncated, out-of-order and late frames get their error
//! replies and the loop stays up; a silent robot is told to stop; the commands are the ones
//! the in-process policy gives for the same observations; and the simulated robot over
//! loopback runs the evaluation's trials to the same results as `xnav eval`.

mod common;

use std::io::{Read, Write};
use std::net::{SocketAddr, TcpStream};
use std::time::Duration;
use xnav::config::WheelConfig;
use xnav::embodiment::named;
use xnav::env::RaySource;
use xnav::eval::{evaluate, CameraChoice, Protocol, RobotChoice};
use xnav::obs::SensorLayout;
use xnav::policy::{Embodiment, NavActPolicy, Policy};
use xnav::runtime::protocol::{
    read_message, write_message, DepthEncoding, DepthHeader, ErrorCode, FrameHeader, GoalFrame,
    Mount, Odom, Reply, VERSION,
};
use xnav::runtime::{bind, serve, RemotePolicy, ServeOptions, Session, SessionConfig};

const TIMEOUT: Duration = Duration::from_millis(300);

fn jackal() -> Embodiment {
    let r = named("jackal").unwrap();
    Embodiment {
        body: r.body.clone(),
        ray_origin: (r.config.camera.x, r.config.camera.y),
        walked: false,
    }
}

fn session() -> Session {
    let cfg = WheelConfig::shipped();
    Session::new(
        Box::new(NavActPolicy::shipped().unwrap()),
        SessionConfig {
            robot: jackal(),
            control_dt: cfg.env.control_dt,
            ground_threshold: cfg.sensors.ground_threshold,
            max_age: 0.1,
        },
    )
}

/// A runtime serving `sessions` connections on a free loopback port.
fn runtime(sessions: usize) -> (SocketAddr, std::thread::JoinHandle<xnav::runtime::Latency>) {
    let listener = bind("127.0.0.1:0".parse().unwrap()).unwrap();
    let addr = listener.local_addr().unwrap();
    let handle = std::thread::spawn(move || {
        let opts = ServeOptions {
            timeout: TIMEOUT,
            sessions: Some(sessions),
        };
        serve(listener, &opts, session).unwrap()
    });
    (addr, handle)
}

fn frame(seq: u64, stamp: f64, goal: [f32; 2], ranges: Vec<f32>) -> FrameHeader {
    FrameHeader {
        kind: "frame".into(),
        version: VERSION,
        seq,
        stamp,
        episode: 0,
        goal,
        goal_frame: GoalFrame::Base,
        v_ref: 0.6,
        odom: Odom {
            v: 0.1,
            w: 0.0,
            ..Odom::default()
        },
        depth: None,
        ranges: Some(ranges),
    }
}

fn reply(s: &mut TcpStream) -> Reply {
    let (h, p) = read_message(s).unwrap();
    assert!(p.is_empty());
    serde_json::from_slice(&h).unwrap()
}

fn ask(s: &mut TcpStream, f: &FrameHeader, payload: &[u8]) -> Reply {
    write_message(s, f, payload).unwrap();
    reply(s)
}

fn code(r: &Reply) -> Option<ErrorCode> {
    match r {
        Reply::Error { code, .. } => Some(*code),
        Reply::Command { .. } => None,
    }
}

fn raw(s: &mut TcpStream, header: &[u8], payload: &[u8]) {
    let mut b = (header.len() as u32).to_le_bytes().to_vec();
    b.extend_from_slice(header);
    b.extend_from_slice(&(payload.len() as u32).to_le_bytes());
    b.extend_from_slice(payload);
    s.write_all(&b).unwrap();
}

#[test]
fn bad_frames_get_errors_and_the_loop_stays_up() {
    let (addr, server) = runtime(3);
    let mut s = TcpStream::connect(addr).unwrap();
    s.set_read_timeout(Some(Duration::from_secs(10))).unwrap();
    let rays = vec![3.0; 128];
    let ok = ask(&mut s, &frame(1, 10.0, [2.0, 0.5], rays.clone()), &[]);
    assert!(matches!(ok, Reply::Command { seq: Some(1), .. }), "{ok:?}");

    raw(&mut s, b"{not json", &[]);
    assert_eq!(code(&reply(&mut s)), Some(ErrorCode::Malformed));
    raw(&mut s, br#"{"type":"frame","version":2,"seq":2}"#, &[]);
    assert_eq!(code(&reply(&mut s)), Some(ErrorCode::Version));
    raw(
        &mut s,
        br#"{"type":"frame","version":1,"seq":2,"stamp":10.0}"#,
        &[],
    );
    assert_eq!(code(&reply(&mut s)), Some(ErrorCode::Malformed));
    let short = frame(2, 10.02, [2.0, 0.5], vec![3.0; 100]);
    assert_eq!(code(&ask(&mut s, &short, &[])), Some(ErrorCode::Malformed));
    let mut nan = frame(2, 10.02, [f32::NAN, 0.5], rays.clone());
    nan.goal[0] = f32::NAN;
    raw(&mut s, &serde_json::to_vec(&nan).unwrap(), &[]);
    assert_eq!(code(&reply(&mut s)), Some(ErrorCode::Malformed));
    let mut image = frame(2, 10.02, [2.0, 0.5], rays.clone());
    image.ranges = None;
    image.depth = Some(DepthHeader {
        width: 16,
        height: 8,
        encoding: DepthEncoding::Millimetres,
        hfov: Some(1.5),
        fx: None,
        mount: Mount {
            x: 0.2,
            y: 0.0,
            z: 0.3,
            pitch: 0.0,
        },
    });
    assert_eq!(
        code(&ask(&mut s, &image, &[0u8; 16 * 8])),
        Some(ErrorCode::Malformed),
        "half the payload a 16 × 8 u16 image needs"
    );
    assert_eq!(code(&ask(&mut s, &image, &[0u8; 16 * 8 * 2])), None);
    let again = frame(2, 10.04, [2.0, 0.5], rays.clone());
    assert_eq!(code(&ask(&mut s, &again, &[])), Some(ErrorCode::OutOfOrder));
    // Sent at once but stamped a second before the previous frame: a second late.
    let late = frame(3, 9.0, [2.0, 0.5], rays.clone());
    assert_eq!(code(&ask(&mut s, &late, &[])), Some(ErrorCode::Late));
    let fine = ask(&mut s, &frame(4, 10.06, [2.0, 0.5], rays.clone()), &[]);
    assert!(
        matches!(fine, Reply::Command { seq: Some(4), .. }),
        "{fine:?}"
    );

    // Silence: one stop command, without a seq.
    std::thread::sleep(TIMEOUT * 2);
    match reply(&mut s) {
        Reply::Command {
            seq: None,
            v,
            w,
            reason,
            ..
        } => assert!(v == 0.0 && w == 0.0 && reason.is_some()),
        r => panic!("expected a stop, got {r:?}"),
    }
    drop(s);

    // A truncated message, then a length over the limit: each closes only its own connection.
    let mut t = TcpStream::connect(addr).unwrap();
    t.write_all(&100u32.to_le_bytes()).unwrap();
    t.write_all(b"{\"type\"").unwrap();
    drop(t);
    let mut u = TcpStream::connect(addr).unwrap();
    u.set_read_timeout(Some(Duration::from_secs(10))).unwrap();
    u.write_all(&u32::MAX.to_le_bytes()).unwrap();
    assert_eq!(code(&reply(&mut u)), Some(ErrorCode::Malformed));
    let mut rest = Vec::new();
    assert_eq!(
        u.read_to_end(&mut rest).unwrap(),
        0,
        "the connection is closed"
    );
    let latency = server.join().unwrap();
    assert_eq!(
        latency.samples.len(),
        3,
        "three frames were answered with a command"
    );
}

#[test]
fn the_runtime_commands_what_the_policy_commands_in_process() {
    let (addr, server) = runtime(1);
    let mut s = TcpStream::connect(addr).unwrap();
    s.set_read_timeout(Some(Duration::from_secs(10))).unwrap();
    let robot = jackal();
    let mut local = NavActPolicy::shipped().unwrap();
    local.reset(std::slice::from_ref(&robot), 0.02);
    let layout = SensorLayout::wheeled(0);
    let mut row = vec![0.0; layout.len];
    for k in 0..40u64 {
        let t = k as f32;
        let rays: Vec<f32> = (0..128)
            .map(|i| 0.2 + (0.5 * t + 0.1 * i as f32).sin().abs() * 7.0)
            .collect();
        let goal = [3.0 - 0.05 * t, 1.0 - 0.03 * t];
        let mut f = frame(k + 1, 0.02 * t as f64, goal, rays.clone());
        f.odom.v = 0.3 + 0.01 * t;
        f.odom.w = -0.2;
        let remote = match ask(&mut s, &f, &[]) {
            Reply::Command { v, w, .. } => (v, w),
            r => panic!("frame {k}: {r:?}"),
        };
        row[layout.proprio.clone()].copy_from_slice(&[f.odom.v, f.odom.w]);
        row[layout.goal.clone()].copy_from_slice(&goal);
        row[layout.v_ref] = f.v_ref;
        row[layout.rays.clone()].copy_from_slice(&rays);
        let mut here = [0.0; 2];
        local.act(&layout, &row, &[true], &mut here);
        assert!(
            (remote.0 - here[0]).abs() < 1e-5 && (remote.1 - here[1]).abs() < 1e-5,
            "frame {k}: runtime {remote:?}, in process {here:?}"
        );
    }
    drop(s);
    server.join().unwrap();
}

#[test]
fn a_goal_in_the_odometry_frame_is_the_same_goal_in_the_base_frame() {
    let (addr, server) = runtime(2);
    let rays = vec![4.0; 128];
    let mut answers = Vec::new();
    for odom_frame in [false, true] {
        let mut s = TcpStream::connect(addr).unwrap();
        s.set_read_timeout(Some(Duration::from_secs(10))).unwrap();
        // The base at (1, 2) facing +y; the goal 2 m ahead and 1 m to its left.
        let mut f = frame(1, 0.0, [2.0, 1.0], rays.clone());
        if odom_frame {
            f.goal_frame = GoalFrame::Odom;
            f.goal = [0.0, 4.0];
            f.odom.x = 1.0;
            f.odom.y = 2.0;
            f.odom.yaw = std::f32::consts::FRAC_PI_2;
        }
        match ask(&mut s, &f, &[]) {
            Reply::Command { v, w, .. } => answers.push((v, w)),
            r => panic!("{r:?}"),
        }
    }
    server.join().unwrap();
    let (a, b) = (answers[0], answers[1]);
    assert!(
        (a.0 - b.0).abs() < 1e-4 && (a.1 - b.1).abs() < 1e-4,
        "{a:?} vs {b:?}"
    );
}

#[test]
fn the_simulated_robot_over_loopback_reproduces_the_evaluation() {
    let trials = 3;
    let cfg = WheelConfig::shipped();
    let protocol = Protocol::new(trials, 0, CameraChoice::Sim);
    let robots = vec![(
        "jackal".to_string(),
        RobotChoice::Named(named("jackal").unwrap()),
    )];
    let mut local = NavActPolicy::shipped().unwrap();
    let here = evaluate(
        &cfg,
        &protocol,
        &robots,
        &mut local,
        RaySource::RenderedCamera,
        None,
    )
    .unwrap();
    let (addr, server) = runtime(trials);
    let mut remote = RemotePolicy::connect(addr, None).unwrap();
    let there = evaluate(
        &cfg,
        &protocol,
        &robots,
        &mut remote,
        RaySource::RenderedCamera,
        None,
    )
    .unwrap();
    assert!(remote.failure.is_none(), "{:?}", remote.failure);
    // The last trial's robot leaves with the policy.
    drop(remote);
    let latency = server.join().unwrap();
    assert!(!latency.samples.is_empty());
    let (a, b) = (&here[0], &there[0]);
    assert_eq!(a.trials, b.trials);
    assert_eq!(a.sr, b.sr, "in process {a:?}\nover loopback {b:?}");
    assert!((a.spl - b.spl).abs() < 1e-3, "SPL {} vs {}", a.spl, b.spl);
    assert!(
        (a.path_length_m - b.path_length_m).abs() < 1e-3,
        "path length {} vs {}",
        a.path_length_m,
        b.path_length_m
    );
}

/// The runtime refuses, in one line with status 2, what a robot cannot run: a quadruped (no
/// general policy for legs yet) and an expert (it reads privileged observations).
#[test]
fn run_refuses_legs_and_experts_in_one_line() {
    for (args, must) in [
        (vec!["run", "--robot", "go2"], "go2 is a quadruped"),
        (vec!["run", "--policy", "wheel-expert"], "privileged"),
    ] {
        let (code, _, stderr) = common::xnav(&args);
        assert_eq!(code, 2, "{args:?}: {stderr}");
        assert_eq!(stderr.trim().lines().count(), 1, "{stderr}");
        assert!(stderr.contains(must), "{args:?}: {stderr}");
    }
}
