//! A trained quadruped policy (`train-expert` on `configs/quad_loco_*.toml` or
//! `configs/quad_*.toml`): the quadruped's row in, 12 joint actions out (the mean of its
//! Gaussian, clipped as in training). A locomotion policy follows the row's velocity command:
//! the modular baseline drives it with DWA's (v, ω), `xnav track` measures it. A navigation
//! expert reads its trial's goal from the row and walks to it.

use super::expert::{expert_network, ExpertMeta};
use crate::config::{LocoConfig, SizeClass, TerrainKind};
use crate::embodiment::{QuadrupedBody, JOINTS};
use crate::error::{Error, Result};
use crate::nn::{device, matrix, values, ActorCritic};
use crate::obs::{ExpertSpec, QuadLayout};
use crate::run::checkpoint::load_meta;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// The name that means the shipped quadruped navigation expert of a body's size class
/// (`--policy quad-expert`, and the distillation's `experts.quadruped_*`).
pub const SHIPPED_EXPERT: &str = "quad-expert";

pub struct LocoPolicy {
    model: ActorCritic,
    pub meta: ExpertMeta<LocoConfig>,
    rows: Vec<f32>,
}

/// Where the shipped locomotion policy of `class` lies: `assets/policies/quad_loco_CLASS` in
/// the working directory, else in the source tree this binary was built from.
pub fn shipped_path(class: SizeClass) -> PathBuf {
    asset(&format!("quad_loco_{}.safetensors", class_name(class)))
}

/// Where the shipped navigation expert of `class` lies: `assets/policies/quad_CLASS`, found
/// as `shipped_path` finds the locomotion policies.
pub fn expert_path(class: SizeClass) -> PathBuf {
    asset(&format!("quad_{}.safetensors", class_name(class)))
}

/// Where the shipped terrain expert of `class` lies where one is shipped (trained on the hard
/// terrains, `assets/policies/quad_CLASS_terrain`), found as `shipped_path` finds the others.
fn terrain_expert_path(class: SizeClass) -> PathBuf {
    asset(&format!("quad_{}_terrain.safetensors", class_name(class)))
}

fn class_name(class: SizeClass) -> &'static str {
    match class {
        SizeClass::Small => "small",
        SizeClass::Large => "large",
    }
}

fn asset(name: &str) -> PathBuf {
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

    /// The shipped locomotion policy of `class`, or an error that says how to train one.
    pub fn shipped(class: SizeClass) -> Result<Self> {
        let c = class_name(class);
        Self::load_shipped(
            &shipped_path(class),
            format!("no {c} locomotion policy is shipped yet; train one with `xnav train-expert --config configs/quad_loco_{c}.toml` and pass its checkpoint"),
        )
    }

    /// The shipped navigation expert of `class`, or an error that says how to train one.
    pub fn shipped_expert(class: SizeClass) -> Result<Self> {
        let c = class_name(class);
        Self::load_shipped(
            &expert_path(class),
            format!("no {c} quadruped navigation expert is shipped yet; train one with `xnav train-expert --config configs/quad_{c}.toml --init assets/policies/quad_loco_{c}.safetensors` and pass its checkpoint as --policy"),
        )
    }

    /// The shipped navigation experts of `class`: its expert, and its terrain expert where one
    /// is shipped (`--policy quad-expert`).
    pub fn shipped_experts(class: SizeClass) -> Result<Vec<Self>> {
        let mut experts = vec![Self::shipped_expert(class)?];
        let terrain = terrain_expert_path(class);
        if terrain.exists() {
            experts.push(Self::load(&terrain)?);
        }
        Ok(experts)
    }

    /// The policy at `path`, or the error `missing` if there is none.
    fn load_shipped(path: &Path, missing: String) -> Result<Self> {
        if !path.exists() {
            return Err(Error::config(path, missing));
        }
        Self::load(path)
    }

    /// Its actor-critic (for `export`).
    pub fn network(&self) -> &ActorCritic {
        &self.model
    }

    /// Whether it is a navigation expert (else a locomotion policy).
    pub fn navigates(&self) -> bool {
        self.meta.config.navigation.is_some()
    }

    /// The size class it was trained on.
    pub fn class(&self) -> SizeClass {
        self.meta.config.sim.bodies.class
    }

    /// The share of its training layouts (`sim.hard_terrain.kinds`, one per column in turn) of
    /// `kind`'s group, obstacle fields or hard terrains: the expert of a size class with the
    /// largest share walks a trial on `kind` (`eval::legs`), as the paper's obstacle and
    /// terrain experts would be used.
    pub fn share_of(&self, kind: TerrainKind) -> f32 {
        let kinds = &self.meta.config.sim.hard_terrain.kinds;
        let like = kinds
            .iter()
            .filter(|k| k.is_obstacle_field() == kind.is_obstacle_field())
            .count();
        like as f32 / kinds.len() as f32
    }

    /// `body` as this policy drives it: joint target = default + the policy's action scale (its
    /// size class's in training) × action, whatever scale the body's own file gives.
    pub fn drives(&self, body: &QuadrupedBody) -> Arc<QuadrupedBody> {
        Arc::new(QuadrupedBody {
            action_scale: self.meta.config.action_scale(),
            ..body.clone()
        })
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
