//! The PPO expert as a policy: it reads privileged observations (the height scan and the body's
//! parameters) that exist only in simulation, and drives with the mean of its Gaussian.

use super::{Embodiment, Policy};
use crate::config::{NetConfig, WheelConfig};
use crate::embodiment::WheeledBody;
use crate::error::Result;
use crate::nn::{device, matrix, values, ActorCritic, Normalizer};
use crate::obs::{ExpertSpec, SensorLayout, WHEELED_ACTION};
use crate::run::checkpoint::{check_meta, load_meta, load_weights, parse_meta};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// The name of the shipped wheeled expert, compiled into the binary from
/// `assets/policies/wheel_expert.*` so that `--policy wheel-expert` works from anywhere.
pub const SHIPPED: &str = "wheel-expert";
const SHIPPED_WEIGHTS: &[u8] = include_bytes!("../../assets/policies/wheel_expert.safetensors");
const SHIPPED_META: &str = include_str!("../../assets/policies/wheel_expert.json");

/// What sits beside an expert's weights (`NAME.json` beside `NAME.safetensors`), for an
/// expert of any task (`C`: its training configuration).
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(bound = "C: ExpertSpec")]
pub struct ExpertMeta<C: ExpertSpec = WheelConfig> {
    pub format: String,
    /// The configuration it was trained with.
    pub config: C,
    pub layout: C::Layout,
    pub normalizer: Normalizer,
    /// PPO iterations behind these weights.
    pub iteration: usize,
    pub commit: String,
    /// The last iteration's row of `metrics.csv`.
    pub metrics: serde_json::Value,
}

impl<C: ExpertSpec> ExpertMeta<C> {
    /// Checks the metadata read from `path`: its format, its configuration, that its layout
    /// is the one its configuration gives, and its normaliser's size.
    pub fn check(&self, path: &Path) -> Result<()> {
        let expected = self.config.layout();
        let fault = if self.layout != expected {
            Some(format!(
                "its observation layout ({}) is not the one its configuration gives ({})",
                C::describe(&self.layout),
                C::describe(&expected)
            ))
        } else {
            self.normalizer.fault(C::row_len(&self.layout))
        };
        check_meta(path, (&self.format, C::FORMAT), &self.config, fault)
    }
}

/// The network of an expert of any task whose metadata `meta` was read from `meta_path`, after
/// checking it: its weights from `bytes` (compiled in) or the file `path`.
pub fn expert_network<C: ExpertSpec>(
    meta: &ExpertMeta<C>,
    path: &Path,
    bytes: Option<&[u8]>,
    meta_path: &Path,
) -> Result<ActorCritic> {
    meta.check(meta_path)?;
    let model = ActorCritic::new(
        C::row_len(&meta.layout),
        C::ACTIONS,
        meta.config.net(),
        &device(),
    );
    load_weights(model, path, bytes)
}

/// A normalised action in [−1, 1]² as a command `(v, ω)` for limits `(max_v, max_ω)`: a
/// backward share scales `net.reverse_share · max_v`, so that backing up stays slow; a
/// component within `net.action_deadband` of zero commands exactly zero, so that a policy
/// whose mean action is near zero brings the robot to rest instead of creeping.
pub fn command(a: [f32; 2], (max_v, max_w): (f32, f32), net: &NetConfig) -> (f32, f32) {
    let share = |x: f32| {
        if x.abs() < net.action_deadband {
            0.0
        } else {
            x.clamp(-1.0, 1.0)
        }
    };
    let v = share(a[0]);
    let v = if v < 0.0 { v * net.reverse_share } else { v };
    (v * max_v, share(a[1]) * max_w)
}

/// The normalised action that `command` maps to `(v, ω)` (outside its deadband), each
/// component clipped to [−1, 1]: the expert's a_{t−1} when another policy drove.
pub fn action_of((v, w): (f32, f32), (max_v, max_w): (f32, f32), net: &NetConfig) -> [f32; 2] {
    let v = v / max_v;
    let v = if v < 0.0 {
        v / net.reverse_share.max(1e-6)
    } else {
        v
    };
    [v.clamp(-1.0, 1.0), (w / max_w).clamp(-1.0, 1.0)]
}

/// A trained expert driving a batch of envs.
pub struct Expert {
    model: ActorCritic,
    pub meta: ExpertMeta,
    name: String,
    robots: Vec<WheeledBody>,
    last: Vec<[f32; 2]>,
    rows: Vec<f32>,
}

impl Expert {
    /// Loads `NAME.safetensors` and its `NAME.json`.
    pub fn load(path: &Path) -> Result<Self> {
        let (meta, meta_path, name) = load_meta::<ExpertMeta>(path)?;
        Self::from_parts(meta, path, None, &meta_path, name)
    }

