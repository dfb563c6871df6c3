//! `configs/quad_loco_{small,large}.toml`: velocity-tracking locomotion for one quadruped size
//! class (legged_gym's `LeggedRobotCfg`), and `configs/quad_{small,large}.toml`: the quadruped
//! navigation experts (paper §V-A1) on the same simulation with a `[navigation]` table, both
//! trained by `xnav train-expert`. The shipped files cite the source of every value.

use super::{
    Check, CurriculumConfig, NetConfig, PpoConfig, QuadrupedConfig, RewardConfig, TaskConfig,
    TrainConfig, Validate,
};
use crate::error::{Error, Result};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// The expert a training file trains (its top-level `expert` key).
#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum TaskKind {
    Locomotion,
    /// Goal-reaching from goal to joint targets (paper §IV-A), warm-started from locomotion.
    #[serde(rename = "quadruped-navigation")]
    Navigation,
}

/// The expert a training file names in its top-level `expert` key; none (the wheeled
/// navigation of `configs/wheel.toml`) where it has no such key.
pub fn task_of(path: &Path) -> Result<Option<TaskKind>> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| Error::config(path, format!("cannot read the file: {e}")))?;
    let table: toml::Table = match toml::from_str(&text) {
        Ok(t) => t,
        // The full parse that follows names the line.
        Err(_) => return Ok(None),
    };
    match table.get("expert") {
        None => Ok(None),
        Some(toml::Value::String(s)) if s == "locomotion" => Ok(Some(TaskKind::Locomotion)),
        Some(toml::Value::String(s)) if s == "quadruped-navigation" => {
            Ok(Some(TaskKind::Navigation))
        }
        Some(v) => Err(Error::config(
            path,
            format!("expert = {v} is not an expert: allowed \"locomotion\", \"quadruped-navigation\" (or no key, for wheeled navigation)"),
        )),
    }
}

#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct LocoConfig {
    pub expert: TaskKind,
    /// The quadruped simulation: bodies, terrain, sensors, domain randomisation.
    pub sim: QuadrupedConfig,
    pub command: CommandConfig,
    pub reward: LocoRewardConfig,
    pub curriculum: LocoCurriculumConfig,
    pub policy: NetConfig,
    pub ppo: PpoConfig,
    pub train: TrainConfig,
    /// What ends a training episode besides the base and the tilt; absent, what ends an
    /// evaluation's trial.
    #[serde(default)]
    pub termination: TerminationConfig,
    /// The navigation task, for `expert = "quadruped-navigation"` only.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub navigation: Option<QuadNavConfig>,
}

/// Whether a knee on the ground ends a training episode as a fall (default), as it ends an
/// evaluation's trial whatever the file says; false: it only pays `reward.collision`, as
/// legged_gym ends its episodes on base contact alone and penalises thigh and calf contacts
/// (`terminate_after_contacts_on`, `penalize_contacts_on`).
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct TerminationConfig {
    pub knee: bool,
}

impl Default for TerminationConfig {
    fn default() -> Self {
        TerminationConfig { knee: true }
    }
}

/// A quadruped navigation expert's task (paper §IV-A): goals and reference speeds as for
/// wheels, the navigation reward with its curriculum, and the locomotion reward (`[reward]`,
/// tracking the route command of `task::quad_nav`) added with weight `locomotion`.
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct QuadNavConfig {
    pub task: TaskConfig,
    pub reward: RewardConfig,
    pub curriculum: CurriculumConfig,
    pub locomotion: f32,
    /// Training: a body that rests at its goal (`task::RestWindow` within the tolerance, as an
    /// evaluation's trial ends) is paid the goal reward the rest of the episode would pay
    /// there (`task::reward::rest_of_goal`) and given a new goal and reference speed from where
    /// it stands, so that an episode holds several stops and starts; false (and absent, in the
    /// files before the key): it stands at its one goal to the time-out.
    #[serde(default)]
    pub regoal: bool,
}

