"""Monitor throughput from Python: `Monitor.step_many` on 16 fluents / 8 formulas, against a
Python loop of `Monitor.step`, printed as a table.

    python bench/monitor_throughput.py [--steps 2000000] [--repeat 5]

The spec is the library benchmark's (docs/monitor.md): 8 formulas G(p_i -> F q_i) over 16
fluents, letters uniformly random (each fluent true with probability 1/2). Rates are steps per
second, medians over `--repeat` runs.
"""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np

import bolt

SPEC = "fluent " + ", ".join(f"p{i}, q{i}" for i in range(8)) + ";\n" + "".join(
    f"formula r{i} reward 1: G(p{i} -> F q{i});\n" for i in range(8)
)


def rate(fn, steps: int, repeat: int) -> float:
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    return steps / statistics.median(times)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=2_000_000)
    parser.add_argument("--repeat", type=int, default=5)
    args = parser.parse_args()
    monitor = bolt.Monitor(bolt.Spec(SPEC))
    letters = np.random.default_rng(1).random((args.steps, 16)) < 0.5
    codes = np.zeros((args.steps, 8), dtype=np.uint8)

    def many():
        monitor.reset()
        monitor.step_many(letters)

    def many_out():
        monitor.reset()
        monitor.step_many(letters, out=codes)

    loop_steps = min(args.steps, 100_000)
    names = monitor.fluents
    sets = [frozenset(n for n, v in zip(names, row) if v) for row in letters[:loop_steps]]

    def loop():
        monitor.reset()
        step = monitor.step
        for letter in sets:
            step(letter)

    rows = [
        ("step_many(letters)", rate(many, args.steps, args.repeat)),
        ("step_many(letters, out=codes)", rate(many_out, args.steps, args.repeat)),
        ("for letter in sets: step(letter)", rate(loop, loop_steps, args.repeat)),
    ]
    print(f"{'16 fluents, 8 formulas':34} {'steps/s':>12}")
    for name, r in rows:
        print(f"{name:34} {r:12.3e}")


if __name__ == "__main__":
    main()
