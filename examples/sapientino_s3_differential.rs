//! Sapientino S3 with the DIFFERENTIAL robot (the paper: about 1 hour). Tiny budget by
//! default; the full study:
//! `cargo run --release --example sapientino_s3_differential -- --seeds 10 --episodes 100000 --seconds 600`.

mod study;

use bolt::env::Environment;
use bolt::env::sapientino::{Agent, SPEC_S3, Sapientino};

fn main() {
    let outcome = study::Budget::from_args(50, 2, 10).and_then(|budget| {
        let make = || Box::new(Sapientino::new(Agent::Differential, 3)) as Box<dyn Environment>;
        study::run(
            "Sapientino S3 DIFFERENTIAL",
            &make,
            SPEC_S3,
            &[],
            0.999,
            &budget,
        )
    });
    if let Err(e) = outcome {
        eprintln!("error: {e}");
        std::process::exit(2);
    }
}