/// The velocity commands (legged_gym `commands`), base frame.
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct CommandConfig {
    pub lin_vel_x: [f32; 2],
    pub lin_vel_y: [f32; 2],
    pub ang_vel_z: [f32; 2],
    /// A new command every this many seconds.
    pub resample_s: f32,
    /// A planar command slower than this is zero: the body stands.
    pub zero_below: f32,
    /// The share of commands that are all zero, turning included: the body stands still (Isaac
    /// Lab's `rel_standing_envs`). Absent in the files of the first locomotion runs: 0.
    #[serde(default)]
    pub standing_share: f32,
    /// legged_gym's `heading_command`: with each command a world heading is drawn in this range
    /// (rad), and every step the yaw-rate command is `HEADING_GAIN` × the heading error within
    /// `ang_vel_z` (`task::locomotion::heading_rate`), so a perfect tracker turns once and walks
    /// straight; absent (as in every file before the key): the yaw rate is drawn directly.
    #[serde(default)]
    pub heading: Option<[f32; 2]>,
    /// The policy's actions are clipped to ± this before `default + scale × action`.
    pub action_clip: f32,
}

/// Weights of the reward terms (`task::locomotion`), each multiplied by the control step.
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct LocoRewardConfig {
    pub tracking_sigma: f32,
    pub tracking_lin_vel: f32,
    pub tracking_ang_vel: f32,
    pub lin_vel_z: f32,
    pub ang_vel_xy: f32,
    pub orientation: f32,
    pub base_height: f32,
    pub torques: f32,
    pub dof_acc: f32,
    pub action_rate: f32,
    pub collision: f32,
    pub feet_air_time: f32,
    pub dof_pos_limits: f32,
    pub soft_limit: f32,
    pub gait: f32,
    pub only_positive: bool,
    /// Paid on the step a fall ends the episode, after the `only_positive` clip (legged_gym's
    /// `_reward_termination`; Isaac Lab's navigation task has -400). Absent, as in the
    /// policies trained before it: 0.
    #[serde(default)]
    pub termination: f32,
    /// Swing-foot clearance (`task::locomotion::feet_clearance`); off when the table is
    /// absent, as in the policies trained before it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub feet_clearance: Option<FeetClearanceConfig>,
    /// Knee clearance (`task::locomotion::knee_clearance`); off when the table is absent, as
    /// in the policies trained before it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub knee_clearance: Option<ClearanceConfig>,
}

/// A clearance term's weight and its height, a share of the body's standing height: the
/// knees' margin.
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ClearanceConfig {
    pub weight: f32,
    pub height: f32,
}

/// The swinging feet's target (Walk These Ways' swing-height tracking): its weight, its height
/// as a share of the body's standing height, whether a foot above the target is let be
/// (`at_least`, a floor the clock raises) instead of pulled down to it, and how far around
/// the foot the ground it must clear is read (`reach`, m: the highest cell within it, so that
/// a swinging foot rises before a riser rather than over it). Absent, both keys are those of
/// Walk These Ways and of the policies trained before them: tracking, the ground beneath.
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct FeetClearanceConfig {
    pub weight: f32,
    pub height: f32,
    #[serde(default)]
    pub at_least: bool,
    #[serde(default)]
    pub reach: f32,
}

/// legged_gym's terrain curriculum: at an episode's end a body that walked farther than
/// `promote` × half the subfield moves a level up, one that walked less than `demote` × the
/// distance its commands asked for (`task::locomotion::CommandedPose`) a level down.
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct LocoCurriculumConfig {
    pub promote: f32,
    pub demote: f32,
    /// A standing height, m: a body standing `h` tall walks the terrain row
    /// round(level × h / this) of its env's level (`task::locomotion::terrain_row`), so that
    /// the bodies of a class meet steps in proportion to their legs. Absent: every body walks
    /// its level's row, as the shipped policies were trained.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub size_reference: Option<f32>,
    /// Each env keeps one column of the grid, and so one terrain kind, for the whole run and
    /// climbs that kind's rows (legged_gym's `terrain_types`); false or absent: each episode
    /// draws a random column of its level's row, so that one level serves every kind, as the
    /// shipped policies were trained (`task::locomotion::terrain_column`).
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub fixed_columns: bool,
    /// The share of episodes whose row is drawn uniformly, as the held-out trials draw theirs,
    /// instead of moved by the rule (`task::curriculum::uniform_level`); 0 or absent, the rule
    /// alone, as the shipped locomotion policies were trained.
    #[serde(default)]
    pub uniform_share: f32,
}

