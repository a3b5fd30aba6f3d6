"""bolt.Bolt: rewards on entry, potentials, shaping, episode ends, encoding."""

from __future__ import annotations

import numpy as np
import pytest

import bolt

SPEC = """\
fluent a, b, c;
formula ab reward 10: F(a & F b);
formula safe reward 1: G !c;
"""


def make(**options):
    return bolt.Bolt(bolt.Spec(SPEC), **options)


def test_rewards_are_paid_on_entering_acceptance():
    b = make(shaping=False)
    assert b.names == ["ab", "safe"] and b.rewards == [10.0, 1.0]
    b.reset()
    # `safe` accepts from the first letter on (the empty trace is rejected), `ab` from `b`.
    steps = [b.step(x) for x in [set(), {"a"}, {"b"}, set()]]
    assert [s[0] for s in steps] == [1.0, 0.0, 10.0, 0.0]
    assert not any(s[1] or s[2] for s in steps)
    assert b.accepting and not b.violated
    # The environment's reward is added, and its ending passed on.
    b.reset()
    assert b.step(set(), 2.5, True, False)[:3] == (3.5, True, False)


def test_violation_ends_the_episode_unless_switched_off():
    b = make(shaping=False)
    b.reset()
    reward, terminated, truncated, states = b.step({"c"})
    assert terminated and not truncated and b.violated and b.done
    keep = make(shaping=False, terminate_on_violation=False)
    keep.reset()
    assert not keep.step({"c"})[1] and keep.violated


def test_acceptance_and_step_caps_end_episodes_when_asked():
    b = make(shaping=False, terminate_on_acceptance=True)
    b.reset()
    assert b.step({"a", "b"})[1]
    capped = make(max_episode_steps=2)
    capped.reset()
    assert [capped.step(set())[2] for _ in range(2)] == [False, True]


def test_potentials_and_shaping():
    gamma = 0.9
    b = make(gamma=gamma, terminate_on_violation=False)
    initial = b.reset()
    # Φ is 0 at the initial states and the sum of the rewards where every rule accepts.
    assert b.potential == 0.0 == b.potential_of(list(initial))
    b.step({"a", "b"})
    assert b.accepting and b.potential == pytest.approx(11.0)
    # Every shaping term is γΦ(q′) − Φ(q) of the states before and after the step.
    b.reset()
    for letter in [{"a"}, set(), {"c"}, {"b"}]:
        before = b.potential
        b.step(letter)
        assert b.last_shaping == pytest.approx(gamma * b.potential - before)
    with pytest.raises(ValueError, match="one state per rule"):
        b.potential_of([0])


def test_states_follow_the_dfas():
    b = make()
    dfas = bolt.translate(bolt.Spec(SPEC))
    trace = [{"a"}, set(), {"b", "c"}]
    b.reset()
    expected = [d.initial for d in dfas.values()]
    for letter in trace:
        *_, states = b.step(letter)
        expected = [d.step(q, letter) for d, q in zip(dfas.values(), expected)]
        assert list(states) == expected
    assert b.num_states == [d.num_states for d in dfas.values()]


def test_encoding_is_mixed_radix():
    b = make()
    sizes = b.num_states
    assert b.num_agent_states(5) == 5 * sizes[0] * sizes[1]
    b.reset()
    *_, (q1, q2) = b.step({"a"})
    assert b.encode(3, 5) == 3 + 5 * (q1 + sizes[0] * q2)
    with pytest.raises(ValueError):
        b.encode(5, 5)


def test_rules_from_dfas_and_unknown_fluents():
    dfa = bolt.translate("F a")
    b = bolt.Bolt([("a", dfa, 2.0)], fluents=["a", "z"])
    b.reset()
    assert b.step({"a"})[0] > 0
    with pytest.raises(bolt.BoltError, match="does not sense"):
        bolt.Bolt([("a", dfa, 2.0)], fluents=["z"])
    with pytest.raises(ValueError, match="reward mode"):
        make(reward_mode="sometimes")
    for mode in ("on-entry", "while-accepting", "at-end"):
        assert make(reward_mode=mode).options["reward_mode"] == mode


def test_while_accepting_and_at_end_modes():
    trace = [set(), {"a"}, {"b"}]
    b = make(shaping=False, reward_mode="while-accepting")
    b.reset()
    assert [b.step(x)[0] for x in trace] == [1.0, 1.0, 11.0]
    b = make(shaping=False, reward_mode="at-end", max_episode_steps=3)
    b.reset()
    assert [b.step(x)[0] for x in trace] == [0.0, 0.0, 11.0]


def test_state_vectors_are_fresh_int64_arrays():
    b = make()
    first = b.reset()
    assert first.dtype == np.int64 and list(first) == [0, 0]
    *_, second = b.step(set())
    assert second is not first and not np.shares_memory(first, second)
