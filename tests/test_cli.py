"""Every CLI command at a tiny budget, and the demo learns."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest

from rrl import cli, demo


def test_demo_prints_a_curve(capsys: pytest.CaptureFixture[str]) -> None:
    assert cli.main(["demo", "--steps", "300", "--block", "100", "--seed", "1"]) == 0
    out = capsys.readouterr().out
    assert out.count("steps ") == 3 and "fitting moves" in out


def test_bad_arguments_are_refused(capsys: pytest.CaptureFixture[str]) -> None:
    assert cli.main(["demo", "--steps", "0"]) == 2
    with pytest.raises(SystemExit):
        cli.main(["no-such-command"])


def test_python_dash_m_and_help() -> None:
    out = subprocess.run(
        [sys.executable, "-m", "rrl", "demo", "--help"], capture_output=True, text=True, check=True
    )
    assert "--steps" in out.stdout


def test_the_demo_network_beats_a_random_policy_on_most_seeds() -> None:
    # A random policy earns about -0.06 per step here; after 1000 steps the learned
    # one should earn far more on nearly every seed.
    late = [float(np.mean(demo.run(1000, seed).rewards[-300:])) for seed in range(6)]
    assert sum(r > 0.3 for r in late) >= 5, late
