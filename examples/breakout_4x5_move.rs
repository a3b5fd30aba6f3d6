//! Breakout 4 × 5 with the MOVE agent (the paper: about 1 hour). Tiny budget by default;
//! the full study: `cargo run --release --example breakout_4x5_move -- --seeds 10 --episodes 20000 --seconds 600`.

mod study;

use bolt::env::Environment;
use bolt::env::breakout::Breakout;

fn main() {
    let outcome = study::Budget::from_args(20, 2, 10).and_then(|budget| {
        let spec = Breakout::new(4, 5, false).spec();
        let make = || Box::new(Breakout::new(4, 5, false)) as Box<dyn Environment>;
        study::run("Breakout 4×5 MOVE", &make, &spec, &[], 0.999, &budget)
    });
    if let Err(e) = outcome {
        eprintln!("error: {e}");
        std::process::exit(2);
    }
}
