"""bolt.parse and bolt.translate: verdicts on the hand-worked corpus, known minimal sizes,
strategies against each other, and the Dfa queries."""

from __future__ import annotations

import itertools

import pytest

import bolt


def test_every_corpus_row_gets_its_hand_worked_verdict(corpus):
    for line, formula, trace, mode, expected in corpus:
        atoms = bolt.parse(formula).atoms
        names = sorted(set(atoms) | set().union(*trace)) if trace else atoms
        for strategy in ("compositional", "direct"):
            dfa = bolt.translate(formula, empty_trace=mode, strategy=strategy, fluents=names)
            assert dfa.accepts(trace) == expected, (line, formula, strategy)


# Sizes worked out by hand (complete minimal DFA, sinks counted, empty trace rejected): the
# same figures as the crate's unit tests of `translate`.
KNOWN = [
    ("X[!] p", "exclude", 4),
    ("X[!] X[!] p", "exclude", 5),
    ("G p", "exclude", 3),
    ("G p", "include", 2),
    ("p U q", "exclude", 3),
    ("last", "exclude", 3),
    ("Y p", "exclude", 4),
    ("F a & F b", "exclude", 4),
    ("G(request -> F grant)", "exclude", 3),
]


@pytest.mark.parametrize("formula,mode,states", KNOWN)
def test_known_minimal_sizes(formula, mode, states):
    assert bolt.translate(formula, empty_trace=mode).num_states == states


# Closed forms of the scaling families' minimal sizes (see docs/scaling.md).
FAMILIES = {
    "conj_f": lambda n: 2**n,
    "gf_resp": lambda n: 2**n + 1,
    "nested_until": lambda n: 3 if n == 1 else n + 1,
    "xn": lambda n: n + 3,
    "nth_last": lambda n: 2 ** (n + 1),
    "breakout_r2": lambda n: 2 if n == 1 else 3,
    "breakout_r3": lambda n: 2 if n == 1 else 3,
    "breakout_ev_r2": lambda n: 4 if n == 1 else 3 * n + 2,
    "sapientino": lambda n: n + 2,
}


@pytest.mark.parametrize("name", sorted(FAMILIES))
def test_family_members_have_their_closed_form_sizes(name):
    for n in range(1, 6):
        text = bolt.family(name, n)
        assert bolt.translate(text).num_states == FAMILIES[name](n), (name, n)
        # The LTLf2DFA dialect's text (plain X is strong) means the same formula.
        other = bolt.translate(bolt.family(name, n, dialect="ltlf2dfa"), dialect="ltlf2dfa")
        assert other.num_states == FAMILIES[name](n)


def test_strategies_give_equivalent_minimal_dfas():
    for name, n in itertools.product(sorted(FAMILIES), (2, 3)):
        text = bolt.family(name, n)
        a = bolt.translate(text, strategy="direct")
        b = bolt.translate(text, strategy="compositional", minimization="hopcroft")
        assert a.num_states == b.num_states
        assert a.equivalent(b) is None


def test_parse_prints_explicit_next_and_reads_dialects():
    assert str(bolt.parse("X a")) == "WX a"
    assert str(bolt.parse("X a", dialect="ltlf2dfa")) == "X[!] a"
    f = bolt.parse("G(a -> F b)")
    assert f.atoms == ["a", "b"]
    assert f.size == 5
    assert bolt.parse(str(f)) == f
    assert bolt.parse("X[!] a").to_string("ltlf2dfa") == "X a"


def test_dfa_queries():
    dfa = bolt.translate("G(request -> F grant)")
    assert dfa.fluents == ["request", "grant"]
    assert dfa.num_states == 3
    # Step by names, by dict and by booleans in fluent order: the same successor.
    q = dfa.step(dfa.initial, {"request"})
    assert q == dfa.step(dfa.initial, {"request": True, "grant": False})
    assert q == dfa.step(dfa.initial, [True, False])
    assert not dfa.is_accepting(q)
    assert dfa.is_accepting(dfa.step(q, ["grant"]))
    assert dfa.run([{"request"}, {"grant"}]) in dfa.accepting
    assert dfa.accepts([{"request"}, {"grant"}])
    assert not dfa.accepts([{"request"}])
    assert not dfa.accepts([])  # the empty trace is rejected (exclude mode)
    assert not dfa.is_empty()


def test_witness_is_a_shortest_accepted_trace():
    dfa = bolt.translate("F(a & X[!] (b & X[!] a))")
    w = dfa.witness()
    assert w is not None and len(w) == 3
    assert dfa.accepts(w)
    # No shorter trace over {a, b} is accepted.
    letters = [set(), {"a"}, {"b"}, {"a", "b"}]
    for k in range(3):
        for word in itertools.product(letters, repeat=k):
            assert not dfa.accepts(list(word))
    assert bolt.translate("F a & G !a").witness() is None
    assert bolt.translate("F a & G !a").is_empty()


def test_equivalent_returns_a_distinguishing_trace():
    names = ["a", "b"]
    a = bolt.translate("F a", fluents=names)
    b = bolt.translate("F a | (b & X[!] F a)", fluents=names)
    assert a.equivalent(b) is None
    c = bolt.translate("F (a & b)", fluents=names)
    w = a.equivalent(c)
    assert w is not None and a.accepts(w) != c.accepts(w)
    # Other alphabets are refused with a hint.
    with pytest.raises(bolt.AutomatonError, match="fluents="):
        bolt.translate("F a").equivalent(bolt.translate("F b"))


def test_spec_translates_every_formula_over_its_fluents():
    spec = bolt.Spec(
        "param n = 2;\nfluent p[1..n], q;\nformula all reward 5: &&[i in 1..n] F p[i];\n"
        "formula safe reward 1: G !q;\n"
    )
    assert spec.fluents == ["p_1", "p_2", "q"]
    assert [(n, r) for n, r, _ in spec.formulas] == [("all", 5.0), ("safe", 1.0)]
    dfas = bolt.translate(spec)
    assert list(dfas) == ["all", "safe"]
    assert all(d.fluents == spec.fluents for d in dfas.values())
    assert dfas["all"].num_states == 4
    bigger = bolt.Spec(spec.text, params={"n": 3})
    assert bolt.translate(bigger)["all"].num_states == 8


def test_files_are_read_like_the_command_reads_them(tmp_path):
    (tmp_path / "f.ltl").write_text("F a\n")
    (tmp_path / "s.bolt").write_text("fluent a;\nformula x reward 1: F a;\n")
    assert bolt.translate(tmp_path / "f.ltl").num_states == 2
    assert list(bolt.translate(tmp_path / "s.bolt")) == ["x"]
    assert bolt.Spec.load(tmp_path / "s.bolt").name.endswith("s.bolt")


def test_stats_and_exports():
    dfa = bolt.translate("G(request -> F grant)")
    s = dfa.stats()
    assert (s["states"], s["accepting"], s["fluents"]) == (3, len(dfa.accepting), 2)
    assert s["edges"] >= 3 and s["seconds"] >= 0
    assert "States: 3" in dfa.to_hoa()
    assert dfa.to_dot().startswith("digraph")
    assert "MONA DFA" in dfa.to_mona()
