//! Breakout 4 × 5 with the MOVE agent (the paper: about 1 hour). Tiny budget by default (CI);
//! the default learners are n-step SARSA with a constant step size 0.1 (reliable here) and the
//! paper's n-step SARSA (step size 1/N) for comparison. The ten-seed study of
//! docs/environments.md: `cargo run --release --example breakout_4x5_move -- --seeds 10
//! --episodes 50000000 --seconds 180 --eval-every 500 --learners nsarsa-a0.1,nsarsa`.

mod study;

use bolt::env::Environment;
use bolt::env::breakout::Breakout;

fn main() {
    let outcome =
        study::Budget::from_args_with(20, 2, 10, &["nsarsa-a0.1", "nsarsa"]).and_then(|budget| {
            let spec = Breakout::new(4, 5, false).spec();
            let make = || Box::new(Breakout::new(4, 5, false)) as Box<dyn Environment>;
            study::run("Breakout 4×5 MOVE", &make, &spec, &[], 0.999, &budget)
        });
    if let Err(e) = outcome {
        eprintln!("error: {e}");
        std::process::exit(2);
    }
}
