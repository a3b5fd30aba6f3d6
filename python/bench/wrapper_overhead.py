"""The restraining wrapper's cost per environment step, and a temprl-style comparison, on
Taxi-v3, printed as a table.

    python bench/wrapper_overhead.py [--steps 200000] [--repeat 5] [--clock wall|cpu]

Rows (env steps per second and µs per step, medians of `--repeat` alternating runs of the same
pre-drawn actions):
- a null environment (its step returns constants) bare and wrapped with a constant label: the
  wrapper's own cost, free of the environment's;
- the bare Taxi (`gymnasium.make(TAXI_ID)`);
- bolt's wrapper with a labelling function that returns a constant letter (the wrapper's own
  cost) and with the Taxi labelling function of examples/taxi_restrained.py (what a user runs);
- a temprl-style wrapper: the same formulas translated by flloat into pythomata automata,
  stepped in Python on the same labels (reward on entering acceptance, termination when an
  automaton can no longer accept), when flloat is installed.
The overhead is (wrapped − bare) µs per step, against the null environment for its rows and
against the bare Taxi for the others.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

import gymnasium
import numpy as np

import bolt
from bolt.gym import RestrainingBoltWrapper

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "examples"))
from taxi_restrained import SPEC, TAXI_ID, label  # noqa: E402

FORMULAS = {"deliver": ("F(in_taxi & F delivered)", 10.0), "avoid": ("G !forbidden", 0.0)}


class NullEnv(gymnasium.Env):
    """An environment whose step costs next to nothing, so that a wrapper's own cost shows."""

    observation_space = gymnasium.spaces.Discrete(500)
    action_space = gymnasium.spaces.Discrete(6)

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        return 0, {}

    def step(self, action):
        return 0, -1.0, False, False, {}


class PythomataWrapper(gymnasium.Wrapper):
    """A temprl-style restraining wrapper: flloat automata stepped in Python."""

    def __init__(self, env, labeling_fn):
        from flloat.parser.ltlf import LTLfParser

        super().__init__(env)
        parser = LTLfParser()
        self.labeling_fn = labeling_fn
        self.goals = []
        for text, reward in FORMULAS.values():
            dfa = parser(text).to_automaton()
            self.goals.append((dfa, reward, self._dead_states(dfa)))
        self.states = [dfa.initial_state for dfa, _, _ in self.goals]

    @staticmethod
    def _dead_states(dfa):
        """States from which no accepting state is reachable."""
        succ = {s: set() for s in dfa.states}
        for s, out in dfa._transition_function.items():
            succ[s].update(out)
        alive = set(dfa.accepting_states)
        changed = True
        while changed:
            changed = False
            for s in dfa.states:
                if s not in alive and succ[s] & alive:
                    alive.add(s)
                    changed = True
        return set(dfa.states) - alive

    def reset(self, **kwargs):
        obs, info = self.env.reset(**kwargs)
        self.states = [dfa.initial_state for dfa, _, _ in self.goals]
        return (obs, tuple(self.states)), info

    def step(self, action):
        obs, reward, terminated, truncated, info = self.env.step(action)
        symbol = self.labeling_fn(obs, info)
        for i, (dfa, r, dead) in enumerate(self.goals):
            q = self.states[i]
            q2 = dfa.get_successor(q, symbol)
            if q2 in dfa.accepting_states and q not in dfa.accepting_states:
                reward += r
            terminated = terminated or q2 in dead
            self.states[i] = q2
        return (obs, tuple(self.states)), reward, terminated, truncated, info


def run(env, actions, clock) -> float:
    env.reset(seed=0)
    start = clock()
    for a in actions:
        _, _, terminated, truncated, _ = env.step(a)
        if terminated or truncated:
            env.reset()
    return clock() - start


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=200_000)
    parser.add_argument("--repeat", type=int, default=5)
    parser.add_argument(
        "--clock", choices=("wall", "cpu"), default="wall",
        help="wall: elapsed time; cpu: this process's CPU time (steadier on a loaded machine)")
    args = parser.parse_args()
    clock = time.perf_counter if args.clock == "wall" else time.process_time
    actions = [int(a) for a in np.random.default_rng(0).integers(0, 6, size=args.steps)]
    constant = frozenset({"in_taxi"})
    spec = bolt.Spec(SPEC)
    envs = {
        "bare null env": NullEnv(),
        "bolt wrapper on null env": RestrainingBoltWrapper(NullEnv(), spec, lambda obs, info: constant),
        "bare Taxi-v3": gymnasium.make(TAXI_ID),
        "bolt wrapper, constant label": RestrainingBoltWrapper(
            gymnasium.make(TAXI_ID), spec, lambda obs, info: constant),
        "bolt wrapper, Taxi label": RestrainingBoltWrapper(gymnasium.make(TAXI_ID), spec, label),
    }
    try:
        envs["pythomata wrapper, Taxi label"] = PythomataWrapper(gymnasium.make(TAXI_ID), label)
        pythomata_steps = min(args.steps, 20_000)
    except ImportError:
        pythomata_steps = 0
    times = {name: [] for name in envs}
    for _ in range(args.repeat):
        for name, env in envs.items():
            k = pythomata_steps if name.startswith("pythomata") else args.steps
            times[name].append(run(env, actions[:k], clock) / k)
    print(f"{'environment':32} {'steps/s':>10} {'µs/step':>8} {'overhead µs':>11}")
    for name, ts in times.items():
        bare = statistics.median(times["bare null env" if "null" in name else "bare Taxi-v3"])
        t = statistics.median(ts)
        print(f"{name:32} {1 / t:10.0f} {t * 1e6:8.2f} {(t - bare) * 1e6:11.2f}")
    if pythomata_steps:
        ratio = statistics.median(times["pythomata wrapper, Taxi label"]) / statistics.median(
            times["bolt wrapper, Taxi label"])
        print(f"bolt's wrapper runs the restrained Taxi {ratio:.1f}x faster than the pythomata one")


if __name__ == "__main__":
    main()
