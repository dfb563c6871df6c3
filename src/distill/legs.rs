//! The quadruped group of DAgger: random bodies of one size class on the navigation task of
//! their expert (`configs/quad_*.toml`: its terrain, curriculum and randomisation), with the
//! unified rays cast from each body's front camera, labelled by that class's navigation expert,
//! acting through a^uni's 12 joint targets.
//!
//! The joint part of a^uni is the target's offset from the default pose in radians (the
//! expert's action times its action scale), so that one number means one angle on every body;
//! an executed offset reaches the env divided by the scale again.

use super::group::{Group, Unified};
use crate::embodiment::JOINTS;
use crate::env::{QuadrupedEnv, TrainEnv};
use crate::error::{Error, Result};
use crate::eval::legs::{command_limits, walked_embodiment};
use crate::obs::{ExpertSpec, JOINT_TARGETS, QUADRUPED_PART, UNIFIED_ACTION};
use crate::policy::{Embodiment, LocoPolicy, NavActPolicy};

pub struct LegGroup {
    env: QuadrupedEnv,
    expert: LocoPolicy,
    /// The expert's action scale, rad per unit of action, and its clip, in units.
    scale: f32,
    clip: f32,
    raw: Vec<f32>,
}

impl LegGroup {
    /// `num_envs` envs of the navigation expert's own training configuration, with rays;
    /// `name` (the expert's file) is what an error names.
    pub fn new(expert: LocoPolicy, num_envs: usize, name: &str) -> Result<Self> {
        let mut cfg = expert.meta.config.clone();
        cfg.sim.env.num_envs = num_envs;
        let env = QuadrupedEnv::training(&cfg, true)?;
        if !expert.reads(env.layout()) {
            return Err(Error::config(
                name,
                "its observation layout is not the one its own configuration builds",
            ));
        }
        Ok(LegGroup {
            scale: cfg.action_scale(),
            clip: cfg.command.action_clip,
            raw: vec![0.0; num_envs * JOINTS],
            env,
            expert,
        })
    }
}

impl Group for LegGroup {
    fn num_envs(&self) -> usize {
        self.env.num_envs()
    }

    /// The body as the legged evaluation shows it to a (v, ω) policy: its footprint and the
    /// expert's command limits, the rays from its camera.
    fn robot(&self, i: usize) -> Embodiment {
        walked_embodiment(self.env.sim(i).body(), command_limits(&self.expert))
    }

