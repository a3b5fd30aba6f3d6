//! Translate the members of every scalable family and print states, edges and time.
//!
//! `cargo run --release --example translate_families` runs small members (a second);
//! `… -- conj_f 4,8,12` runs the members you name. `bolt scale` is the full study (CSV, plots,
//! timeouts); this example shows the library calls it is made of.

use std::time::Instant;

use bolt::scale::Family;
use bolt::syntax::Arena;
use bolt::translate::{TranslateConfig, translate};

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let plan: Vec<(Family, Vec<usize>)> = match args.as_slice() {
        [family, sizes] => {
            let Some(f) = Family::from_name(family) else {
                eprintln!("unknown family `{family}`");
                std::process::exit(2);
            };
            let ns: Result<Vec<usize>, _> = sizes.split(',').map(str::parse).collect();
            match ns {
                Ok(ns) => vec![(f, ns)],
                Err(e) => {
                    eprintln!("bad sizes `{sizes}`: {e}");
                    std::process::exit(2);
                }
            }
        }
        _ => Family::ALL.iter().map(|&f| (f, vec![2, 4, 6])).collect(),
    };
    println!(
        "{:<16} {:>4} {:>8} {:>9} {:>10} {:>10}",
        "family", "n", "states", "expected", "edges", "seconds"
    );
    for (family, ns) in plan {
        for n in ns {
            let mut arena = Arena::new();
            let f = family.build(&mut arena, n, 1);
            let start = Instant::now();
            match translate(&arena, f, &TranslateConfig::default()) {
                Ok(d) => println!(
                    "{:<16} {:>4} {:>8} {:>9} {:>10} {:>10.4}",
                    family.name(),
                    n,
                    d.num_states(),
                    family
                        .expected_states(n)
                        .map_or("-".into(), |e| e.to_string()),
                    d.num_edges(),
                    start.elapsed().as_secs_f64()
                ),
                Err(e) => println!("{:<16} {:>4} error: {e}", family.name(), n),
            }
        }
    }
}
