//! Sapientino S2 with the OMNI robot (the paper: about 3 minutes). Tiny budget by default;
//! the full study: `cargo run --release --example sapientino_s2_omni -- --seeds 10 --episodes 20000 --seconds 600`.

mod study;

use bolt::env::Environment;
use bolt::env::sapientino::{Agent, SPEC_S2, Sapientino};

fn main() {
    let outcome = study::Budget::from_args(50, 2, 10).and_then(|budget| {
        let make = || Box::new(Sapientino::new(Agent::Omni, 2)) as Box<dyn Environment>;
        study::run("Sapientino S2 OMNI", &make, SPEC_S2, &[], 0.999, &budget)
    });
    if let Err(e) = outcome {
        eprintln!("error: {e}");
        std::process::exit(2);
    }
}
