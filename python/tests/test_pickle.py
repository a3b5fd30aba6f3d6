"""Pickling through the JSON form: every object behaves the same after a round trip."""

from __future__ import annotations

import pickle

import numpy as np
import bolt


def test_dfa_json_and_pickle_round_trips():
    for text in ["G(request -> F grant)", bolt.family("gf_resp", 3), "Y a S b", "<(a ; b)*> c"]:
        dfa = bolt.translate(text)
        for copy in (bolt.Dfa.from_json(dfa.to_json()), pickle.loads(pickle.dumps(dfa))):
            assert copy.num_states == dfa.num_states
            assert copy.accepting == dfa.accepting
            assert copy.fluents == dfa.fluents
            assert copy.equivalent(dfa) is None


def test_formula_and_spec_pickle():
    f = bolt.parse("G(a -> X b)")
    assert pickle.loads(pickle.dumps(f)) == f
    spec = bolt.Spec("param n = 2;\nfluent p[1..n];\nformula x reward 1: &&[i in 1..n] F p[i];", params={"n": 3})
    copy = pickle.loads(pickle.dumps(spec))
    assert (copy.fluents, copy.params) == (spec.fluents, spec.params)


def test_monitor_pickles_its_formulas_and_restarts_at_the_empty_prefix():
    m = bolt.Monitor("G(a -> F b)", ignore_unknown=True)
    letters = np.random.default_rng(1).random((500, 2)) < 0.3
    m.step({"a"})
    copy = pickle.loads(pickle.dumps(m))
    assert copy.steps == 0 and copy.ignore_unknown
    m.reset()
    assert copy.step_many(letters) == m.step_many(letters)
    assert copy.states == m.states


def test_bolt_pickles_its_rules_and_options():
    b = bolt.Bolt("F(a & F b)", shaping=False, gamma=0.9, max_episode_steps=7)
    copy = pickle.loads(pickle.dumps(b))
    assert copy.options == b.options
    assert copy.names == b.names and copy.rewards == b.rewards
    trace = [set(), {"a"}, {"b"}]
    b.reset()
    copy.reset()
    for x in trace:
        (r1, t1, u1, q1), (r2, t2, u2, q2) = b.step(x), copy.step(x)
        assert (r1, t1, u1, list(q1)) == (r2, t2, u2, list(q2))
