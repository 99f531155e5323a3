"""Every CLI command at a tiny budget, and the synthetic demo learns."""

from __future__ import annotations

import subprocess
import sys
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


def test_run_then_plot(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "r"
    args = ["run", "collision", "--steps", "80", "--seed", "2", "--set", "network.alpha=0.2"]
    assert cli.main([*args, "--out", str(out), "--no-plots"]) == 0
    assert "80 steps" in capsys.readouterr().out
    assert cli.main(["plot", str(out), "--gif"]) == 0
    assert (out / "figures" / "paths.png").exists()
    assert (out / "figures" / "animation.gif").exists()


def test_sweep_then_plot(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "s"
    args = ["sweep", "collision", "--seeds", "2", "--steps", "50", "--workers", "2"]
    assert cli.main([*args, "--grid", "network.alpha=0.1,0.2", "--out", str(out), "--quiet"]) == 0
    assert "network.alpha=0.2" in capsys.readouterr().out
    assert cli.main(["plot", str(out)]) == 0
    assert (out / "figures" / "reinforcement.png").exists()


def test_reproduce_writes_a_report(tmp_path: Path) -> None:
    out = tmp_path / "rep"
    assert cli.main(["reproduce", "--out", str(out), "--seeds", "1", "--steps", "150"]) == 0
    text = (out / "report.md").read_text()
    assert "| experiment | claim | paper | ours | matched | rule |" in text
    assert (out / "figures" / "policies.png").stat().st_size > 0


def test_bad_arguments_and_configs_are_refused(capsys: pytest.CaptureFixture[str]) -> None:
    assert cli.main(["demo", "--steps", "0"]) == 2
    assert cli.main(["run", "collision", "--set", "network.alpha=-1", "--steps", "5"]) == 1
    assert "alpha" in capsys.readouterr().err
    with pytest.raises(SystemExit):
        cli.main(["no-such-command"])


def test_python_dash_m_and_help() -> None:
    for cmd in ("run", "sweep", "plot", "reproduce", "demo"):
        out = subprocess.run(
            [sys.executable, "-m", "rrl", cmd, "--help"], capture_output=True, text=True, check=True
        )
        assert "usage: rrl" in out.stdout, cmd


def test_the_synthetic_demo_network_beats_a_random_policy_on_most_seeds() -> None:
    # A random policy earns about -0.06 per step here; after 1000 steps the learned
    # one should earn far more on nearly every seed.
    late = [float(np.mean(demo.run(1000, seed).rewards[-300:])) for seed in range(6)]
    assert sum(r > 0.3 for r in late) >= 5, late


def test_run_with_a_preset_writes_it_into_the_resolved_config(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    import json

    out = tmp_path / "fast"
    args = ["run", "collision", "--steps", "20", "--preset", "fast-predictor", "--no-plots"]
    assert cli.main([*args, "--out", str(out)]) == 0
    saved = json.loads((out / "config.json").read_text())
    assert saved["preset"] == "fast-predictor" and saved["network"]["mu"] == 0.05
    assert cli.main(["run", "collision", "--steps", "2", "--preset", "nope"]) == 1
    assert "unknown preset `nope`" in capsys.readouterr().err
