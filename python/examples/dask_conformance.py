"""A partitioned event log checked on a Dask cluster: `bolt.check` mapped over the partitions,
the verdict counts reduced (a LocalCluster of separate worker processes stands in for many
machines; point `Client` at a real scheduler to use one).

    python examples/dask_conformance.py [--traces 200000] [--partitions 16] [--workers 2]

Needs `pip install "dask[distributed]"`. The monitor travels to the workers pickled, through
the JSON form of its DFAs; each worker checks its partitions in Rust.
"""

from __future__ import annotations

import argparse
import collections
import time

import numpy as np
from dask.distributed import Client, LocalCluster

import bolt

SPEC = """\
fluent register, pay, ship, cancel, refund;
formula pay_after_register reward 1: G(pay -> O register);
formula ship_after_pay     reward 1: G(ship -> Y O pay);
formula no_ship_if_cancel  reward 1: G(cancel -> G !ship);
formula refund_needs_pay   reward 1: G(refund -> O pay);
"""


def make_partition(seed: int, traces: int) -> list[np.ndarray]:
    """One partition of the log, generated where it is checked (as a worker would read it)."""
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(traces):
        events = rng.choice(5, size=rng.integers(2, 15), p=[0.3, 0.3, 0.25, 0.1, 0.05])
        trace = np.zeros((len(events), 5), dtype=bool)
        trace[np.arange(len(events)), events] = True
        out.append(trace)
    return out


def check_partition(monitor: bolt.Monitor, seed: int, traces: int) -> collections.Counter:
    results = bolt.check(monitor, make_partition(seed, traces))
    return collections.Counter((name, v) for r in results for name, v in r.items())


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--traces", type=int, default=200_000)
    parser.add_argument("--partitions", type=int, default=16)
    parser.add_argument("--workers", type=int, default=2)
    args = parser.parse_args()
    monitor = bolt.Monitor(bolt.Spec(SPEC))
    per = args.traces // args.partitions
    with LocalCluster(n_workers=args.workers, threads_per_worker=1, dashboard_address=None) as cluster, Client(cluster) as client:
        start = time.perf_counter()
        futures = client.map(check_partition, [monitor] * args.partitions,
                             range(args.partitions), [per] * args.partitions)
        total = client.submit(sum, futures, collections.Counter()).result()
        seconds = time.perf_counter() - start
    print(f"{per * args.partitions} traces in {args.partitions} partitions on {args.workers} "
          f"workers: {seconds:.2f} s")
    for name in monitor.names:
        row = {v: total[(name, v)] for v in bolt.VERDICTS if total[(name, v)]}
        print(f"  {name:20} {row}")
    # The reduction equals one local run over the same partitions.
    local = sum((check_partition(monitor, s, per) for s in range(args.partitions)), collections.Counter())
    assert local == total
    print("equal to the counts of one local run")


if __name__ == "__main__":
    main()
