"""The one process pool (``rrl.sweep.pool``) that sweeps and the study share."""

from __future__ import annotations

import math
import os
import time

from rrl.sweep import pool


def test_results_come_from_worker_processes_as_each_finishes() -> None:
    got = list(pool.process_map(math.sqrt, [4.0, 9.0, 16.0], 2))
    assert sorted(got) == [2.0, 3.0, 4.0]
    pids = set(pool.process_map(_pid, [0, 1, 2, 3], 2))
    assert os.getpid() not in pids


def test_one_worker_runs_in_this_process_in_order() -> None:
    seen: list[int] = []
    # A closure cannot be pickled: it only works because nothing is sent to a worker.
    out = list(pool.process_map(lambda x: seen.append(x) or x * 2, [3, 1, 2], 1))
    assert out == [6, 2, 4] and seen == [3, 1, 2]


def test_closing_the_results_stops_the_workers_at_once() -> None:
    results = pool.process_map(time.sleep, [0.0, 30.0, 30.0], 2)
    assert next(results) is None  # the short one
    t0 = time.perf_counter()
    results.close()  # as on Ctrl-C: the 30 s sleeps are killed, not waited for
    assert time.perf_counter() - t0 < 10


def _pid(_: int) -> int:
    time.sleep(0.05)
    return os.getpid()
