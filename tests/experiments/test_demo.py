"""The demos: ``rrl demo`` on the simulator, and the synthetic world of ``rrl.demo``
in which the network learns without the car."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import rrl
from rrl import cli, demo


def test_synthetic_demo_prints_a_curve(capsys: pytest.CaptureFixture[str]) -> None:
    args = ["demo", "--synthetic", "--steps", "300", "--block", "100", "--seed", "1"]
    assert cli.main(args) == 0
    out = capsys.readouterr().out
    assert out.count("steps ") == 3 and "fitting moves" in out


def test_demo_runs_the_simulator_and_writes_figures(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "demo"
    assert cli.main(["demo", "--steps", "200", "--out", str(out)]) == 0
    printed = capsys.readouterr().out
    assert "collision avoidance" in printed
    assert "`robust` (the default) beside `paper`" in printed and "What to look for" in printed
    assert rrl.load(out).config.preset == "robust"
    for name in ("config.json", "metrics.parquet", "network.npz", "figures/reinforcement.png"):
        assert (out / name).stat().st_size > 0, name


def test_the_synthetic_demo_network_beats_a_random_policy_on_most_seeds() -> None:
    # A random policy earns about -0.06 per step here; after 1000 steps the learned
    # one should earn far more on nearly every seed.
    late = [float(np.mean(demo.run(1000, seed).rewards[-300:])) for seed in range(6)]
    assert sum(r > 0.3 for r in late) >= 5, late
