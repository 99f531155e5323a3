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


def test_ctrl_c_during_the_wait_for_results_is_held_back_and_raised_after_it() -> None:
    # `wait` holds every future's lock; a KeyboardInterrupt raised inside it left some
    # held, and the pool's own thread then blocked on them when the sweep stopped (the
    # `rrl sweep` process never exited after Ctrl-C, about one run in three).
    import signal

    import pytest

    before = signal.getsignal(signal.SIGINT)
    with pool._sigint_between_waits() as came:
        os.kill(os.getpid(), signal.SIGINT)
        time.sleep(0.05)  # the handler runs here, in the main thread: nothing raised
    assert came == [before]
    assert signal.getsignal(signal.SIGINT) is before
    with pytest.raises(KeyboardInterrupt):
        pool._deliver_sigint(came[0])
    pool._deliver_sigint(signal.SIG_IGN)  # an ignored Ctrl-C stays ignored


def test_ctrl_c_while_a_pool_runs_stops_it_and_its_threads_end() -> None:
    import signal
    import threading

    import pytest

    timer = threading.Timer(0.5, os.kill, (os.getpid(), signal.SIGINT))
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        list(pool.process_map(time.sleep, [0.3] * 40, workers=2))
    timer.join()
    deadline = time.monotonic() + 20
    while time.monotonic() < deadline and any(
        t.name.startswith("Thread-") or t.name == "QueueFeederThread"
        for t in threading.enumerate()
        if t is not threading.main_thread() and t.is_alive() and not t.daemon
    ):
        time.sleep(0.05)
    left = [t.name for t in threading.enumerate() if t.is_alive() and not t.daemon]
    assert left == ["MainThread"], left
