//! `xnav run`'s server: it listens for robots, serves each connection in its own thread with
//! its own `Session`, answers every frame at once, commands a stop when frames stop coming,
//! and measures its own latency (a frame fully received → its command written).

use super::protocol::{read_message, write_message, ReadError, Reply, VERSION};
use super::session::Session;
use crate::error::{Error, Result};
use std::io::BufReader;
use std::net::{SocketAddr, TcpListener, TcpStream};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

/// The control period a command must arrive within, ms (50 Hz).
pub const BUDGET_MS: f32 = 20.0;

/// How the server runs.
pub struct ServeOptions {
    /// Without a frame for this long, the robot is told to stop.
    pub timeout: Duration,
    /// Return after this many connections have closed (serve for ever without).
    pub sessions: Option<usize>,
}

/// Latencies of the frames answered, ms.
#[derive(Clone, Debug, Default)]
pub struct Latency {
    pub samples: Vec<f32>,
}

impl Latency {
    /// The `q`-quantile (nearest rank), 0 without samples.
    pub fn quantile(&self, q: f64) -> f32 {
        let mut v = self.samples.clone();
        v.sort_by(f32::total_cmp);
        if v.is_empty() {
            return 0.0;
        }
        let k = ((q * v.len() as f64).ceil() as usize).clamp(1, v.len());
        v[k - 1]
    }

    /// Frames answered later than the control period.
    pub fn misses(&self) -> usize {
        self.samples.iter().filter(|&&ms| ms > BUDGET_MS).count()
    }

    /// One line: frames, p50, p99, max and misses of the budget.
    pub fn summary(&self) -> String {
        format!(
            "{} frames, latency p50 {:.3} ms, p99 {:.3} ms, max {:.3} ms, {} over the {BUDGET_MS:.0} ms budget",
            self.samples.len(),
            self.quantile(0.5),
            self.quantile(0.99),
            self.quantile(1.0),
            self.misses()
        )
    }
}

/// A bound listener (so that a caller may learn its port before serving).
pub fn bind(addr: SocketAddr) -> Result<TcpListener> {
    TcpListener::bind(addr).map_err(|e| Error::Flag {
        flag: "--listen".into(),
        message: format!("cannot listen on {addr}: {e}"),
    })
}

/// Serves robots on `listener`, each with a session from `session`; returns the latency of
/// every frame answered once `opts.sessions` connections have closed.
pub fn serve(
    listener: TcpListener,
    opts: &ServeOptions,
    session: impl Fn() -> Session + Sync,
) -> Result<Latency> {
    let all = Arc::new(Mutex::new(Latency::default()));
    let clock = Instant::now();
    std::thread::scope(|scope| {
        let mut served = 0;
        for stream in listener.incoming() {
            let stream = match stream {
                Ok(s) => s,
                Err(e) => {
                    eprintln!("xnav run: a connection failed: {e}");
                    continue;
                }
            };
            let (all, session, timeout) = (all.clone(), &session, opts.timeout);
            scope.spawn(move || {
                let peer = stream
                    .peer_addr()
                    .map_or("a robot".into(), |a| a.to_string());
                let mine = connection(stream, session(), timeout, clock);
                eprintln!("xnav run: {peer} left: {}", mine.summary());
                all.lock()
                    .expect("no thread panics holding it")
                    .samples
                    .extend(mine.samples);
            });
            served += 1;
            if opts.sessions.is_some_and(|n| served >= n) {
                break;
            }
        }
    });
    let all = all.lock().expect("the threads have ended").clone();
    Ok(all)
}

/// One robot's connection until it closes: every frame answered, a stop after `timeout`
/// without one. Returns the latencies of its frames.
fn connection(
    stream: TcpStream,
    mut session: Session,
    timeout: Duration,
    clock: Instant,
) -> Latency {
    let mut latency = Latency::default();
    let _ = stream.set_nodelay(true);
    if stream.set_read_timeout(Some(timeout)).is_err() {
        return latency;
    }
    let Ok(mut writer) = stream.try_clone() else {
        return latency;
    };
    let mut reader = BufReader::new(stream);
    let mut stopped = false;
    loop {
        let sent = match read_message(&mut reader) {
            Ok((header, payload)) => {
                let t0 = Instant::now();
                let mut reply =
                    session.handle(&header, &payload, t0.duration_since(clock).as_secs_f64());
                if let Reply::Command { latency_ms, .. } = &mut reply {
                    *latency_ms = 1e3 * t0.elapsed().as_secs_f32();
                    stopped = false;
                }
                let sent = write_message(&mut writer, &reply, &[]);
                if matches!(reply, Reply::Command { .. }) {
                    latency.samples.push(1e3 * t0.elapsed().as_secs_f32());
                }
                sent
            }
            Err(ReadError::Idle) if stopped => continue,
            Err(ReadError::Idle) => {
                stopped = true;
                let stop = Reply::Command {
                    version: VERSION,
                    seq: None,
                    v: 0.0,
                    w: 0.0,
                    latency_ms: 0.0,
                    reason: Some(format!("no frame for {} ms: stop", timeout.as_millis())),
                };
                write_message(&mut writer, &stop, &[])
            }
            Err(ReadError::Broken(why)) => {
                let _ = write_message(
                    &mut writer,
                    &Reply::error(None, super::protocol::ErrorCode::Malformed, why),
                    &[],
                );
                break;
            }
            Err(ReadError::Closed) | Err(ReadError::Io(_)) => break,
        };
        if sent.is_err() {
            break;
        }
    }
    latency
}
