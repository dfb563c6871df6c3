//! A trained locomotion policy (`train-expert` on `configs/quad_loco_*.toml`): a velocity
//! command and the quadruped's row in, 12 joint actions out (the mean of its Gaussian, clipped
//! as in training). The modular baseline drives it with DWA's (v, ω); `xnav track` measures it.

use super::expert::{expert_network, ExpertMeta};
use crate::config::{LocoConfig, SizeClass};
use crate::embodiment::JOINTS;
use crate::error::{Error, Result};
use crate::nn::{device, matrix, values, ActorCritic};
use crate::obs::QuadLayout;
use crate::run::checkpoint::load_meta;
use std::path::{Path, PathBuf};

pub struct LocoPolicy {
    model: ActorCritic,
    pub meta: ExpertMeta<LocoConfig>,
    rows: Vec<f32>,
}

/// Where the shipped locomotion policy of `class` lies: `assets/policies/quad_loco_CLASS` in
/// the working directory, else in the source tree this binary was built from.
pub fn shipped_path(class: SizeClass) -> PathBuf {
    let name = match class {
        SizeClass::Small => "quad_loco_small.safetensors",
        SizeClass::Large => "quad_loco_large.safetensors",
    };
    let here = Path::new("assets/policies").join(name);
    if here.exists() {
        return here;
    }
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("assets/policies")
        .join(name)
}

impl LocoPolicy {
    /// Loads `NAME.safetensors` and its `NAME.json`.
    pub fn load(path: &Path) -> Result<Self> {
        let (meta, meta_path, _) = load_meta::<ExpertMeta<LocoConfig>>(path)?;
        let model = expert_network(&meta, path, None, &meta_path)?;
        Ok(LocoPolicy {
            model,
            meta,
            rows: Vec::new(),
        })
    }

    /// The shipped policy of `class`, or an error that says how to train one.
    pub fn shipped(class: SizeClass) -> Result<Self> {
        let path = shipped_path(class);
        if !path.exists() {
            let c = format!("{class:?}").to_lowercase();
            return Err(Error::config(
                &path,
                format!("no {c} locomotion policy is shipped yet; train one with `xnav train-expert --config configs/quad_loco_{c}.toml` and pass its checkpoint"),
            ));
        }
        Self::load(&path)
    }

    /// The size class it was trained on.
    pub fn class(&self) -> SizeClass {
        self.meta.config.sim.bodies.class
    }

    /// Whether rows of `layout` begin with the row it reads (the same height scan; rays, which
    /// come last, are passed over).
    pub fn reads(&self, layout: &QuadLayout) -> bool {
        let own = &self.meta.layout;
        layout.height_scan == own.height_scan && layout.rays.start == own.len
    }

    /// The actions for the `n` rows of `obs` (in `layout`, which `reads`), 12 per row.
    pub fn act(&mut self, layout: &QuadLayout, obs: &[f32], actions: &mut [f32]) {
        let d = self.meta.layout.len;
        let n = obs.len() / layout.len;
        self.rows.clear();
        for row in obs.chunks_exact(layout.len) {
            self.rows.extend_from_slice(&row[..d]);
        }
        self.meta.normalizer.apply(&mut self.rows);
        let rows = std::mem::take(&mut self.rows);
        let means = values(self.model.policy(matrix(rows, n, d, &device())).mean);
        let clip = self.meta.config.command.action_clip;
        for (a, m) in actions[..n * JOINTS].iter_mut().zip(&means) {
            *a = m.clamp(-clip, clip);
        }
    }
}
