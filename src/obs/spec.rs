//! `ExpertSpec`: what an expert reads and does under a training configuration (the wheeled
//! navigation of `configs/wheel.toml`, the quadruped locomotion of `configs/quad_loco_*.toml`),
//! so that its checkpoint metadata and its loader are one piece of code for every body kind.

use crate::config::{NetConfig, Validate};
use serde::de::DeserializeOwned;
use serde::Serialize;
use std::fmt::Debug;

/// An expert's observation layout: its row length and height scan.
pub trait RowLayout:
    Clone + Debug + PartialEq + Serialize + DeserializeOwned + Send + Sync
{
    fn row_len(&self) -> usize;
    fn scan_points(&self) -> usize;
    /// Whether rows of `self` begin with rows of `base` and only add values after them, so
    /// that a network reading `base` widens to read `self` (`ActorCritic::embed`).
    fn extends(&self, _base: &Self) -> bool {
        false
    }
}

impl RowLayout for super::ExpertLayout {
    fn row_len(&self) -> usize {
        self.len
    }

    fn scan_points(&self) -> usize {
        self.height_scan.len()
    }
}

impl RowLayout for super::QuadLayout {
    fn row_len(&self) -> usize {
        self.len
    }

    fn extends(&self, base: &Self) -> bool {
        super::QuadLayout::extends(self, base)
    }

    fn scan_points(&self) -> usize {
        self.height_scan.len()
    }
}

pub trait ExpertSpec:
    Clone + Debug + Serialize + DeserializeOwned + Validate + Send + Sync + 'static
{
    type Layout: RowLayout;
    /// The format tag of the expert's checkpoint metadata.
    const FORMAT: &'static str;
    /// The size of the expert's action.
    const ACTIONS: usize;
    /// The expert's observation layout under this configuration.
    fn layout(&self) -> Self::Layout;
    /// Its networks.
    fn net(&self) -> &NetConfig;
    /// What one unit of its action means in the body's own units: 1 for a command, the size
    /// class's `action_scale` (radians of joint target per unit) for legs.
    fn action_scale(&self) -> f32 {
        1.0
    }

    /// Values in one row of `layout`.
    fn row_len(layout: &Self::Layout) -> usize {
        layout.row_len()
    }

    /// A one-line description of `layout` for messages.
    fn describe(l: &Self::Layout) -> String {
        format!(
            "{} values, a height scan of {}",
            l.row_len(),
            l.scan_points()
        )
    }
}

impl ExpertSpec for crate::config::WheelConfig {
    type Layout = super::ExpertLayout;
    const FORMAT: &'static str = "xnav-wheeled-expert/1";
    const ACTIONS: usize = super::WHEELED_ACTION;

    fn layout(&self) -> Self::Layout {
        super::ExpertLayout::of(self)
    }

    fn net(&self) -> &NetConfig {
        &self.policy
    }
}

impl ExpertSpec for crate::config::LocoConfig {
    type Layout = super::QuadLayout;
    const FORMAT: &'static str = "xnav-quadruped-locomotion/1";
    const ACTIONS: usize = crate::embodiment::JOINTS;

    fn layout(&self) -> Self::Layout {
        let scan = &self.sim.sensors.height_scan;
        let nav = self.navigation.is_some();
        super::QuadLayout::new(crate::sensors::HeightScan::new(scan).len(), nav, false)
    }

    fn net(&self) -> &NetConfig {
        &self.policy
    }

    fn action_scale(&self) -> f32 {
        self.sim.ranges().action_scale
    }
}
