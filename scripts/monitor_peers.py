#!/usr/bin/env python3
"""Time one LTLf check of the same random trace by flloat, pythomata and bolt.

flloat (`formula.truth(trace)`, a trace being a list of dicts fluent -> bool) evaluates the
formula recursively over the trace; pythomata runs the DFA that flloat builds
(`formula.to_automaton().accepts(trace)`), whose symbols are the same dicts; bolt runs
`bolt check` on the trace written as JSON Lines, once for the trace itself and once for the trace
repeated to --bolt-steps steps, so that its start-up (translation) is visible apart from its
stepping rate. All three must agree on the verdict (bolt's "satisfied" at the end of the trace is
flloat's truth at position 0), or the script fails.

Usage (flloat and pythomata from PyPI in a venv):
    python3 -m venv ~/.peers-venv && ~/.peers-venv/bin/pip install flloat pythomata
    ~/.peers-venv/bin/python scripts/monitor_peers.py --bolt target/release/bolt --steps 2000

Deterministic given --seed. Prints one table row per tool: seconds, steps/s, and the ratio of
bolt's steps/s to it.
"""

import argparse
import json
import os
import random
import subprocess
import sys
import tempfile
import time


def random_trace(fluents, steps, seed):
    rng = random.Random(seed)
    return [{f: rng.random() < 0.5 for f in fluents} for _ in range(steps)]


def write_jsonl(path, trace, repeat_to):
    with open(path, "w") as out:
        written = 0
        while written < repeat_to:
            for letter in trace[: repeat_to - written]:
                out.write(json.dumps(sorted(f for f, v in letter.items() if v)) + "\n")
            written += min(len(trace), repeat_to - written)


def timed(fn):
    start = time.perf_counter()
    value = fn()
    return value, time.perf_counter() - start


def bolt_check(bolt, spec, path):
    def run():
        done = subprocess.run(
            [bolt, "check", spec, path, "--format", "json"],
            capture_output=True,
            text=True,
        )
        if done.returncode not in (0, 1):
            sys.exit(f"bolt check failed: {done.stderr}")
        return done.returncode == 0

    return timed(run)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--bolt", default="target/release/bolt")
    ap.add_argument("--pairs", type=int, default=2, help="conjuncts G(p_i -> F q_i)")
    ap.add_argument("--steps", type=int, default=2000, help="trace length for all three")
    ap.add_argument("--bolt-steps", type=int, default=1_000_000, help="long run of bolt alone")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--skip-flloat", action="store_true", help="only pythomata and bolt")
    args = ap.parse_args()

    from flloat.parser.ltlf import LTLfParser

    fluents = [f"{c}{i}" for i in range(1, args.pairs + 1) for c in "pq"]
    text = " & ".join(f"G({'p'}{i} -> F {'q'}{i})" for i in range(1, args.pairs + 1))
    formula = LTLfParser()(text)
    trace = random_trace(fluents, args.steps, args.seed)
    # Close every request at the end, so that the formula holds and no tool stops early.
    trace.append({f: f.startswith("q") for f in fluents})
    n = len(trace)

    rows = []
    if not args.skip_flloat:
        truth, secs = timed(lambda: formula.truth(trace, 0))
        rows.append(("flloat truth", truth, secs, n))
    dfa, build = timed(formula.to_automaton)
    accepted, secs = timed(lambda: dfa.accepts(trace))
    rows.append(("pythomata accepts", accepted, secs, n))

    with tempfile.TemporaryDirectory() as tmp:
        spec = os.path.join(tmp, "spec.bolt")
        with open(spec, "w") as out:
            out.write("fluent " + ", ".join(fluents) + ";\n")
            out.write(f"formula all reward 1: {text.replace('G(', 'G (')};\n")
        short = os.path.join(tmp, "short.jsonl")
        write_jsonl(short, trace, n)
        ok, secs = bolt_check(args.bolt, spec, short)
        rows.append(("bolt check (same trace)", ok, secs, n))
        long = os.path.join(tmp, "long.jsonl")
        write_jsonl(long, trace, args.bolt_steps)
        ok_long, secs_long = bolt_check(args.bolt, spec, long)

    verdicts = {r[1] for r in rows}
    if len(verdicts) != 1:
        sys.exit(f"the tools disagree: {[(r[0], r[1]) for r in rows]}")
    bolt_rate = args.bolt_steps / secs_long
    print(f"formula: {text}; trace: {n} steps (seed {args.seed}); verdict: {rows[0][1]}")
    print(f"pythomata DFA built by flloat in {build:.2f} s")
    print(f"{'tool':<28} {'steps':>9} {'seconds':>9} {'steps/s':>10} {'bolt/tool':>10}")
    for name, _, secs, steps in rows:
        rate = steps / secs
        print(f"{name:<28} {steps:>9} {secs:>9.3f} {rate:>10.3g} {bolt_rate / rate:>10.3g}")
    print(
        f"{'bolt check (long trace)':<28} {args.bolt_steps:>9} {secs_long:>9.3f} "
        f"{bolt_rate:>10.3g} {1:>10.3g}"
    )
    print(f"(long trace verdict {ok_long}; bolt/tool uses the long run's rate)")


if __name__ == "__main__":
    main()
