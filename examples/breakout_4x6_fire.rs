//! Breakout 4 × 6 with the MOVE+FIRE agent (the paper: about 5 minutes). Tiny budget by default;
//! the full study: `cargo run --release --example breakout_4x6_fire -- --seeds 10 --episodes 20000 --seconds 600`.

mod study;

use bolt::env::Environment;
use bolt::env::breakout::Breakout;

fn main() {
    let outcome = study::Budget::from_args(20, 2, 10).and_then(|budget| {
        let spec = Breakout::new(4, 6, true).spec();
        let make = || Box::new(Breakout::new(4, 6, true)) as Box<dyn Environment>;
        study::run("Breakout 4×6 MOVE+FIRE", &make, &spec, &[], 0.999, &budget)
    });
    if let Err(e) = outcome {
        eprintln!("error: {e}");
        std::process::exit(2);
    }
}
