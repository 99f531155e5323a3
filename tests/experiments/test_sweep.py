"""Sweeps: grid expansion, a 2-worker sweep, resume without redoing runs."""

from __future__ import annotations

import importlib
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

import pandas as pd
import pytest

import rrl
from rrl import cli
from rrl.sweep import Task, expand_grid, load_metrics, parse_grid, sweep

pool_module = importlib.import_module("rrl.sweep.pool")
runner_module = importlib.import_module("rrl.sweep.runner")


def test_grid_parsing_and_expansion() -> None:
    g = parse_grid(["network.alpha=0.05,0.1", "teacher.policy=policy2,policy3b"])
    assert g == {"network.alpha": [0.05, 0.1], "teacher.policy": ["policy2", "policy3b"]}
    assert len(expand_grid(g)) == 4 and expand_grid({}) == [{}]
    with pytest.raises(rrl.InvalidConfig):
        parse_grid(["network.alpha"])


def test_two_worker_sweep_and_resume(tmp_path: Path) -> None:
    out = tmp_path / "sw"
    frame = sweep(
        "collision",
        seeds=2,
        grid={"network.alpha": [0.05, 0.2]},
        out=out,
        workers=2,
        steps=60,
        progress=False,
    )
    assert len(frame) == 4 and set(frame["seed"]) == {0, 1}
    assert (out / "summary.csv").exists()
    runs = sorted(out.glob("*/seed-*/summary.json"))
    assert len(runs) == 4
    stamps = {p: p.stat().st_mtime_ns for p in runs}
    time.sleep(0.01)
    again = sweep(
        "collision",
        seeds=3,
        grid={"network.alpha": [0.05, 0.2]},
        out=out,
        workers=2,
        steps=60,
        progress=False,
    )
    assert len(again) == 6
    assert all(p.stat().st_mtime_ns == t for p, t in stamps.items()), "a finished run was redone"
    m = load_metrics(out)
    assert set(m["seed"]) == {0, 1, 2} and len(m) == 6 * 60


def test_a_bad_grid_fails_before_any_run(tmp_path: Path) -> None:
    with pytest.raises(rrl.RrlError, match="alpha"):
        sweep("collision", seeds=1, grid={"network.alpha": [-1.0]}, out=tmp_path, progress=False)
    assert not list(tmp_path.glob("*/seed-*"))


def test_ray_backend_gives_the_same_runs_as_the_process_pool(tmp_path: Path) -> None:
    ray = pytest.importorskip("ray")
    try:
        local = sweep("collision", seeds=2, steps=80, out=tmp_path / "p", progress=False)
        remote = sweep(
            "collision", seeds=2, steps=80, out=tmp_path / "r", backend="ray", progress=False
        )
    finally:
        ray.shutdown()
    cols = ["variant", "seed", "mean_reward", "final_hit_rate"]
    assert local[cols].equals(remote[cols])


def test_a_folder_left_by_other_settings_is_run_again(tmp_path: Path) -> None:
    first = sweep("collision", seeds=1, steps=40, out=tmp_path, workers=1, progress=False)
    assert first["steps"].tolist() == [40.0]
    again = sweep("collision", seeds=1, steps=70, out=tmp_path, workers=1, progress=False)
    assert again["steps"].tolist() == [70.0], "a 40-step run was taken for a 70-step one"
    with pytest.raises(rrl.InvalidConfig, match="no runs"):
        sweep("collision", seeds=[], out=tmp_path / "empty", progress=False)


KILLED_MID_METRICS = """
import os, sys
import pandas as pd
import rrl

real = pd.DataFrame.to_parquet

def half_then_die(self, path, *args, **kwargs):
    real(self, path, *args, **kwargs)
    with open(path, "r+b") as f:
        f.truncate(os.path.getsize(path) // 2)
    os._exit(9)  # as kill -9 while metrics.parquet is being written

pd.DataFrame.to_parquet = half_then_die
rrl.sweep("collision", seeds=[0], out=sys.argv[1], steps=300, workers=1, progress=False,
          network__alpha=0.2)
"""


