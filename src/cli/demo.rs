//! `bolt` with no arguments: the whole pipeline on built-in data, in a few seconds.
//!
//! 1. parse a built-in spec document (the CocktailParty bolt of `specs/cocktail.bolt`),
//! 2. translate each named formula to its minimal DFA and print its size,
//! 3. check a built-in trace against the spec with the monitor,
//! 4. train a CRM agent in the grid world restrained by "red, then green, then blue" and print
//!    what its greedy policy achieves.

use std::process::ExitCode;
use std::sync::Arc;
use std::time::Instant;

use bolt::agent::{Algorithm, LearnerConfig, RunConfig, train};
use bolt::alphabet::Alphabet;
use bolt::bolt::{Bolt, BoltConfig};
use bolt::env::{EnvOptions, make_env};
use bolt::monitor::{Monitor, MonitorConfig};
use bolt::spec::Spec;
use bolt::syntax::{Dialect, print};
use bolt::translate::{TranslateConfig, Translator};

const SPEC: &str = include_str!("../../specs/cocktail.bolt");

/// Run the demonstration.
pub fn run() -> anyhow::Result<ExitCode> {
    outln!(
        "bolt {} — LTLf/LDLf/PLTLf to minimal symbolic DFAs, and restraining bolts\n",
        env!("CARGO_PKG_VERSION")
    );
    outln!("1. The built-in spec document specs/cocktail.bolt:");
    let spec = Spec::parse(SPEC, &[]).map_err(|e| anyhow::anyhow!("built-in spec: {e}"))?;
    let alphabet = Arc::new(Alphabet::new(&spec.fluents)?);
    let mut dfas = Vec::new();
    outln!(
        "   {} fluents; {} formulas\n",
        spec.fluents.len(),
        spec.formulas.len()
    );
    outln!("2. Each formula translated to its minimal DFA:");
    let translator = Translator::default().alphabet(alphabet.clone());
    for nf in &spec.formulas {
        let start = Instant::now();
        let dfa = translator.translate(&spec.arena, nf.formula)?.dfa;
        let text = print::to_string(&spec.arena, nf.formula, Dialect::Default);
        let shown: String = if text.chars().count() > 70 {
            text.chars().take(67).chain("...".chars()).collect()
        } else {
            text
        };
        outln!(
            "   {:<24} {:>3} states {:>4} edges  {:>7.2} ms   {shown}",
            nf.name,
            dfa.num_states(),
            dfa.num_edges(),
            start.elapsed().as_secs_f64() * 1e3
        );
        dfas.push(dfa);
    }
    outln!("\n3. A trace checked by the monitor (john, a minor, is served a beer):");
    let mut monitor = Monitor::new(&dfas, &MonitorConfig::default())?;
    let steps: [&[&str]; 3] = [
        &["john_minor"],
        &["john_minor", "deliver_coke_mary"],
        &["john_minor", "deliver_beer_john"],
    ];
    for names in steps {
        let letter: Vec<bool> = spec
            .fluents
            .iter()
            .map(|f| names.contains(&f.as_str()))
            .collect();
        monitor.step(&letter);
    }
    for (nf, v) in spec.formulas.iter().zip(monitor.verdicts()) {
        outln!("   {:<24} {v}", nf.name);
    }
    outln!("\n4. A CRM agent in the 5×5 grid world, restrained by `F(red & F(green & F blue))`:");
    let mut env = make_env("gridworld", &EnvOptions::new())?;
    let text = env.default_spec().unwrap_or_default();
    let grid_spec = Spec::parse(&text, &[]).map_err(|e| anyhow::anyhow!("grid spec: {e}"))?;
    let fluents = env.info().fluents.clone();
    let mut bolt = Bolt::from_spec(
        &grid_spec,
        &TranslateConfig::default(),
        BoltConfig::default(),
        &fluents,
    )?;
    let learner = LearnerConfig::with_algorithm(Algorithm::Crm);
    let run = RunConfig::new().episodes(300).eval_every(50);
    let result = train(env.as_mut(), &mut bolt, &learner, &run, None)?;
    let goal = result
        .curve
        .iter()
        .rev()
        .find(|r| r.greedy)
        .is_some_and(|r| r.goal);
    outln!(
        "   {} episodes, {} environment steps in {:.2} s; the greedy policy {} the bolt",
        result.episodes,
        result.env_steps,
        result.seconds,
        if goal {
            "satisfies"
        } else {
            "does not yet satisfy"
        }
    );
    outln!(
        "\nNext: `bolt --help`, `bolt translate 'G(a -> F b)' --format dot`, `bolt train --list`."
    );
    Ok(ExitCode::SUCCESS)
}
