//! `Group`: the envs of one body kind with the expert that labels them, as multi-expert DAgger
//! (paper §IV-B3) drives them. The student sees every group through the unified observation
//! and acts through the unified action (eq. 4); each group turns a^uni into its own envs'
//! actions and reads only its own action dims, so that one DAgger loop serves wheels and legs.

use crate::obs::UNIFIED_ACTION;
use crate::policy::{Embodiment, NavActPolicy};

/// A unified action a^uni.
pub type Unified = [f32; UNIFIED_ACTION];

pub trait Group: Send {
    fn num_envs(&self) -> usize;
    /// Env `i`'s robot as the student sees it: its size (and a wheeled body's limits).
    fn robot(&self, i: usize) -> Embodiment;
    /// The entries of a^uni its bodies read (the action part of the loss mask).
    fn part(&self) -> &'static Unified;
    /// Appends each env's unified observation to the memory of the student's env `first + i`.
    fn observe(&self, student: &mut NavActPolicy, first: usize);
    /// The expert's action for every env, from its privileged rows, as a^uni.
    fn labels(&mut self) -> Vec<Unified>;
    /// What env `i` (the student's env `first + i`) executes of the student's action `a`:
    /// `a` within the body's limits, zero outside its own dims.
    fn student_action(
        &self,
        student: &NavActPolicy,
        first: usize,
        i: usize,
        a: &Unified,
    ) -> Unified;
    /// How far the student's own action (`student_action`) is from the expert's, as a share
    /// of env `i`'s limits, mean over the body's dims.
    fn error(&self, i: usize, student: &Unified, expert: &Unified) -> f32;
    /// One control step of every env with the actions executed.
    fn step(&mut self, executed: &[Unified]);
    /// Whether env `i`'s episode ended in the last step (it has begun its next), and if so
    /// whether at the goal.
    fn ended(&self, i: usize) -> Option<bool>;
    /// The curriculum level env `i` stands on now (its next episode's, where one just ended).
    fn level(&self, i: usize) -> usize;
    /// The level of the subfield env `i`'s last step was taken on.
    fn step_level(&self, i: usize) -> usize;
    /// Moves env `i` to `level` with a fresh body and episode (resuming a run).
    fn place_on_level(&mut self, i: usize, level: usize);
}