impl LocoConfig {
    /// Control steps in one episode.
    pub fn episode_steps(&self) -> usize {
        self.sim.episode_steps()
    }
}

impl Validate for LocoConfig {
    fn validate(&self, c: &mut Check) {
        c.nested("sim", |c| self.sim.validate(c));
        let m = &self.command;
        c.range("command.lin_vel_x", m.lin_vel_x, -5.0, 5.0);
        c.range("command.lin_vel_y", m.lin_vel_y, -5.0, 5.0);
        c.range("command.ang_vel_z", m.ang_vel_z, -5.0, 5.0);
        c.within("command.resample_s", m.resample_s, 0.1, 600.0);
        c.within("command.zero_below", m.zero_below, 0.0, 1.0);
        c.within("command.standing_share", m.standing_share, 0.0, 1.0);
        if let Some(h) = m.heading {
            let pi = std::f32::consts::PI;
            c.range("command.heading", h, -pi, pi);
        }
        c.within("command.action_clip", m.action_clip, 0.1, 100.0);
        let r = &self.reward;
        c.within("reward.tracking_sigma", r.tracking_sigma, 0.01, 10.0);
        for (key, w) in [
            ("reward.tracking_lin_vel", r.tracking_lin_vel),
            ("reward.tracking_ang_vel", r.tracking_ang_vel),
            ("reward.feet_air_time", r.feet_air_time),
            ("reward.gait", r.gait),
        ] {
            c.within(key, w, 0.0, 100.0);
        }
        for (key, w) in [
            ("reward.lin_vel_z", r.lin_vel_z),
            ("reward.ang_vel_xy", r.ang_vel_xy),
            ("reward.orientation", r.orientation),
            ("reward.base_height", r.base_height),
            ("reward.torques", r.torques),
            ("reward.dof_acc", r.dof_acc),
            ("reward.action_rate", r.action_rate),
            ("reward.collision", r.collision),
            ("reward.dof_pos_limits", r.dof_pos_limits),
            ("reward.termination", r.termination),
        ] {
            c.within(key, w, -1000.0, 0.0);
        }
        c.within("reward.soft_limit", r.soft_limit, 0.1, 1.0);
        let feet = r.feet_clearance.as_ref().map(|f| (f.weight, f.height));
        let knees = r.knee_clearance.as_ref().map(|k| (k.weight, k.height));
        // The knees' margin divides their clearance: never zero.
        for (name, term, lowest) in [
            ("feet_clearance", feet, 0.0),
            ("knee_clearance", knees, 0.01),
        ] {
            if let Some((weight, height)) = term {
                c.within(&format!("reward.{name}.weight"), weight, -1000.0, 0.0);
                c.within(&format!("reward.{name}.height"), height, lowest, 1.0);
            }
        }
        if let Some(f) = &r.feet_clearance {
            c.within("reward.feet_clearance.reach", f.reach, 0.0, 0.5);
        }
        c.within("curriculum.promote", self.curriculum.promote, 0.0, 10.0);
        c.within("curriculum.demote", self.curriculum.demote, 0.0, 10.0);
        c.within(
            "curriculum.uniform_share",
            self.curriculum.uniform_share,
            0.0,
            1.0,
        );
        if let Some(h) = self.curriculum.size_reference {
            c.within("curriculum.size_reference", h, 0.05, 2.0);
        }
        self.policy.check(c);
        self.ppo.check(c);
        self.train.check(c);
        let navigates = self.expert == TaskKind::Navigation;
        c.holds(
            "navigation",
            navigates == self.navigation.is_some(),
            "a [navigation] table belongs with expert = \"quadruped-navigation\", and only there",
        );
        if let Some(n) = &self.navigation {
            c.nested("navigation", |c| {
                c.nested("task", |c| n.task.check(c, self.sim.terrain.subfield_size));
                n.reward.check(c);
                n.curriculum.check(c);
                c.within("locomotion", n.locomotion, 0.0, 100.0);
            });
        }
    }
}
