"""Conformance checking of a synthetic order-to-cash event log against a Declare-style spec.

    python examples/declare_conformance.py [--traces 20000] [--seed 0]

Each Declare constraint is an LTLf formula in a spec document; the log (one activity per event)
is generated with deliberate deviations; `bolt.check` returns the verdict of every constraint on
every trace, and a `Monitor` with explanations says why one trace violates a constraint. Only
numpy is needed.
"""

from __future__ import annotations

import argparse
import collections
import json
import tempfile
import time
from pathlib import Path

import numpy as np

import bolt

ACTIVITIES = ["create", "approve", "ship", "invoice", "pay", "cancel"]

# Declare templates as LTLf (one activity per event, so letters have one true fluent).
SPEC = f"""\
fluent {", ".join(ACTIVITIES)};
formula init_create          reward 1: create;                       // init(create)
formula response_invoice_pay reward 1: G(invoice -> F pay);          // response(invoice, pay)
formula precedence_approve   reward 1: !ship W approve;              // precedence(approve, ship)
formula chain_create_approve reward 1: G(create -> X[!] (approve | cancel)); // chain response
formula not_coexist          reward 1: !(F ship & F cancel);         // not-coexistence(ship, cancel)
formula absence2_pay         reward 1: !F(pay & X[!] F pay);         // absence2(pay)
"""


def synthetic_log(n: int, seed: int) -> list[list[str]]:
    """Traces of the happy path create, approve, ship, invoice, pay, with deviations: a
    cancellation instead of approval (sometimes followed by a shipment anyway), a skipped
    approval, a missing or a double payment."""
    rng = np.random.default_rng(seed)
    log = []
    for _ in range(n):
        u = rng.random(6)
        trace = ["create"]
        if u[0] < 0.08:
            trace.append("cancel")
            if u[1] < 0.25:
                trace.append("ship")
            log.append(trace)
            continue
        if u[2] > 0.05:
            trace.append("approve")
        trace += ["ship", "invoice"]
        if u[3] > 0.04:
            trace.append("pay")
            if u[4] < 0.02:
                trace.append("pay")
        log.append(trace)
    return log


def as_array(trace: list[str]) -> np.ndarray:
    letters = np.zeros((len(trace), len(ACTIVITIES)), dtype=bool)
    for i, event in enumerate(trace):
        letters[i, ACTIVITIES.index(event)] = True
    return letters


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--traces", type=int, default=20000)
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()

    spec = bolt.Spec(SPEC, name="order-to-cash.bolt")
    monitor = bolt.Monitor(spec)
    log = synthetic_log(args.traces, args.seed)
    arrays = [as_array(t) for t in log]

    start = time.perf_counter()
    results = bolt.check(monitor, arrays)
    seconds = time.perf_counter() - start
    events = sum(len(t) for t in log)
    print(f"{len(log)} traces, {events} events checked in {seconds:.3f} s "
          f"({events / seconds:,.0f} events/s, {len(monitor)} constraints)")

    satisfied = {"permanently_satisfied", "currently_satisfied"}
    print(f"\n{'constraint':24} {'violated':>9} {'share':>7}")
    for name in monitor.names:
        bad = sum(r[name] not in satisfied for r in results)
        print(f"{name:24} {bad:9d} {bad / len(log):7.2%}")
    fitting = sum(all(v in satisfied for v in r.values()) for r in results)
    print(f"\nconforming traces: {fitting} of {len(log)} ({fitting / len(log):.1%})")
    variants = collections.Counter(
        tuple(log[i]) for i, r in enumerate(results) if r["not_coexist"] not in satisfied
    )
    for variant, count in variants.most_common(2):
        print(f"not_coexist violated by {count} traces like {' -> '.join(variant)}")

    # Why one trace violates its constraints: the state path and the deciding event.
    explaining = bolt.Monitor(spec, explain=True)
    bad = next(i for i, r in enumerate(results) if r["precedence_approve"] not in satisfied)
    explaining.run(arrays[bad])
    print(f"\ntrace {bad}: {' -> '.join(log[bad])}")
    print("  precedence_approve:", explaining.explain("precedence_approve"))

    # The same log as a JSON Lines file, read by the engine's trace reader.
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "log.jsonl"
        with path.open("w") as out:
            for trace in log:
                for event in trace:
                    out.write(json.dumps([event]) + "\n")
                out.write('{"trace_end": true}\n')
        from_file = bolt.check(spec, path)
    assert from_file == results
    print(f"\nthe JSON Lines file ({len(from_file)} traces) gives the same verdicts")


if __name__ == "__main__":
    main()
