//! The library in ten lines: parse, translate, run, monitor, compare, export. The README shows
//! the same code; `cargo run --release --example library_tour` checks it (in milliseconds).

use std::sync::Arc;

use bolt::alphabet::Alphabet;
use bolt::monitor::{Monitor, MonitorConfig, Verdict};
use bolt::syntax::{Arena, Dialect, parse_formula};
use bolt::translate::{TranslateConfig, Translator};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut arena = Arena::new();
    let spec = parse_formula(&mut arena, "G(request -> F grant)", Dialect::Default)?;
    let other = parse_formula(&mut arena, "G(request -> X[!] grant)", Dialect::Default)?;
    let names = ["request".to_string(), "grant".to_string()];
    let fluents = Arc::new(Alphabet::new(&names)?); // the letters' order: [request, grant]
    let translator = Translator::new(TranslateConfig::default()).alphabet(fluents);
    let dfa = translator.translate(&arena, spec)?.dfa; // minimal, complete
    let strict = translator.translate(&arena, other)?.dfa;
    assert_eq!(dfa.num_states(), 3);
    assert!(dfa.accepts(&[vec![true, false], vec![false, true]])); // {request} then {grant}
    let mut monitor = Monitor::new([&dfa], &MonitorConfig::default())?;
    monitor.step(&[true, false]);
    assert_eq!(monitor.verdicts()[0], Verdict::CurrentlyViolated);
    let difference = bolt::product::equivalent(&dfa, &strict)?; // a shortest trace, if any
    println!("{} states; told apart by {difference:?}", dfa.num_states());
    print!("{}", bolt::export::to_dot(&dfa));
    Ok(())
}