def test_a_resumed_sweep_never_reports_another_runs_results(tmp_path: Path) -> None:
    # A rerun with alpha=0.2, killed while writing metrics.parquet, left its config.json
    # beside alpha=0.1's summary.json; the next rerun took the run for done and
    # summary.csv showed alpha=0.1's mean reward.
    out = tmp_path / "S"
    sweep("collision", seeds=[0], out=out, steps=300, workers=1, progress=False, network__alpha=0.1)
    killed = subprocess.run([sys.executable, "-c", KILLED_MID_METRICS, str(out)], timeout=300)
    assert killed.returncode == 9
    frame = sweep(
        "collision", seeds=[0], out=out, steps=300, workers=1, progress=False, network__alpha=0.2
    )
    fresh = rrl.run("collision", seed=0, steps=300, network__alpha=0.2).metrics
    assert frame["mean_reward"].tolist() == [float(fresh["reward"].mean())]
    csv = pd.read_csv(out / "summary.csv")
    assert csv["mean_reward"].tolist() == [float(fresh["reward"].mean())]
    back = rrl.load(out / "base" / "seed-0")
    assert back.config.network.alpha == pytest.approx(0.2) and back.metrics.equals(fresh)
    assert sorted(p.name for p in (out / "base").iterdir()) == ["seed-0"], "debris was left"


CONCURRENT = """
import sys, rrl
rrl.sweep("collision", seeds=8, out=sys.argv[1], steps=40, workers=1, progress=False)
"""


def test_concurrent_sweeps_into_one_folder_all_succeed(tmp_path: Path) -> None:
    # Every run wrote the same temporary name (.summary.json.tmp): about 1 in 4 crashed.
    out = tmp_path / "S"
    procs = [
        subprocess.Popen([sys.executable, "-c", CONCURRENT, str(out)], stderr=subprocess.PIPE)
        for _ in range(4)
    ]
    for p in procs:
        _, err = p.communicate(timeout=600)
        assert p.returncode == 0, err.decode()[-2000:]
    for d in sorted((out / "base").iterdir()):
        assert d.name.startswith("seed-"), f"debris: {d}"
        rrl.load(d)
    assert len(pd.read_csv(out / "summary.csv")) == 8


def test_damaged_runs_are_rerun_and_plot_skips_them_by_name(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    # A truncated run counted as done on resume, and made `rrl plot` fail on the
    # whole sweep with a pyarrow traceback.
    out = tmp_path / "S"
    sweep("collision", seeds=3, out=out, steps=50, workers=1, progress=False)
    damaged = out / "base" / "seed-1" / "metrics.parquet"
    damaged.write_bytes(damaged.read_bytes()[:200])
    kept = {p: p.stat().st_mtime_ns for p in out.glob("base/seed-[02]/manifest.json")}
    assert cli.main(["plot", str(out)]) == 0
    err = capsys.readouterr().err
    assert "skipped" in err and "seed-1" in err and "Traceback" not in err
    assert (out / "figures" / "reinforcement.png").exists()
    with pytest.raises(rrl.InvalidRun, match="seed-1"):
        load_metrics(out)
    time.sleep(0.01)
    sweep("collision", seeds=3, out=out, steps=50, workers=1, progress=False)
    rrl.load(out / "base" / "seed-1")
    assert all(p.stat().st_mtime_ns == t for p, t in kept.items()), "a finished run was redone"


def test_runs_are_counted_as_they_finish_in_any_order(tmp_path: Path) -> None:
    # The progress bar counted in submission order (pool.map): 28/60 showed while 43
    # runs were complete on disk.
    base = rrl.load_config("collision").to_dict()
    long_run = Task({**base, "steps": 30_000}, 0, "long", str(tmp_path / "long" / "seed-0"))
    short = Task({**base, "steps": 30}, 0, "short", str(tmp_path / "short" / "seed-0"))
    order = [
        row["variant"]
        for row in pool_module.process_map(runner_module._execute, [long_run, short], 2)
    ]
    assert order == ["short", "long"]


def test_an_interrupt_stops_the_pool_and_keeps_every_finished_run(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    stopped = []
    real_stop = pool_module.stop_pool
    monkeypatch.setattr(pool_module, "stop_pool", lambda pool: (stopped.append(1), real_stop(pool)))
    real_progress = runner_module._progress

    def interrupt_after_two(results: Any, *args: Any) -> Any:
        for i, row in enumerate(real_progress(results, *args)):
            yield row
            if i == 1:
                raise KeyboardInterrupt

    monkeypatch.setattr(runner_module, "_progress", interrupt_after_two)
    out = tmp_path / "S"
    with pytest.raises(rrl.SweepInterrupted) as e:
        sweep("collision", seeds=8, out=out, steps=2000, workers=2, progress=False)
    assert (e.value.done, e.value.total) == (2, 8) and stopped == [1]
    finished = [d for d in (out / "base").iterdir() if (d / "manifest.json").exists()]
    assert len(finished) >= 2
    for d in finished:
        rrl.load(d)
    monkeypatch.undo()
    assert len(sweep("collision", seeds=8, out=out, steps=2000, progress=False)) == 8
