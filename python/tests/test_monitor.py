"""bolt.Monitor and bolt.check: verdicts on the corpus, step_many against a loop of step,
trace files and explanations."""

from __future__ import annotations

import json

import numpy as np
import pytest

import bolt

SATISFIED = {"permanently_satisfied", "currently_satisfied"}


def test_monitor_and_check_give_the_corpus_verdicts(corpus):
    for line, formula, trace, mode, expected in corpus:
        m = bolt.Monitor(formula, empty_trace=mode, ignore_unknown=True)
        for letter in trace:
            m.step(letter)
        assert (m.verdicts[0] in SATISFIED) == expected, (line, formula)
        [result] = bolt.check(formula, [trace], empty_trace=mode, ignore_unknown=True)
        assert (result["formula"] in SATISFIED) == expected, (line, formula)


# 16 fluents, 8 formulas: the shape of the throughput target (bench/monitor.py).
SPEC = "fluent " + ", ".join(f"p{i}, q{i}" for i in range(8)) + ";\n" + "".join(
    f"formula r{i} reward 1: G(p{i} -> F q{i});\n" for i in range(8)
)


def test_step_many_equals_a_loop_of_step():
    spec = bolt.Spec(SPEC)
    rng = np.random.default_rng(7)
    letters = rng.random((3000, 16)) < 0.2
    batched = bolt.Monitor(spec)
    codes = np.zeros((3000, 8), dtype=np.uint8)
    final = batched.step_many(letters, out=codes)
    looped = bolt.Monitor(spec)
    names = looped.fluents
    for i, row in enumerate(letters):
        verdicts = looped.step({n for n, v in zip(names, row) if v})
        assert [bolt.VERDICTS[c] for c in codes[i]] == verdicts, i
    assert final == looped.verdicts
    assert batched.states == looped.states
    assert batched.steps == looped.steps == 3000
    # A second call continues from where the first stopped; a strided view is read row by row.
    again = bolt.Monitor(spec)
    again.step_many(letters[:1000])
    again.step_many(np.asfortranarray(letters[1000:]))
    assert again.states == batched.states


def test_step_many_checks_its_arguments():
    m = bolt.Monitor(bolt.Spec(SPEC))
    with pytest.raises(bolt.TraceError, match="16 fluents"):
        m.step_many(np.zeros((4, 3), dtype=bool))
    with pytest.raises(ValueError, match="shape"):
        m.step_many(np.zeros((4, 16), dtype=bool), out=np.zeros((4, 2), dtype=np.uint8))
    with pytest.raises(TypeError):
        m.step_many(np.zeros((4, 16), dtype=np.int64))
    # A formula without fluents reads letters all the same.
    assert bolt.Monitor("tt").step_many(np.zeros((3, 0), dtype=bool)) == ["permanently_satisfied"]


def test_verdicts_become_permanent_at_their_step():
    m = bolt.Monitor("G(request -> F grant) & F done")
    assert m.verdicts == ["currently_violated"]
    m.step({"request"})
    m.step({"grant", "done"})
    assert m.verdicts == ["currently_satisfied"]
    assert m.permanent_at == [None]
    m = bolt.Monitor("G !crash")
    m.run([set(), {"crash"}, set()])
    assert (m.verdicts, m.permanent_at, m.steps) == (["permanently_violated"], [2], 3)


def test_check_reads_trace_files(tmp_path):
    path = tmp_path / "log.jsonl"
    lines = [["a"], ["b"], {"trace_end": True}, ["a"], {"trace_end": True}]
    path.write_text("\n".join(json.dumps(x) for x in lines) + "\n")
    results = bolt.check("F(a & X[!] b)", str(path))
    assert results == [{"formula": "permanently_satisfied"}, {"formula": "currently_violated"}]
    # The same traces given from Python, as arrays and as letters.
    arrays = [np.array([[True, False], [False, True]]), np.array([[True, False]])]
    assert bolt.check("F(a & X[!] b)", arrays) == results


def test_check_with_a_monitor_and_explanations():
    m = bolt.Monitor("G(request -> X[!] grant)", explain=True)
    [r] = bolt.check(m, [[{"request"}, set()]])
    assert r == {"formula": "permanently_violated"}
    m.run([{"request"}, set()])
    why = m.explain("formula")
    assert why is not None and "permanently violated after 2 letter(s)" in why
    with pytest.raises(ValueError, match="explain=True"):
        bolt.Monitor("F a").explain("formula")
