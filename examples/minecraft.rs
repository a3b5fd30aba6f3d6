//! Minecraft, all ten tasks (1,215,000 combinations of DFA states, so CRM cannot replay them:
//! the default learners are n-step SARSA with and without shaping). Tiny budget by default;
//! the full study: `cargo run --release --example minecraft -- --seeds 10 --episodes 20000 --seconds 600`.

mod study;

use bolt::env::Environment;
use bolt::env::minecraft::{Minecraft, SPEC};

fn main() {
    let outcome = study::Budget::from_args(20, 2, 10).and_then(|mut budget| {
        if !std::env::args().any(|a| a == "--learners") {
            budget.learners = vec!["nsarsa".into(), "nsarsa+shaping".into()];
        }
        let make = || Box::new(Minecraft::new()) as Box<dyn Environment>;
        study::run("Minecraft, ten tasks", &make, SPEC, &[], 0.999, &budget)
    });
    if let Err(e) = outcome {
        eprintln!("error: {e}");
        std::process::exit(2);
    }
}
