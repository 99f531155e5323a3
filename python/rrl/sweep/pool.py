"""Where runs run: the one process pool of rrl (and Ray), for sweeps and the study.

:func:`process_map` calls a function on each item in worker processes (sequentially in
this process when there is one worker or one item) and yields the results as each
finishes. Ctrl-C is left to the parent: the workers ignore SIGINT, and closing the
generator (or an exception in it, the ``KeyboardInterrupt`` included) stops the pool
at once: queued items are dropped and running workers killed, so that what finished
stays and a resumed caller does only the rest. :func:`ray_map` sends the same calls
to Ray (a cluster with ``address``, or a local Ray).
"""

from __future__ import annotations

import multiprocessing
import signal
import sys
import threading
from collections.abc import Callable, Generator, Iterator, Sequence
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from contextlib import contextmanager
from typing import TypeVar

from ..errors import MissingDependency

__all__ = ["process_map", "ray_map", "stop_pool"]

T = TypeVar("T")
R = TypeVar("R")


def _ignore_sigint() -> None:
    # Workers leave Ctrl-C to the parent, which stops them (no traceback from each).
    signal.signal(signal.SIGINT, signal.SIG_IGN)


def process_map(fn: Callable[[T], R], items: Sequence[T], workers: int) -> Generator[R, None, None]:
    """``fn(item)`` of each item, as each finishes (in any order); in this process when
    ``workers`` is 1 or there is at most one item. ``fn`` must be picklable."""
    if workers <= 1 or len(items) <= 1:
        for item in items:
            yield fn(item)
        return
    # fork on Linux: fast, and works from a notebook or `python -` (spawn re-imports
    # the caller's main module, which those do not have); spawn elsewhere.
    method = "fork" if sys.platform.startswith("linux") else "spawn"
    ctx = multiprocessing.get_context(method)
    pool = ProcessPoolExecutor(max_workers=workers, mp_context=ctx, initializer=_ignore_sigint)
    try:
        pending: set[Future[R]] = {pool.submit(fn, item) for item in items}
        while pending:
            with _sigint_between_waits() as interrupted:
                done, pending = wait(pending, timeout=0.25, return_when=FIRST_COMPLETED)
            if interrupted:
                _deliver_sigint(interrupted[0])
            for f in done:
                yield f.result()
    except BaseException:
        stop_pool(pool)
        raise
    pool.shutdown(wait=True)


@contextmanager
def _sigint_between_waits() -> Iterator[list[object]]:
    """Hold back Ctrl-C while ``wait`` runs: it takes every future's lock, and a
    KeyboardInterrupt raised while it holds some would leave them held, so that the
    pool's own thread blocks on them for ever (at the latest when the interpreter
    exits). The handler that was there is returned (in the list) if Ctrl-C came."""
    came: list[object] = []
    if threading.current_thread() is not threading.main_thread():
        yield came
        return
    previous = signal.getsignal(signal.SIGINT)
    signal.signal(signal.SIGINT, lambda _signum, _frame: came.append(previous))
    try:
        yield came
    finally:
        signal.signal(signal.SIGINT, previous)


def _deliver_sigint(handler: object) -> None:
    """Do what Ctrl-C would have done under ``handler``, now that no lock is held."""
    if callable(handler):
        handler(signal.SIGINT, None)
    elif handler != signal.SIG_IGN:
        raise KeyboardInterrupt


def stop_pool(pool: ProcessPoolExecutor) -> None:
    """Stop a pool now: queued tasks are dropped and running workers killed (a run
    killed mid-save leaves only a temporary file or folder, which its writer's next
    save removes or replaces)."""
    # The workers, before shutdown() forgets them (it would let each finish its task).
    processes = list((getattr(pool, "_processes", None) or {}).values())
    for p in processes:
        p.terminate()
    pool.shutdown(wait=False, cancel_futures=True)
    for p in processes:
        p.join(timeout=5)


def ray_map(
    fn: Callable[[T], R], items: Sequence[T], address: str | None
) -> Generator[R, None, None]:
    """``fn(item)`` of each item on Ray, as each finishes; closing the generator
    cancels the calls still pending."""
    try:
        import ray
    except ImportError:
        raise MissingDependency("backend `ray` needs Ray: pip install 'ray[default]'") from None
    if not ray.is_initialized():
        ray.init(address=address, include_dashboard=False, log_to_driver=False)
    remote = ray.remote(fn)
    pending = [remote.remote(item) for item in items]
    try:
        while pending:
            done, pending = ray.wait(pending, num_returns=1)
            yield from ray.get(done)
    except BaseException:
        for ref in pending:
            ray.cancel(ref, force=True)
        raise
