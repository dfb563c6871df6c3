//! One robot's session with `xnav run`: each frame it sends is checked, turned into the
//! observation row `xnav eval` builds in simulation (its odometry as proprioception, the goal
//! in the base frame, the reference speed, the unified rays from its depth image by the
//! §IV-B1 conversion), and answered with the policy's command. The policy keeps its state
//! between frames exactly as in evaluation: it is the same `Policy`, driving one env.

use super::protocol::{
    DepthEncoding, DepthHeader, ErrorCode, FrameHeader, GoalFrame, Reply, VERSION,
};
use crate::obs::{SensorLayout, RAYS, RAY_MAX, RAY_MIN};
use crate::policy::{Embodiment, Policy};
use crate::sensors::{CameraMount, CameraSpec, DepthCamera, DepthToRays};
use crate::task::Episode;

/// Widest and tallest image accepted.
const MAX_SIDE: usize = 4096;

/// What a session is set up with.
pub struct SessionConfig {
    /// The robot the policy drives (its limits and size).
    pub robot: Embodiment,
    /// The control step the policy was trained for, s.
    pub control_dt: f32,
    /// Depth points lower than this above the floor count as floor (§IV-B1), m.
    pub ground_threshold: f32,
    /// A frame that arrives more than this behind the robot's clock is refused, s.
    pub max_age: f64,
}

/// The conversion of one camera's images, kept while the camera stays the same.
struct Converter {
    header: DepthHeader,
    unify: DepthToRays,
    depth: Vec<f32>,
}

pub struct Session {
    policy: Box<dyn Policy>,
    cfg: SessionConfig,
    layout: SensorLayout,
    row: Vec<f32>,
    episode: Option<u64>,
    last_seq: Option<u64>,
    /// The smallest arrival − stamp seen, s: the transport's delay with no queueing, against
    /// which a frame's lateness is measured (the two clocks need not agree).
    min_delay: Option<f64>,
    converter: Option<Converter>,
}

fn malformed(seq: Option<u64>, message: impl Into<String>) -> Reply {
    Reply::error(seq, ErrorCode::Malformed, message)
}

impl Session {
    pub fn new(policy: Box<dyn Policy>, cfg: SessionConfig) -> Self {
        let layout = SensorLayout::wheeled(0);
        Session {
            policy,
            row: vec![0.0; layout.len],
            layout,
            cfg,
            episode: None,
            last_seq: None,
            min_delay: None,
            converter: None,
        }
    }

    /// The reply to one message (`header` JSON, `payload` bytes) that arrived at `arrived`
    /// seconds on the runtime's clock. A refused frame leaves the policy's state as it was.
    pub fn handle(&mut self, header: &[u8], payload: &[u8], arrived: f64) -> Reply {
        let value: serde_json::Value = match serde_json::from_slice(header) {
            Ok(v) => v,
            Err(e) => return malformed(None, format!("the header is not JSON: {e}")),
        };
        let seq = value["seq"].as_u64();
        if value["version"].as_u64() != Some(VERSION as u64) {
            return Reply::error(
                seq,
                ErrorCode::Version,
                format!(
                    "version {} is not spoken here (this runtime speaks {VERSION})",
                    value["version"]
                ),
            );
        }
        if value["type"] != "frame" {
            return malformed(seq, format!("type {} is not a frame", value["type"]));
        }
        let frame: FrameHeader = match serde_json::from_value(value) {
            Ok(f) => f,
            Err(e) => return malformed(seq, format!("the frame header is wrong: {e}")),
        };
        let seq = Some(frame.seq);
        if let Some(last) = self.last_seq.filter(|&l| frame.seq <= l) {
            return Reply::error(
                seq,
                ErrorCode::OutOfOrder,
                format!(
                    "seq {} is not above the last accepted seq {last}",
                    frame.seq
                ),
            );
        }
        if let Err(message) = check(&frame) {
            return malformed(seq, message);
        }
        let delay = arrived - frame.stamp;
        let min_delay = self.min_delay.map_or(delay, |m| m.min(delay));
        if delay - min_delay > self.cfg.max_age {
            return Reply::error(
                seq,
                ErrorCode::Late,
                format!(
                    "the frame arrived {:.0} ms behind the robot's clock (allowed: {:.0} ms)",
                    1e3 * (delay - min_delay),
                    1e3 * self.cfg.max_age
                ),
            );
        }
        if let Err(message) = self.rays(&frame, payload) {
            return malformed(seq, message);
        }
        self.min_delay = Some(min_delay);
        self.last_seq = seq;
        if self.episode != Some(frame.episode) {
            self.policy
                .reset(std::slice::from_ref(&self.cfg.robot), self.cfg.control_dt);
            self.episode = Some(frame.episode);
        }
        let (v, w) = self.act(&frame);
        Reply::Command {
            version: VERSION,
            seq,
            v,
            w,
            latency_ms: 0.0,
            reason: None,
        }
    }

