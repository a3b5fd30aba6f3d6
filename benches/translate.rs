//! Translation and minimization benchmarks, one group per layer.
//!
//! `cargo bench --bench translate` measures formula → minimal DFA on members of the scalable
//! families (both strategies) and minimization alone on unminimized DFAs.

use std::sync::Arc;

use bolt::alphabet::Alphabet;
use bolt::minimize::{Algorithm, MinimizeConfig, minimize};
use bolt::scale::Family;
use bolt::syntax::Arena;
use bolt::translate::{Strategy, TranslateConfig, Translator, translate};
use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};

const CASES: [(Family, usize); 9] = [
    (Family::ConjF, 10),
    (Family::GfResp, 6),
    (Family::NestedUntil, 20),
    (Family::Xn, 64),
    (Family::NthLast, 12),
    (Family::BreakoutR2, 50),
    (Family::BreakoutEvR2, 16),
    (Family::Sapientino, 64),
    (Family::RandomClauses, 40),
];

fn translation(c: &mut Criterion) {
    let mut group = c.benchmark_group("translate");
    group.sample_size(10);
    for (family, n) in CASES {
        let mut arena = Arena::new();
        let f = family.build(&mut arena, n, 1);
        for strategy in [Strategy::Direct, Strategy::Compositional] {
            let config = TranslateConfig {
                strategy,
                ..TranslateConfig::default()
            };
            let id = BenchmarkId::new(format!("{}/{strategy:?}", family.name()), n);
            group.bench_function(id, |b| {
                b.iter(|| translate(&arena, f, &config).map(|d| d.num_states()))
            });
        }
    }
    group.finish();
}

fn minimization(c: &mut Criterion) {
    let mut group = c.benchmark_group("minimize");
    group.sample_size(10);
    for (family, n) in [
        (Family::ConjF, 10),
        (Family::NthLast, 12),
        (Family::BreakoutEvR2, 16),
    ] {
        let mut arena = Arena::new();
        let f = family.build(&mut arena, n, 1);
        let names: Vec<String> = arena
            .atoms(f)
            .into_iter()
            .map(|a| arena.atom_name(a).to_owned())
            .collect();
        let Ok(alphabet) = Alphabet::new(names) else {
            continue;
        };
        let Ok(raw) = Translator::new(TranslateConfig::default())
            .alphabet(Arc::new(alphabet).clone())
            .minimize(false)
            .translate(&arena, f)
            .map(|t| t.dfa)
        else {
            continue;
        };
        for algorithm in [Algorithm::Auto, Algorithm::Moore, Algorithm::Hopcroft] {
            let id = BenchmarkId::new(format!("{}/{algorithm:?}", family.name()), n);
            group.bench_function(id, |b| {
                b.iter(|| minimize(&raw, &MinimizeConfig::new().algorithm(algorithm)).num_states())
            });
        }
    }
    group.finish();
}

criterion_group!(benches, translation, minimization);
criterion_main!(benches);