    fn part(&self) -> &'static Unified {
        &QUADRUPED_PART
    }

    fn observe(&self, student: &mut NavActPolicy, first: usize) {
        let envs: Vec<usize> = (first..first + self.num_envs()).collect();
        student.observe(self.env.layout(), self.env.obs(), (first, &envs));
    }

    fn labels(&mut self) -> Vec<Unified> {
        self.expert
            .act(self.env.layout(), self.env.obs(), &mut self.raw);
        self.raw
            .chunks_exact(JOINTS)
            .map(|raw| {
                let mut a = [0.0; UNIFIED_ACTION];
                for (q, r) in a[JOINT_TARGETS].iter_mut().zip(raw) {
                    *q = r * self.scale;
                }
                a
            })
            .collect()
    }

    fn student_action(&self, _: &NavActPolicy, _: usize, _: usize, a: &Unified) -> Unified {
        let limit = self.clip * self.scale;
        let mut out = [0.0; UNIFIED_ACTION];
        for (o, q) in out[JOINT_TARGETS].iter_mut().zip(&a[JOINT_TARGETS]) {
            *o = q.clamp(-limit, limit);
        }
        out
    }

    fn error(&self, _: usize, student: &Unified, expert: &Unified) -> f32 {
        let diff: f32 = student[JOINT_TARGETS]
            .iter()
            .zip(&expert[JOINT_TARGETS])
            .map(|(s, e)| (s - e).abs())
            .sum();
        diff / (JOINTS as f32 * self.clip * self.scale)
    }

    fn step(&mut self, executed: &[Unified]) {
        for (raw, a) in self.raw.chunks_exact_mut(JOINTS).zip(executed) {
            for (r, q) in raw.iter_mut().zip(&a[JOINT_TARGETS]) {
                *r = q / self.scale;
            }
        }
        TrainEnv::step(&mut self.env, &self.raw);
    }

    fn ended(&self, i: usize) -> Option<bool> {
        let info = &self.env.infos()[i];
        info.reset.then_some(info.success)
    }

    fn level(&self, i: usize) -> usize {
        self.env.level(i)
    }

    fn step_level(&self, i: usize) -> usize {
        self.env.infos()[i].level
    }

    fn place_on_level(&mut self, i: usize, level: usize) {
        self.env.place_on_level(i, level);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::SizeClass;
    use crate::obs::{RAY_MAX, RAY_MIN};
    use crate::policy::Policy;

    fn group(n: usize) -> LegGroup {
        let expert = LocoPolicy::shipped_expert(SizeClass::Small).unwrap();
        LegGroup::new(expert, n, "quad-expert").unwrap()
    }

    #[test]
    fn joint_targets_go_through_the_bodies_action_scale_both_ways() {
        let mut g = group(3);
        for i in 0..3 {
            assert_eq!(g.scale, g.env.sim(i).body().action_scale);
        }
        let labels = g.labels();
        assert_eq!(labels.len(), 3);
        for (a, raw) in labels.iter().zip(g.raw.chunks_exact(JOINTS)) {
            assert_eq!(&a[..JOINT_TARGETS.start], &[0.0, 0.0]);
            for (q, r) in a[JOINT_TARGETS].iter().zip(raw) {
                assert!(r.abs() <= g.clip);
                assert!((q - r * g.scale).abs() < 1e-6);
            }
        }
        assert!(labels.iter().any(|a| a.iter().any(|q| *q != 0.0)));
        g.step(&labels);
        let l = g.env.layout().clone();
        for (i, a) in labels.iter().enumerate() {
            if g.env.infos()[i].reset {
                continue;
            }
            let row = &g.env.obs()[i * l.len..(i + 1) * l.len];
            for (taken, q) in row[l.action.clone()].iter().zip(&a[JOINT_TARGETS]) {
                assert!((taken - q / g.scale).abs() < 1e-5, "{taken} vs {q}");
            }
        }
    }

    #[test]
    fn the_student_reads_the_envs_goal_speed_and_rays() {
        let g = group(4);
        let nav = &g.expert.meta.config.navigation.as_ref().unwrap().task;
        let mut student = NavActPolicy::shipped().unwrap();
        let robots: Vec<Embodiment> = (0..4).map(|i| g.robot(i)).collect();
        student.reset(&robots, 0.02);
        g.observe(&mut student, 0);
        let u = student.meta.layout.clone();
        for i in 0..4 {
            let w = student.window(i);
            let token = &w[w.len() - u.len..];
            let v_ref = token[u.v_ref];
            assert!(
                (nav.ref_speed[0]..=nav.ref_speed[1]).contains(&v_ref),
                "{v_ref}"
            );
            let goal = token[u.goal.start].hypot(token[u.goal.start + 1]);
            assert!(goal > 0.0 && goal <= nav.goal_distance[1] + 1.0, "{goal}");
            assert!(token[u.rays.clone()]
                .iter()
                .all(|r| (RAY_MIN..=RAY_MAX).contains(r)));
            assert!(token[u.proprio.clone()].iter().any(|x| *x != 0.0));
        }
    }

    #[test]
    fn the_student_is_held_to_the_experts_range_and_its_error_is_a_share() {
        let g = group(1);
        let student = NavActPolicy::shipped().unwrap();
        let wild = [5.0; UNIFIED_ACTION];
        let held = g.student_action(&student, 0, 0, &wild);
        let limit = g.clip * g.scale;
        assert_eq!(&held[..JOINT_TARGETS.start], &[0.0, 0.0]);
        assert!(held[JOINT_TARGETS].iter().all(|&q| q == limit));
        let zero = [0.0; UNIFIED_ACTION];
        assert!((g.error(0, &held, &zero) - 1.0).abs() < 1e-6);
        assert_eq!(g.error(0, &held, &held), 0.0);
    }
}
