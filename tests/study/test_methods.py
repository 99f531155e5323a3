"""The study's other controllers (``rrl.study.methods``): cached runs are not run
again, and Ctrl-C stops the sweep's pool and keeps every finished run."""

from __future__ import annotations

from collections.abc import Callable, Iterator, Sequence
from pathlib import Path
from typing import Any

import pytest

import rrl
from rrl.study import methods

RANDOM = next(m for m in methods.METHODS if m.name == "random policy")


def test_cached_runs_are_read_back_not_run_again(tmp_path: Path) -> None:
    runs = methods.run_methods([RANDOM], ("collision",), [0, 1], 60, tmp_path, workers=2)
    stamps = [Path(r.path).stat().st_mtime_ns for r in runs]
    again = methods.run_methods([RANDOM], ("collision",), [0, 1], 60, tmp_path, workers=2)
    assert [Path(r.path).stat().st_mtime_ns for r in again] == stamps
    table = methods.method_measures(again)
    assert list(table["seed"]) == [0, 1] and (table["us_per_step"] > 0).all()


def test_an_interrupt_keeps_the_finished_runs_and_says_how_many(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    real = methods.process_map

    def one_then_ctrl_c(
        fn: Callable[[Any], Any], items: Sequence[Any], workers: int
    ) -> Iterator[Any]:
        for i, result in enumerate(real(fn, items, workers)):
            yield result
            if i == 0:
                raise KeyboardInterrupt

    monkeypatch.setattr(methods, "process_map", one_then_ctrl_c)
    with pytest.raises(rrl.SweepInterrupted) as e:
        methods.run_methods([RANDOM], ("collision",), [0, 1, 2], 60, tmp_path, workers=1)
    assert (e.value.done, e.value.total) == (1, 3)
    monkeypatch.undo()
    runs = methods.run_methods([RANDOM], ("collision",), [0, 1, 2], 60, tmp_path, workers=1)
    assert all(Path(r.path).exists() for r in runs)
