//! `TrainEnv`: training envs of any body kind as PPO sees them (rsl_rl's `VecEnv`:
//! observation rows, actions, rewards, dones), so that one trainer drives wheels and legs.

/// What one env's control step gave the learner.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Transition {
    pub reward: f32,
    /// The episode ended in this step (the env has begun its next one).
    pub done: bool,
    /// It ended by its time limit, not by a failure: the return is bootstrapped from the value.
    pub time_out: bool,
    /// At an episode's end: the task's success (navigation: within the goal tolerance;
    /// locomotion: it did not fall).
    pub success: bool,
    /// At an episode's end: the task's score as a share of its maximum (navigation: the goal
    /// reward; locomotion: the mean velocity-tracking kernel).
    pub share: f32,
    /// The curriculum level of the subfield the step was taken on.
    pub level: usize,
}

/// N training envs of one task.
pub trait TrainEnv: Send {
    fn num_envs(&self) -> usize;
    /// Writes every env's expert observation row (before normalisation) into `rows`.
    fn observe(&self, rows: &mut [f32]);
    /// One control step of every env with the policy's raw actions (the env clips them).
    fn step(&mut self, actions: &[f32]);
    /// How each env's last step went.
    fn transitions(&self) -> &[Transition];
    /// Moves env `i` to `level` with a fresh body and episode (resuming a run).
    fn place_on_level(&mut self, i: usize, level: usize);
    /// Whether a reward bias for early learning (the wheeled exploration term) is still on.
    fn exploration(&self) -> bool {
        false
    }
    fn set_exploration(&mut self, _on: bool) {}
    /// Called after each rollout with the episodes it ended and the sum of their shares, and
    /// the env steps of the run so far: where the task switches its bias off.
    fn end_rollout(&mut self, _ended: usize, _share_sum: f32, _env_steps: u64) {}
}
