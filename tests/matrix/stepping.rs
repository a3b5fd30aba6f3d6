//! The stepping cells of the matrix: the monitor in each form and the bolt, run on a row's
//! sampled traces against `Dfa::step`, the evaluator's verdicts, and verdict classes worked out
//! here from the DFA's successors alone. Cost: O(states + edges) for the classes, then one step
//! of each form per letter of every sample.

use bolt::automaton::{Dfa, StateId};
use bolt::env::{ActionId, Environment, FluentView};
use bolt::monitor::Verdict;

use super::common::playback::Playback;
use super::{Fault, Ran, Subject, bolt_of, fault, monitor};

/// The verdict class of every state, from its successors alone: permanently satisfied when no
/// rejecting state is reachable, permanently violated when no accepting one is.
pub fn verdict_classes(d: &Dfa) -> Vec<Verdict> {
    let n = d.num_states();
    let mut preds: Vec<Vec<usize>> = vec![Vec::new(); n];
    for s in d.states() {
        for t in d.successors(s) {
            preds[t.index()].push(s.index());
        }
    }
    let reaches = |accepting: bool| {
        let mut seen: Vec<bool> = d.states().map(|s| d.is_accepting(s) == accepting).collect();
        let mut stack: Vec<usize> = (0..n).filter(|&s| seen[s]).collect();
        while let Some(t) = stack.pop() {
            for &p in &preds[t] {
                if !seen[p] {
                    seen[p] = true;
                    stack.push(p);
                }
            }
        }
        seen
    };
    let (to_accepting, to_rejecting) = (reaches(true), reaches(false));
    d.states()
        .map(
            |s| match (to_accepting[s.index()], to_rejecting[s.index()]) {
                (_, false) => Verdict::PermanentlySatisfied,
                (false, _) => Verdict::PermanentlyViolated,
                _ if d.is_accepting(s) => Verdict::CurrentlySatisfied,
                _ => Verdict::CurrentlyViolated,
            },
        )
        .collect()
}

fn dual(v: Verdict) -> Verdict {
    match v {
        Verdict::PermanentlySatisfied => Verdict::PermanentlyViolated,
        Verdict::PermanentlyViolated => Verdict::PermanentlySatisfied,
        Verdict::CurrentlySatisfied => Verdict::CurrentlyViolated,
        Verdict::CurrentlyViolated => Verdict::CurrentlySatisfied,
    }
}

/// One stepping form on every sample: states, verdicts and acceptance on every prefix.
pub fn run_form(s: &Subject, d: &Dfa, classes: &[Verdict], form: &str) -> Result<Ran, Fault> {
    let complement = d.complement();
    let (mut m, built) = monitor(form, d, &complement)?;
    if !built {
        return Ok(Ran::NotBuilt);
    }
    let c = m.dfa(0).clone();
    for sample in &s.samples {
        m.reset();
        let mut q = d.initial();
        for k in 0..=sample.word.len() {
            let at = &sample.word[..k];
            if k > 0 {
                let (prev, letter) = (q, &sample.word[k - 1]);
                q = d.step(q, letter);
                m.step(letter);
                let direct = match form {
                    "dense" => {
                        let fluents = c.table_fluents().ok_or("no table".to_owned())?;
                        let index = fluents
                            .iter()
                            .enumerate()
                            .map(|(j, f)| usize::from(letter[f.index()]) << j)
                            .sum();
                        c.step_table(prev, index)
                    }
                    _ => (c.step_diagram(prev, letter), classes[q.index()]),
                };
                if direct.0 != q || (form == "dense" && direct.1 != classes[q.index()]) {
                    return Err(fault(format!("its own step gives {direct:?}"), at));
                }
            }
            let mut expected = vec![(q, classes[q.index()])];
            if form == "grouped" {
                expected.push((q, dual(classes[q.index()])));
            }
            let got: Vec<(StateId, Verdict)> = m
                .states()
                .iter()
                .copied()
                .zip(m.verdicts().iter().copied())
                .collect();
            if got != expected {
                return Err(fault(format!("monitor {got:?}, DFA {expected:?}"), at));
            }
            if got[0].1.is_satisfied() != sample.verdicts[k] {
                return Err(fault(format!("monitor says {}", got[0].1), at));
            }
        }
    }
    Ok(Ran::Checked)
}

/// The bolt on every sample: its state, reward, goal and termination after each step.
pub fn run_bolt(s: &Subject, d: &Dfa, classes: &[Verdict]) -> Result<Ran, Fault> {
    let mut bolt = bolt_of(d, &s.names)?;
    for sample in &s.samples {
        let mut env = Playback::new(&s.names, sample.word.clone());
        env.reset(0);
        bolt.reset();
        let mut q = d.initial();
        if bolt.summary().goal != sample.verdicts[0] {
            return Err(fault("goal on the empty prefix".into(), &[]));
        }
        for (k, letter) in sample.word.iter().enumerate() {
            let r = env.step(ActionId(0));
            let step = bolt.step(&FluentView::new(&env), &r);
            q = d.step(q, letter);
            let entered = sample.verdicts[k + 1] && !sample.verdicts[k];
            let at = &sample.word[..=k];
            let expected = (
                q,
                sample.verdicts[k + 1],
                if entered { 1.0 } else { 0.0 },
                classes[q.index()] == Verdict::PermanentlyViolated,
            );
            let got = (
                bolt.states()[0],
                bolt.summary().goal,
                step.reward,
                step.terminated,
            );
            if got != expected || step.truncated {
                return Err(fault(
                    format!(
                        "(state, goal, reward, terminated): bolt {got:?}, expected {expected:?}"
                    ),
                    at,
                ));
            }
        }
    }
    Ok(Ran::Checked)
}
