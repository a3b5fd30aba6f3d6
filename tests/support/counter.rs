//! The binary counter specification: a DFA that is one long cycle of states, told apart only by
//! how far each is from the goal — the hardest case for round-based minimization.
//!
//! n bits `c0 … c(n−1)`, all 0 at the first position, incremented at every step (bit i flips
//! exactly when every lower bit is 1), and eventually all 1. Its minimal DFA has 2^(n+1) + 1
//! states: after a correct prefix whose last value is v, the state is v and whether all ones
//! has been read yet (2^n − 1 values before, 2^n after: 2^(n+1) − 1 states, accepting exactly
//! after), plus the initial state and the rejecting sink; all are told apart by the next value
//! they expect and by acceptance.

/// The counter formula for `n ≥ 1` bits in the ltlf2dfa dialect (plain `X` is the strong next).
pub fn counter(n: usize) -> String {
    let bits: Vec<String> = (0..n).map(|i| format!("c{i}")).collect();
    let start: Vec<String> = bits.iter().map(|b| format!("!{b}")).collect();
    let mut steps = vec![format!("({} <-> X(!{}))", bits[0], bits[0])];
    for i in 1..n {
        let carry = bits[..i].join(" & ");
        steps.push(format!("(({b} <-> X({b})) <-> !({carry}))", b = bits[i]));
    }
    format!(
        "{} & G(X(true) -> ({})) & F({})",
        start.join(" & "),
        steps.join(" & "),
        bits.join(" & ")
    )
}

/// The number of states of the counter's minimal DFA (see the module doc).
pub fn counter_states(n: usize) -> usize {
    (1 << (n + 1)) + 1
}
