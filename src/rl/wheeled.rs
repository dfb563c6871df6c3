//! The wheeled navigation task as PPO trains it: the `VecEnv` seen through the expert's
//! privileged rows (`ExpertLayout`), its normalised actions mapped to `(v, ω)` commands within
//! each body's limits, and the exploration bias switched off once the goal is learnt.

use super::task::TrainTask;
use crate::config::{PpoConfig, TrainConfig, WheelConfig};
use crate::env::{RaySource, TrainEnv, Transition, VecEnv};
use crate::error::Result;
use crate::obs::ExpertLayout;
use crate::policy::expert::command;
use crate::task::Outcome;
use rayon::prelude::*;

/// The wheeled training envs with the expert's last actions.
pub struct WheelTraining {
    pub env: VecEnv,
    cfg: WheelConfig,
    layout: ExpertLayout,
    last_actions: Vec<[f32; 2]>,
    commands: Vec<f32>,
    transitions: Vec<Transition>,
    exploration: bool,
    /// Goal shares of the episodes ended since the last exploration check, and their count.
    goal_window: (f32, usize),
}

impl TrainTask for WheelConfig {
    type Env = WheelTraining;

    fn training_env(&self) -> Result<WheelTraining> {
        let env = VecEnv::training(self, RaySource::Off);
        let n = env.num_envs();
        let transitions = (0..n)
            .map(|i| Transition {
                level: env.subfield(i).level,
                ..Transition::default()
            })
            .collect();
        Ok(WheelTraining {
            env,
            transitions,
            layout: ExpertLayout::of(self),
            cfg: self.clone(),
            last_actions: vec![[0.0; 2]; n],
            commands: vec![0.0; 2 * n],
            exploration: true,
            goal_window: (0.0, 0),
        })
    }

    fn ppo(&self) -> &PpoConfig {
        &self.ppo
    }

    fn run(&self) -> &TrainConfig {
        &self.train
    }

    fn run_keys(&mut self) -> (&mut usize, &mut u64, &mut TrainConfig) {
        let e = &mut self.env;
        (&mut e.num_envs, &mut e.seed, &mut self.train)
    }
}

impl TrainEnv for WheelTraining {
    fn num_envs(&self) -> usize {
        self.env.num_envs()
    }

    fn observe(&self, rows: &mut [f32]) {
        let env = &self.env;
        let sensors = env.layout();
        let obs = env.obs();
        let l = &self.layout;
        rows.par_chunks_mut(l.len).enumerate().for_each(|(i, row)| {
            let src = &obs[i * sensors.len..(i + 1) * sensors.len];
            l.fill(sensors, src, self.last_actions[i], env.body(i), row);
        });
    }

    fn step(&mut self, actions: &[f32]) {
        for (i, a) in actions.chunks_exact(2).enumerate() {
            let clipped = [a[0].clamp(-1.0, 1.0), a[1].clamp(-1.0, 1.0)];
            let body = self.env.body(i);
            let limits = (body.max_lin_vel, body.max_ang_vel);
            let (v, w) = command(clipped, limits, &self.cfg.policy);
            self.commands[2 * i] = v;
            self.commands[2 * i + 1] = w;
            self.last_actions[i] = clipped;
        }
        self.env.step(&self.commands);
        for ((info, t), last) in self
            .env
            .infos()
            .iter()
            .zip(&mut self.transitions)
            .zip(&mut self.last_actions)
        {
            let done = info.outcome != Outcome::Running;
            *t = Transition {
                reward: info.reward,
                done,
                time_out: info.outcome == Outcome::TimeOut,
                success: info.success,
                share: info.goal_share,
                level: info.level,
            };
            if done {
                *last = [0.0; 2];
            }
        }
    }

    fn transitions(&self) -> &[Transition] {
        &self.transitions
    }

    fn place_on_level(&mut self, i: usize, level: usize) {
        self.env.place_on_level(i, level);
        self.last_actions[i] = [0.0; 2];
    }

    fn exploration(&self) -> bool {
        self.exploration
    }

    fn set_exploration(&mut self, on: bool) {
        self.exploration = on;
        self.env.set_exploration(on);
    }

    /// Switches the exploration bias off once the mean goal share of the last `num_envs`
    /// episodes reaches `reward.exploration_until`, counting only episodes that began after the
    /// first, shortened ones (about one episode length into the run).
    fn end_rollout(&mut self, ended: usize, goal_sum: f32, env_steps: u64) {
        let n = self.env.num_envs();
        let warm = env_steps >= n as u64 * self.cfg.episode_steps() as u64;
        if !self.exploration || !warm {
            return;
        }
        self.goal_window.0 += goal_sum;
        self.goal_window.1 += ended;
        if self.goal_window.1 >= n {
            let share = self.goal_window.0 / self.goal_window.1 as f32;
            if share >= self.cfg.reward.exploration_until {
                self.set_exploration(false);
            }
            self.goal_window = (0.0, 0);
        }
    }
}
