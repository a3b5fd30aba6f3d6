use bolt::alphabet::Alphabet;
use bolt::scale::Family;
use bolt::syntax::Arena;
use bolt::translate::{TranslateConfig, translate, translate_unminimized};
use std::sync::Arc;
use std::time::Instant;
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let fam = Family::from_name(&args[1]).unwrap();
    for n in args[2].split(',') {
        let n: usize = n.parse().unwrap();
        let mut arena = Arena::new();
        let f = fam.build(&mut arena, n, 1);
        let names: Vec<String> = arena
            .atoms(f)
            .into_iter()
            .map(|a| arena.atom_name(a).to_owned())
            .collect();
        let ab = Arc::new(Alphabet::new(names).unwrap());
        let t = Instant::now();
        let raw = translate_unminimized(&arena, f, &ab, &TranslateConfig::default()).unwrap();
        let t1 = t.elapsed().as_secs_f64();
        let t = Instant::now();
        let d = translate(&arena, f, &TranslateConfig::default()).unwrap();
        println!(
            "{} n={} raw={} raw_edges={} raw_s={:.4} states={} expected={:?} edges={} secs={:.4}",
            fam.name(),
            n,
            raw.num_states(),
            raw.num_edges(),
            t1,
            d.num_states(),
            fam.expected_states(n),
            d.num_edges(),
            t.elapsed().as_secs_f64()
        );
    }
}
