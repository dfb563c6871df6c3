//! The wheeled group of DAgger: random wheeled bodies seen through diverse depth cameras
//! (§IV-B1), labelled by the wheeled expert, acting through a^uni's (v, ω).

use super::group::{Group, Unified};
use crate::config::{DistillConfig, WheelConfig};
use crate::env::VecEnv;
use crate::obs::WHEELED_PART;
use crate::policy::expert::{action_of, command};
use crate::policy::nav_act::unified_wheeled;
use crate::policy::{Embodiment, Expert, NavActPolicy};
use crate::task::Outcome;

pub struct WheeledGroup {
    env: VecEnv,
    expert: Expert,
    /// Each env's last executed command as the expert's normalised action (its a_{t−1}).
    last_share: Vec<[f32; 2]>,
}

impl WheeledGroup {
    /// `cfg.dagger.num_envs` envs of the expert's own simulation configuration `sim`, each
    /// episode drawing its camera from `cfg.camera`.
    pub fn new(cfg: &DistillConfig, mut sim: WheelConfig, expert: Expert) -> Self {
        sim.env.num_envs = cfg.dagger.num_envs;
        let env = VecEnv::training_with_cameras(&sim, cfg.camera.draw());
        let n = env.num_envs();
        WheeledGroup {
            env,
            expert,
            last_share: vec![[0.0; 2]; n],
        }
    }

    fn limits(&self, i: usize) -> (f32, f32) {
        let b = self.env.body(i);
        (b.max_lin_vel, b.max_ang_vel)
    }
}

impl Group for WheeledGroup {
    fn num_envs(&self) -> usize {
        self.env.num_envs()
    }

    fn robot(&self, i: usize) -> Embodiment {
        Embodiment {
            body: self.env.body(i).clone(),
            ray_origin: (0.0, 0.0),
            walked: false,
        }
    }

    fn part(&self) -> &'static Unified {
        &WHEELED_PART
    }

    fn observe(&self, student: &mut NavActPolicy, first: usize) {
        let envs: Vec<usize> = (first..first + self.num_envs()).collect();
        student.observe(self.env.layout(), self.env.obs(), (first, &envs));
    }

    fn labels(&mut self) -> Vec<Unified> {
        let env = &self.env;
        let last = &self.last_share;
        let all: Vec<usize> = (0..env.num_envs()).collect();
        let shares = self
            .expert
            .shares(env.layout(), env.obs(), &all, |i| (last[i], env.body(i)));
        let net = &self.expert.meta.config.policy;
        shares
            .iter()
            .enumerate()
            .map(|(i, &s)| {
                let (v, w) = command(s, self.limits(i), net);
                unified_wheeled(v, w)
            })
            .collect()
    }

    fn student_action(
        &self,
        student: &NavActPolicy,
        first: usize,
        i: usize,
        a: &Unified,
    ) -> Unified {
        let (v, w) = student.command(first + i, a);
        unified_wheeled(v, w)
    }

    fn error(&self, i: usize, student: &Unified, expert: &Unified) -> f32 {
        let (max_v, max_w) = self.limits(i);
        0.5 * ((student[0] - expert[0]).abs() / max_v + (student[1] - expert[1]).abs() / max_w)
    }

    fn step(&mut self, executed: &[Unified]) {
        let net = &self.expert.meta.config.policy;
        let mut commands = Vec::with_capacity(2 * executed.len());
        for (i, a) in executed.iter().enumerate() {
            self.last_share[i] = action_of((a[0], a[1]), self.limits(i), net);
            commands.extend_from_slice(&a[..2]);
        }
        self.env.step(&commands);
        for i in 0..self.num_envs() {
            if self.ended(i).is_some() {
                self.last_share[i] = [0.0; 2];
            }
        }
    }

    fn ended(&self, i: usize) -> Option<bool> {
        let info = &self.env.infos()[i];
        (info.outcome != Outcome::Running).then_some(info.success)
    }

    fn level(&self, i: usize) -> usize {
        self.env.subfield(i).level
    }

    fn step_level(&self, i: usize) -> usize {
        self.env.infos()[i].level
    }

    fn place_on_level(&mut self, i: usize, level: usize) {
        self.env.place_on_level(i, level);
        self.last_share[i] = [0.0; 2];
    }
}
