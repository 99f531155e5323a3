"""Sweeps: grid expansion, a 2-worker sweep, resume without redoing runs."""

from __future__ import annotations

import time
from pathlib import Path

import pytest

import rrl
from rrl.sweep import expand_grid, load_metrics, parse_grid, sweep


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