    /// The shipped wheeled expert (`--policy wheel-expert`).
    pub fn shipped() -> Result<Self> {
        let path = Path::new("assets/policies/wheel_expert.safetensors");
        let meta_path = path.with_extension("json");
        let meta: ExpertMeta = parse_meta(SHIPPED_META, &meta_path)?;
        Self::from_parts(
            meta,
            path,
            Some(SHIPPED_WEIGHTS),
            &meta_path,
            SHIPPED.into(),
        )
    }

    fn from_parts(
        meta: ExpertMeta,
        path: &Path,
        bytes: Option<&[u8]>,
        meta_path: &Path,
        name: String,
    ) -> Result<Self> {
        let model = expert_network(&meta, path, bytes, meta_path)?;
        Ok(Expert::new(model, meta, name))
    }

    pub fn new(model: ActorCritic, meta: ExpertMeta, name: String) -> Self {
        Expert {
            model,
            meta,
            name,
            robots: Vec::new(),
            last: Vec::new(),
            rows: Vec::new(),
        }
    }

    /// Its actor-critic (for `export`).
    pub fn network(&self) -> &ActorCritic {
        &self.model
    }

    /// Height-scan points the expert expects.
    pub fn scan_points(&self) -> usize {
        self.meta.layout.height_scan.len()
    }

    /// The expert's actions, as shares of the limits clipped to [−1, 1], for the envs `envs`
    /// of the sensor rows `obs`; `inputs(i)` gives env `i`'s last action (as shares) and its
    /// body.
    pub fn shares<'b>(
        &mut self,
        layout: &SensorLayout,
        obs: &[f32],
        envs: &[usize],
        inputs: impl Fn(usize) -> ([f32; 2], &'b WheeledBody),
    ) -> Vec<[f32; 2]> {
        if envs.is_empty() {
            return Vec::new();
        }
        let l = &self.meta.layout;
        self.rows.clear();
        self.rows.resize(envs.len() * l.len, 0.0);
        for (k, &i) in envs.iter().enumerate() {
            let row = &obs[i * layout.len..(i + 1) * layout.len];
            let out = &mut self.rows[k * l.len..(k + 1) * l.len];
            let (last, body) = inputs(i);
            l.fill(layout, row, last, body, out);
        }
        self.meta.normalizer.apply(&mut self.rows);
        let rows = std::mem::take(&mut self.rows);
        let obs = matrix(rows, envs.len(), l.len, &device());
        let means = values(self.model.policy(obs).mean);
        means
            .chunks_exact(WHEELED_ACTION)
            .map(|m| [m[0].clamp(-1.0, 1.0), m[1].clamp(-1.0, 1.0)])
            .collect()
    }
}

impl Policy for Expert {
    fn name(&self) -> String {
        self.name.clone()
    }

    fn reads_rays(&self) -> bool {
        false
    }

    fn reset(&mut self, robots: &[Embodiment], _control_dt: f32) {
        self.robots = robots.iter().map(|r| r.body.clone()).collect();
        self.last = vec![[0.0; 2]; robots.len()];
    }

    fn act(&mut self, layout: &SensorLayout, obs: &[f32], live: &[bool], actions: &mut [f32]) {
        let live_rows: Vec<usize> = (0..live.len()).filter(|&i| live[i]).collect();
        let (robots, mut last) = (
            std::mem::take(&mut self.robots),
            std::mem::take(&mut self.last),
        );
        let shares = self.shares(layout, obs, &live_rows, |i| (last[i], &robots[i]));
        for (a, &i) in shares.iter().zip(&live_rows) {
            last[i] = *a;
            let limits = (robots[i].max_lin_vel, robots[i].max_ang_vel);
            let (v, w) = command(*a, limits, &self.meta.config.policy);
            actions[2 * i] = v;
            actions[2 * i + 1] = w;
        }
        (self.robots, self.last) = (robots, last);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Backward commands reach `reverse_share` of the top speed, and `action_of` reads back
    /// the action a command came from.
    #[test]
    fn backward_commands_are_slower_and_action_of_inverts_command() {
        let mut net = WheelConfig::shipped().policy;
        net.reverse_share = 0.25;
        let limits = (2.0, 4.0);
        assert_eq!(command([1.0, -1.0], limits, &net), (2.0, -4.0));
        assert_eq!(command([-1.0, 0.5], limits, &net), (-0.5, 2.0));
        for a in [[0.6, -0.3], [-0.8, 0.9], [-0.2, -1.0], [1.0, 0.15]] {
            let back = action_of(command(a, limits, &net), limits, &net);
            assert!((back[0] - a[0]).abs() < 1e-6 && (back[1] - a[1]).abs() < 1e-6);
        }
    }
}
