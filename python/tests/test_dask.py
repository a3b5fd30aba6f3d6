"""bolt.check mapped over the partitions of an event log on two local Dask workers (separate
processes, so the monitor really travels pickled) gives the verdict counts of one local run."""

from __future__ import annotations

import collections
import sys

import numpy as np
import pytest

import bolt

distributed = pytest.importorskip("dask.distributed")
cloudpickle = pytest.importorskip("cloudpickle")

SPEC = """\
fluent register, pay, ship, cancel;
formula pay_after_register reward 1: G(pay -> O register);
formula ship_after_pay reward 1: G(ship -> Y O pay) ;
formula no_ship_after_cancel reward 1: G(cancel -> G !ship);
"""


def event_log(n, seed):
    rng = np.random.default_rng(seed)
    traces = []
    for _ in range(n):
        events = rng.integers(0, 4, size=rng.integers(1, 12))
        trace = np.zeros((len(events), 4), dtype=bool)
        trace[np.arange(len(events)), events] = True
        traces.append(trace)
    return traces


def counts(results):
    return collections.Counter((name, v) for r in results for name, v in r.items())


def check_partition(monitor, traces):
    return counts(bolt.check(monitor, traces))


def test_distributed_check_matches_local():
    log = event_log(400, seed=3)
    monitor = bolt.Monitor(bolt.Spec(SPEC))
    local = counts(bolt.check(monitor, log))
    cloudpickle.register_pickle_by_value(sys.modules[__name__])
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
    ) as cluster, distributed.Client(cluster) as client:
        partitions = [log[i::4] for i in range(4)]
        futures = client.map(check_partition, [monitor] * 4, partitions, pure=False)
        total = client.submit(sum, futures, collections.Counter(), pure=False).result()
        assert len(client.scheduler_info()["workers"]) == 2
    assert total == local
    assert sum(local.values()) == 3 * len(log)
