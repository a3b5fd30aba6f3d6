//! CocktailParty with the minors rule (the paper: about 1 minute). Tiny budget by default; the
//! full study: `cargo run --release --example cocktail -- --seeds 10 --episodes 20000 --seconds 600`.

mod study;

use bolt::env::Environment;
use bolt::env::cocktail::{CocktailParty, SPEC};

fn main() {
    let outcome = study::Budget::from_args(50, 2, 10).and_then(|budget| {
        let make = || Box::new(CocktailParty::new(true)) as Box<dyn Environment>;
        study::run(
            "CocktailParty (john is a minor)",
            &make,
            SPEC,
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
