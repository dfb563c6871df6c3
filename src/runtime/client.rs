//! The robot's side of the protocol, played by the simulator (`xnav sim-robot`): a `Policy`
//! whose every command comes from `xnav run` over TCP. Each trial is one robot with its own
//! connection; each step it sends the trial's depth image (rendered in rapier), its odometry,
//! the goal in the base frame and the reference speed, and waits for the reply, so that the
//! closed loop runs the same trials as `xnav eval` whatever this machine's speed.

use super::protocol::{
    read_message, write_message, DepthEncoding, DepthHeader, FrameHeader, GoalFrame, Mount, Odom,
    Reply, VERSION,
};
use super::server::Latency;
use crate::error::{Error, Result};
use crate::obs::SensorLayout;
use crate::policy::{DepthImage, Embodiment, Policy};
use std::io::BufReader;
use std::net::{SocketAddr, TcpStream};
use std::time::{Duration, Instant};

struct Connection {
    reader: BufReader<TcpStream>,
    writer: TcpStream,
}

impl Connection {
    fn open(addr: SocketAddr) -> std::io::Result<Self> {
        let writer = TcpStream::connect(addr)?;
        writer.set_nodelay(true)?;
        Ok(Connection {
            reader: BufReader::new(writer.try_clone()?),
            writer,
        })
    }

    /// Sends `frame` with `payload` and returns the reply to it (skipping stop commands the
    /// runtime sent while it waited).
    fn ask(&mut self, frame: &FrameHeader, payload: &[u8]) -> std::result::Result<Reply, String> {
        write_message(&mut self.writer, frame, payload).map_err(|e| e.to_string())?;
        loop {
            let (header, _) = read_message(&mut self.reader).map_err(|e| format!("{e:?}"))?;
            let reply: Reply = serde_json::from_slice(&header).map_err(|e| e.to_string())?;
            match &reply {
                Reply::Command { seq: None, .. } => continue,
                Reply::Command { seq: Some(s), .. } | Reply::Error { seq: Some(s), .. }
                    if *s == frame.seq =>
                {
                    return Ok(reply)
                }
                _ => return Err(format!("an unexpected reply: {reply:?}")),
            }
        }
    }
}

/// Commands from `xnav run` at an address, one connection per env.
pub struct RemotePolicy {
    addr: SocketAddr,
    connections: Vec<Option<Connection>>,
    spare: Option<Connection>,
    images: Vec<Option<(DepthHeader, Vec<u8>)>>,
    seq: u64,
    clock: Instant,
    /// Steps per second at most (none: as fast as the replies come).
    rate: Option<f32>,
    steps: u64,
    /// The runtime's own latency of every command received, ms.
    pub latency: Latency,
    /// Frames the runtime refused.
    pub refused: usize,
    /// Why the connection failed, if it did (its envs then stand still).
    pub failure: Option<String>,
}

impl RemotePolicy {
    /// Connects to the runtime at `addr` once to check it is there.
    pub fn connect(addr: SocketAddr, rate: Option<f32>) -> Result<Self> {
        let spare = Connection::open(addr).map_err(|e| Error::Flag {
            flag: "--connect".into(),
            message: format!("no xnav run answers at {addr}: {e}"),
        })?;
        Ok(RemotePolicy {
            addr,
            connections: Vec::new(),
            spare: Some(spare),
            images: Vec::new(),
            seq: 0,
            clock: Instant::now(),
            rate,
            steps: 0,
            latency: Latency::default(),
            refused: 0,
            failure: None,
        })
    }

    fn fail(&mut self, i: usize, why: String) {
        self.connections[i] = None;
        self.failure.get_or_insert(why);
    }

    /// Waits until the next step is due at `rate`.
    fn pace(&mut self) {
        if let Some(rate) = self.rate {
            let due = Duration::from_secs_f64(self.steps as f64 / rate as f64);
            if let Some(wait) = due.checked_sub(self.clock.elapsed()) {
                std::thread::sleep(wait);
            }
        }
        self.steps += 1;
    }
}

impl Policy for RemotePolicy {
    fn name(&self) -> String {
        format!("xnav run at {}", self.addr)
    }

    fn reads_images(&self) -> bool {
        true
    }

    fn see_images(&mut self, images: &[Option<DepthImage>]) {
        self.images = images
            .iter()
            .map(|im| {
                im.as_ref().map(|im| {
                    let m = im.camera.mount;
                    let header = DepthHeader {
                        width: im.camera.width,
                        height: im.camera.height,
                        encoding: DepthEncoding::Float32,
                        hfov: Some(im.camera.hfov),
                        fx: None,
                        mount: Mount {
                            x: m.x,
                            y: m.y,
                            z: m.z,
                            pitch: m.pitch,
                        },
                    };
                    (
                        header,
                        im.depth.iter().flat_map(|z| z.to_le_bytes()).collect(),
                    )
                })
            })
            .collect();
    }

    fn reset(&mut self, robots: &[Embodiment], _control_dt: f32) {
        self.connections = (0..robots.len())
            .map(|_| {
                self.spare
                    .take()
                    .map_or_else(|| Connection::open(self.addr), Ok)
            })
            .collect::<std::io::Result<Vec<_>>>()
            .map_or_else(
                |e| {
                    self.failure
                        .get_or_insert(format!("cannot connect to {}: {e}", self.addr));
                    robots.iter().map(|_| None).collect()
                },
                |c| c.into_iter().map(Some).collect(),
            );
        self.clock = Instant::now();
        self.steps = 0;
    }

    fn act(&mut self, layout: &SensorLayout, obs: &[f32], live: &[bool], actions: &mut [f32]) {
        self.pace();
        for i in 0..live.len() {
            if !live[i] {
                // The trial has ended: its robot leaves.
                self.connections[i] = None;
                continue;
            }
            let row = &obs[i * layout.len..(i + 1) * layout.len];
            let (v, w) = (row[layout.proprio.start], row[layout.proprio.start + 1]);
            self.seq += 1;
            let (depth, payload) = match self.images.get(i).and_then(|im| im.as_ref()) {
                Some((h, p)) => (Some(*h), p.as_slice()),
                None => (None, &[][..]),
            };
            let frame = FrameHeader {
                kind: "frame".into(),
                version: VERSION,
                seq: self.seq,
                stamp: self.clock.elapsed().as_secs_f64(),
                episode: 0,
                goal: [row[layout.goal.start], row[layout.goal.start + 1]],
                goal_frame: GoalFrame::Base,
                v_ref: row[layout.v_ref],
                odom: Odom {
                    v,
                    w,
                    ..Odom::default()
                },
                ranges: depth.is_none().then(|| row[layout.rays.clone()].to_vec()),
                depth,
            };
            let command = match self.connections[i].as_mut().map(|c| c.ask(&frame, payload)) {
                Some(Ok(Reply::Command {
                    v, w, latency_ms, ..
                })) => {
                    self.latency.samples.push(latency_ms);
                    (v, w)
                }
                Some(Ok(Reply::Error { message, .. })) => {
                    self.refused += 1;
                    self.failure.get_or_insert(message);
                    (0.0, 0.0)
                }
                Some(Err(why)) => {
                    self.fail(i, why);
                    (0.0, 0.0)
                }
                None => (0.0, 0.0),
            };
            actions[2 * i] = command.0;
            actions[2 * i + 1] = command.1;
        }
    }
}