    /// Writes the unified rays of `frame` into the row.
    fn rays(&mut self, frame: &FrameHeader, payload: &[u8]) -> Result<(), String> {
        let rays = &mut self.row[self.layout.rays.clone()];
        match (&frame.depth, &frame.ranges) {
            (Some(d), None) => {
                let expected = d.width * d.height * d.encoding.bytes_per_pixel();
                if payload.len() != expected {
                    return Err(format!(
                        "the payload holds {} bytes; a {}×{} image in {:?} needs {expected}",
                        payload.len(),
                        d.width,
                        d.height,
                        d.encoding
                    ));
                }
                if self.converter.as_ref().is_none_or(|c| c.header != *d) {
                    self.converter = Some(converter(d, self.cfg.ground_threshold));
                }
                let c = self.converter.as_mut().expect("made above");
                decode(d.encoding, payload, &mut c.depth);
                c.unify.convert(&c.depth, rays);
            }
            (None, Some(r)) => {
                if !payload.is_empty() {
                    return Err("a frame with `ranges` carries no payload".into());
                }
                for (out, &x) in rays.iter_mut().zip(r) {
                    *out = x.clamp(RAY_MIN, RAY_MAX);
                }
            }
            _ => return Err(
                "a frame carries exactly one of `depth` (with the image as payload) and `ranges`"
                    .into(),
            ),
        }
        Ok(())
    }

    /// The policy's command for the frame whose rays are in the row.
    fn act(&mut self, frame: &FrameHeader) -> (f32, f32) {
        let l = &self.layout;
        let o = &frame.odom;
        let goal = match frame.goal_frame {
            GoalFrame::Base => (frame.goal[0], frame.goal[1]),
            GoalFrame::Odom => Episode {
                start: (o.x, o.y),
                goal: (frame.goal[0], frame.goal[1]),
                v_ref: frame.v_ref,
                step: 0,
            }
            .goal_in_base((o.x, o.y, o.yaw)),
        };
        self.row[l.proprio.clone()].copy_from_slice(&[o.v, o.w]);
        self.row[l.goal.clone()].copy_from_slice(&[goal.0, goal.1]);
        self.row[l.v_ref] = frame.v_ref;
        let mut command = [0.0; 2];
        self.policy.act(l, &self.row, &[true], &mut command);
        (command[0], command[1])
    }
}

/// What is wrong with a parsed frame's values, if anything.
fn check(f: &FrameHeader) -> Result<(), String> {
    let o = &f.odom;
    let finite = [f.goal[0], f.goal[1], f.v_ref, o.x, o.y, o.yaw, o.v, o.w];
    if !f.stamp.is_finite() || finite.iter().any(|x| !x.is_finite()) {
        return Err("stamp, goal, v_ref and odom must be finite numbers".into());
    }
    if !(0.0..=10.0).contains(&f.v_ref) {
        return Err(format!("v_ref {} is not in 0..=10 m/s", f.v_ref));
    }
    if let Some(r) = &f.ranges {
        if r.len() != RAYS || r.iter().any(|x| x.is_nan()) {
            return Err(format!(
                "ranges holds {} values; it must be {RAYS} numbers",
                r.len()
            ));
        }
    }
    if let Some(d) = &f.depth {
        if !(1..=MAX_SIDE).contains(&d.width) || !(1..=MAX_SIDE).contains(&d.height) {
            return Err(format!(
                "a {}×{} image: width and height must be in 1..={MAX_SIDE}",
                d.width, d.height
            ));
        }
        let m = &d.mount;
        if [m.x, m.y, m.z, m.pitch].iter().any(|x| !x.is_finite())
            || m.pitch.abs() > std::f32::consts::FRAC_PI_2
        {
            return Err("the mount must be finite, its pitch within ±π/2".into());
        }
        match (d.hfov, d.fx) {
            (Some(h), None) if h > 0.0 && h < std::f32::consts::PI => {}
            (None, Some(fx)) if fx > 0.0 && fx.is_finite() => {}
            _ => {
                return Err(
                    "depth needs exactly one of hfov (rad, in 0..π) and fx (pixels, > 0)".into(),
                )
            }
        }
    }
    Ok(())
}

/// The conversion of the camera `d` describes.
fn converter(d: &DepthHeader, ground_threshold: f32) -> Converter {
    let hfov = d
        .hfov
        .unwrap_or_else(|| 2.0 * (0.5 * d.width as f32 / d.fx.expect("checked")).atan());
    let m = d.mount;
    let camera = DepthCamera::new(CameraSpec {
        width: d.width,
        height: d.height,
        hfov,
        range: [0.0, f32::INFINITY],
        mount: CameraMount {
            x: m.x,
            y: m.y,
            z: m.z,
            pitch: m.pitch,
        },
    });
    Converter {
        header: *d,
        unify: DepthToRays::new(&camera, ground_threshold),
        depth: vec![0.0; d.width * d.height],
    }
}

/// The payload as z-depth in metres, 0 for no return.
fn decode(encoding: DepthEncoding, payload: &[u8], depth: &mut [f32]) {
    match encoding {
        DepthEncoding::Float32 => {
            for (z, b) in depth.iter_mut().zip(payload.chunks_exact(4)) {
                let x = f32::from_le_bytes([b[0], b[1], b[2], b[3]]);
                *z = if x.is_finite() && x > 0.0 { x } else { 0.0 };
            }
        }
        DepthEncoding::Millimetres => {
            for (z, b) in depth.iter_mut().zip(payload.chunks_exact(2)) {
                *z = u16::from_le_bytes([b[0], b[1]]) as f32 * 1e-3;
            }
        }
    }
}
