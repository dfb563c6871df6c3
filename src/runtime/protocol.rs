//! The wire protocol between a robot and `xnav run`, version 1 (`docs/protocol.md`): over one
//! TCP connection per robot, each message is a little-endian `u32` header length, a UTF-8 JSON
//! header, a little-endian `u32` payload length and the raw payload (a depth image, or
//! nothing). The robot sends `frame`s; the runtime answers each with a `command` or an
//! `error`, and sends an unsolicited stop `command` when frames stop coming.

use serde::{Deserialize, Serialize};
use std::io::{self, Read, Write};

/// The protocol version this build speaks.
pub const VERSION: u32 = 1;
/// Headers longer than this are refused (and the connection closed: it cannot resynchronise).
pub const MAX_HEADER: usize = 64 * 1024;
/// Payloads longer than this are refused likewise (a 4096 × 4096 float image is 64 MiB).
pub const MAX_PAYLOAD: usize = 64 * 1024 * 1024;

/// Where a frame's goal is given.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum GoalFrame {
    /// The odometry frame, in which `odom` gives the base's pose.
    #[default]
    Odom,
    /// The base frame (x forward, y left).
    Base,
}

/// The base's odometry (REP 103): pose in the odometry frame (m, rad; needed for goals in that
/// frame) and velocity in the base frame (m/s forward, rad/s counter-clockwise).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Odom {
    #[serde(default)]
    pub x: f32,
    #[serde(default)]
    pub y: f32,
    #[serde(default)]
    pub yaw: f32,
    pub v: f32,
    pub w: f32,
}

/// How depth pixels are stored in the payload, row-major from the top-left pixel.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum DepthEncoding {
    /// Little-endian f32 metres (ROS `32FC1`); 0 or not finite: no return.
    #[serde(rename = "32FC1")]
    Float32,
    /// Little-endian u16 millimetres (ROS `16UC1`); 0: no return.
    #[serde(rename = "16UC1")]
    Millimetres,
}

impl DepthEncoding {
    pub fn bytes_per_pixel(self) -> usize {
        match self {
            DepthEncoding::Float32 => 4,
            DepthEncoding::Millimetres => 2,
        }
    }
}

/// Where the camera sits, in the base frame with its origin on the floor under the base
/// centre (m), and its downward tilt (rad).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Mount {
    pub x: f32,
    pub y: f32,
    pub z: f32,
    pub pitch: f32,
}

/// A pinhole depth image's format: square pixels, the principal point at the centre, the
/// horizontal field of view as `hfov` (rad) or as the focal length `fx` (pixels).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DepthHeader {
    pub width: usize,
    pub height: usize,
    pub encoding: DepthEncoding,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub hfov: Option<f32>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fx: Option<f32>,
    pub mount: Mount,
}

/// One frame from the robot.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FrameHeader {
    #[serde(rename = "type")]
    pub kind: String,
    pub version: u32,
    /// Strictly increasing on a connection.
    pub seq: u64,
    /// The robot's clock when the image was taken, s.
    pub stamp: f64,
    /// A new value starts a new episode: the policy forgets its memory (a new goal).
    #[serde(default)]
    pub episode: u64,
    /// The goal, m, in `goal_frame`.
    pub goal: [f32; 2],
    #[serde(default)]
    pub goal_frame: GoalFrame,
    /// The reference speed, m/s.
    pub v_ref: f32,
    pub odom: Odom,
    /// The depth image in the payload, or
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub depth: Option<DepthHeader>,
    /// the 128 unified rays, m (paper §IV-B1), computed by the robot.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ranges: Option<Vec<f32>>,
}

/// Why a frame was refused.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ErrorCode {
    /// Not a frame of this protocol: bad JSON, a missing or unknown field, a value out of
    /// range, a payload of the wrong size.
    Malformed,
    /// Another protocol version.
    Version,
    /// Its `seq` is not above the last accepted one.
    OutOfOrder,
    /// It arrived more than the allowed age behind the robot's clock.
    Late,
    /// A request this runtime cannot serve.
    Unsupported,
}

/// What the runtime sends.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "lowercase")]
pub enum Reply {
    /// The command for frame `seq` (or, without one, a stop because frames stopped coming).
    Command {
        version: u32,
        seq: Option<u64>,
        /// m/s forward.
        v: f32,
        /// rad/s counter-clockwise.
        w: f32,
        /// Receive → command on the runtime, ms.
        latency_ms: f32,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        reason: Option<String>,
    },
    Error {
        version: u32,
        seq: Option<u64>,
        code: ErrorCode,
        message: String,
    },
}

impl Reply {
    pub fn error(seq: Option<u64>, code: ErrorCode, message: impl Into<String>) -> Self {
        Reply::Error {
            version: VERSION,
            seq,
            code,
            message: message.into(),
        }
    }
}

/// Why no message could be read.
#[derive(Debug)]
pub enum ReadError {
    /// The peer closed the connection between messages.
    Closed,
    /// Nothing arrived within the socket's read timeout (between messages).
    Idle,
    /// A length over the limits, or the connection ended inside a message: the stream
    /// cannot be resynchronised.
    Broken(String),
    Io(io::Error),
}

fn timed_out(e: &io::Error) -> bool {
    matches!(
        e.kind(),
        io::ErrorKind::WouldBlock | io::ErrorKind::TimedOut
    )
}

/// Fills `buf`; a timeout before its first byte of a message is `Idle`, a timeout inside a
/// message waits on.
fn fill(r: &mut impl Read, buf: &mut [u8], first: bool) -> Result<(), ReadError> {
    let mut got = 0;
    while got < buf.len() {
        match r.read(&mut buf[got..]) {
            Ok(0) if first && got == 0 => return Err(ReadError::Closed),
            Ok(0) => {
                return Err(ReadError::Broken(
                    "the connection ended inside a message".into(),
                ))
            }
            Ok(n) => got += n,
            Err(e) if timed_out(&e) && first && got == 0 => return Err(ReadError::Idle),
            Err(e) if timed_out(&e) || e.kind() == io::ErrorKind::Interrupted => {}
            Err(e) => return Err(ReadError::Io(e)),
        }
    }
    Ok(())
}

fn length(r: &mut impl Read, first: bool, max: usize, what: &str) -> Result<usize, ReadError> {
    let mut b = [0u8; 4];
    fill(r, &mut b, first)?;
    let n = u32::from_le_bytes(b) as usize;
    if n > max {
        return Err(ReadError::Broken(format!(
            "a {what} of {n} bytes is over the limit of {max}"
        )));
    }
    Ok(n)
}

/// Reads one message: its header and payload bytes.
pub fn read_message(r: &mut impl Read) -> Result<(Vec<u8>, Vec<u8>), ReadError> {
    let h = length(r, true, MAX_HEADER, "header")?;
    let mut header = vec![0; h];
    fill(r, &mut header, false)?;
    let p = length(r, false, MAX_PAYLOAD, "payload")?;
    let mut payload = vec![0; p];
    fill(r, &mut payload, false)?;
    Ok((header, payload))
}

/// Writes one message.
pub fn write_message(
    w: &mut impl Write,
    header: &impl Serialize,
    payload: &[u8],
) -> io::Result<()> {
    let h = serde_json::to_vec(header).expect("headers serialise");
    let mut buf = Vec::with_capacity(8 + h.len() + payload.len());
    buf.extend_from_slice(&(h.len() as u32).to_le_bytes());
    buf.extend_from_slice(&h);
    buf.extend_from_slice(&(payload.len() as u32).to_le_bytes());
    buf.extend_from_slice(payload);
    w.write_all(&buf)?;
    w.flush()
}
