//! Every family with a closed form against that form for small n, and against the sizes the
//! reference tools agree on (shared/peers/results.md, measured with LTLf2DFA, Lydia, Spot and
//! flloat; copied here by hand so the test does not need those tools).

use bolt::scale::{Family, Status, StudyConfig, Subject, measure, run_study};
use bolt::syntax::Arena;
use bolt::translate::{Strategy, TranslateConfig, translate};

/// The largest n checked per family, so that the whole loop stays within a few seconds in a
/// debug build (the exponential families stop at 2^7 or so states).
fn max_n(f: Family) -> usize {
    match f {
        Family::ConjF | Family::GConjF | Family::GfResp | Family::NthLast => 6,
        Family::BreakoutR3 | Family::BreakoutEvR2 => 6,
        Family::RandomClauses => 0,
        _ => 12,
    }
}

#[test]
fn closed_forms_hold_for_small_members() {
    for family in Family::ALL {
        for n in 1..=max_n(family) {
            let Some(expected) = family.expected_states(n) else {
                panic!("{} has no closed form at n = {n}", family.name());
            };
            for strategy in [Strategy::Direct, Strategy::Compositional] {
                let mut arena = Arena::new();
                let f = family.build(&mut arena, n, 0);
                let config = TranslateConfig {
                    strategy,
                    ..TranslateConfig::default()
                };
                let dfa = translate(&arena, f, &config).unwrap();
                assert_eq!(
                    dfa.num_states() as u64,
                    expected,
                    "{} n = {n} ({strategy:?})",
                    family.name()
                );
            }
        }
    }
}

#[test]
fn reference_tools_agree_with_the_closed_forms() {
    // (family, n, normalised minimal size every reference tool reported in results.md)
    let table = [
        ("conj_f", 12, 4096),
        ("gf_resp", 9, 513),
        ("nested_until", 18, 19),
        ("xn", 128, 131),
        ("nth_last", 18, 524_288),
        ("breakout_r2", 128, 3),
        ("breakout_r3", 96, 3),
        ("breakout_ev_r2", 80, 242),
        ("sapientino", 128, 130),
    ];
    for (name, n, states) in table {
        let family = Family::from_name(name).unwrap();
        assert_eq!(family.expected_states(n), Some(states), "{name} n = {n}");
    }
}

#[test]
fn study_rows_carry_sizes_and_expected_sizes() {
    let config = StudyConfig {
        repeat: 3,
        ..StudyConfig::default()
    };
    let rows = run_study(
        &[
            Subject::Family(Family::Sapientino),
            Subject::Family(Family::GfResp),
        ],
        &[1, 2, 3],
        &config,
    );
    assert_eq!(rows.len(), 6);
    for r in &rows {
        assert_eq!(r.status, Status::Ok);
        assert_eq!(r.repeats, 3);
        let m = r.measurement.as_ref().unwrap();
        assert_eq!(
            Some(m.states as u64),
            r.expected_states,
            "{} {}",
            r.subject,
            r.n
        );
        // Minimization never adds states; there is one accepting state per family member here
        // except gf_resp, whose accepting states are those with no pending response.
        assert!(m.raw_states >= m.states);
        assert!(m.accepting >= 1 && m.accepting < m.states);
        // The total is measured around construction and minimization (medians of three runs
        // each, so compare with slack for the medians coming from different runs).
        assert!(m.construct_seconds >= 0.0 && m.minimize_seconds >= 0.0);
        assert!(m.construct_seconds + m.minimize_seconds <= 3.0 * m.total_seconds + 1e-3);
    }
}

#[test]
fn edges_and_diagram_nodes_are_counted_on_the_diagram() {
    let config = StudyConfig {
        repeat: 1,
        ..StudyConfig::default()
    };
    let subject = Subject::Family(Family::ConjF);
    let m = measure(&subject, 3, &config)[0]
        .measurement
        .clone()
        .unwrap();
    // F p1 & F p2 & F p3: 8 states; from the state with k eventualities still open there is
    // one edge per subset of them that the letter fulfils (2^k): 27 edges in all. A diagram
    // node testing p_j maps the rest of the letter to the set of fluents seen; it is fixed by
    // which of the other two fluents are seen already, so the shared diagram has 3 · 2^2 = 12
    // nodes.
    assert_eq!((m.states, m.edges, m.diagram_nodes), (8, Some(27), 12));
}

#[test]
fn a_tiny_timeout_records_timeout_and_stops_the_family() {
    let config = StudyConfig {
        repeat: 1,
        timeout: Some(std::time::Duration::from_millis(1)),
        ..StudyConfig::default()
    };
    // nth_last 14 has 32,768 states: far more than a millisecond of work even in release.
    let rows = measure(&Subject::Family(Family::NthLast), 14, &config);
    assert_eq!(rows.len(), 1);
    assert_eq!(rows[0].status, Status::Timeout);
    assert!(rows[0].measurement.is_none());
    // In a study, the members after the timeout are not tried; the next family still is.
    let rows = run_study(
        &[
            Subject::Family(Family::NthLast),
            Subject::Family(Family::Xn),
        ],
        &[14, 15, 16],
        &config,
    );
    let seen: Vec<(&str, usize)> = rows.iter().map(|r| (r.subject.as_str(), r.n)).collect();
    assert_eq!(seen[0], ("nth_last", 14));
    assert!(!seen.contains(&("nth_last", 15)));
    assert!(seen.iter().any(|&(s, _)| s == "xn"));
}

#[test]
fn a_state_limit_is_an_error_row() {
    let config = StudyConfig {
        repeat: 1,
        timeout: None,
        translate: TranslateConfig {
            max_states: 10,
            ..TranslateConfig::default()
        },
        ..StudyConfig::default()
    };
    let rows = measure(&Subject::Family(Family::ConjF), 6, &config);
    assert!(matches!(&rows[0].status, Status::Error(m) if m.contains("10 states")));
}
