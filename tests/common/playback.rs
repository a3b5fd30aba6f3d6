//! An environment that plays back one word, a letter per step, so that a bolt can be stepped on
//! given traces through its public sensor interface (the bolt's tests and the matrix).
//! Its observation is the number of letters read; before the first step its sensor reports
//! every fluent false. O(fluents) per step.

use bolt::env::{ActionId, EnvInfo, Environment, Observation, StepResult};

/// Plays back `word`; its sensor reports the letter of the last step.
pub struct Playback {
    info: EnvInfo,
    word: Vec<Vec<bool>>,
    t: usize,
}

impl Playback {
    /// Plays back `word` (letters over `fluents`, in sensor order).
    pub fn new(fluents: &[impl AsRef<str>], word: Vec<Vec<bool>>) -> Self {
        Playback {
            info: EnvInfo {
                name: "playback".into(),
                num_actions: 1,
                action_names: vec!["next".into()],
                num_observations: word.len() as u64 + 1,
                fluents: fluents.iter().map(|f| f.as_ref().to_owned()).collect(),
            },
            word,
            t: 0,
        }
    }
}

impl Environment for Playback {
    fn info(&self) -> &EnvInfo {
        &self.info
    }
    fn reset(&mut self, _seed: u64) -> Observation {
        self.t = 0;
        Observation(0)
    }
    fn step(&mut self, _action: ActionId) -> StepResult {
        self.t = (self.t + 1).min(self.word.len());
        StepResult {
            observation: Observation(self.t as u64),
            reward: 0.0,
            terminated: false,
            truncated: false,
        }
    }
    fn sense(&self, fluents: &mut [bool]) {
        match self.t.checked_sub(1) {
            Some(i) => fluents.copy_from_slice(&self.word[i]),
            None => fluents.fill(false),
        }
    }
    fn render(&self) -> String {
        self.t.to_string()
    }
}
