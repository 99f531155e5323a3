"""``[demonstration]``: wander in the Rust loop, recorded drives replayed, bad ones refused."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
import pytest

import rrl
from rrl import _rrl
from rrl.demonstration import SENSOR_COLUMNS, load_recording


def test_wander_drives_the_first_steps_and_the_metrics_say_so() -> None:
    r = rrl.run(
        "exploration", seed=0, steps=200, demonstration__source="wander", demonstration__steps=80
    )
    d = r.metrics["demonstrated"].to_numpy()
    assert d.dtype == bool and d[:80].all() and not d[80:].any()
    plain = rrl.run("exploration", seed=0, steps=200)
    assert not plain.metrics["demonstrated"].any()
    assert "demonstration" not in plain.config.to_dict()  # unchanged hash without it


def test_a_run_folder_replays_as_a_demonstration(tmp_path: Path) -> None:
    src = rrl.run(
        "exploration", seed=1, steps=150, demonstration__source="wander", demonstration__steps=150
    )
    folder = src.save(tmp_path / "wander")
    drive = load_recording(folder)
    assert len(drive) == 149 and list(drive.columns)[:8] == [*SENSOR_COLUMNS, "action"]
    r = rrl.run(
        "exploration",
        seed=2,
        steps=200,
        demonstration__source=str(folder),
        demonstration__steps=100,
    )
    m = r.metrics
    assert m["demonstrated"].sum() == 100 and len(m) == 200
    # The replayed actions are wander's, the reading after row t-1 the one before row t.
    assert np.array_equal(m["action"][:100].to_numpy(), src.metrics["action"][1:101].to_numpy())


def test_a_parquet_drive_with_action_names_replays(tmp_path: Path) -> None:
    n = 60
    rng = np.random.default_rng(0)
    table = pd.DataFrame(
        {
            "bumper_front": np.zeros(n, bool),
            "bumper_rear": np.zeros(n, bool),
            **{c: rng.uniform(0.2, 5.0, n) for c in SENSOR_COLUMNS[2:]},  # a 5 m sonar
            "action": rng.choice(list(_rrl.ACTION_NAMES), n),
        }
    )
    path = tmp_path / "drive.parquet"
    table.to_parquet(path)
    r = rrl.run(
        "exploration", seed=0, steps=80, demonstration__source=str(path), demonstration__steps=50
    )
    names = list(_rrl.ACTION_NAMES)
    want = [names.index(a) for a in table["action"][:50]]
    assert r.metrics["action"][:50].tolist() == want


def _write(tmp_path: Path, table: pd.DataFrame) -> str:
    path = tmp_path / "bad.parquet"
    table.to_parquet(path)
    return str(path)


def _good(n: int = 20) -> pd.DataFrame:
    return pd.DataFrame(
        {
            "bumper_front": np.zeros(n, bool),
            "bumper_rear": np.zeros(n, bool),
            **{c: np.full(n, 1.0) for c in SENSOR_COLUMNS[2:]},
            "action": np.ones(n, np.int64),
        }
    )


@pytest.mark.parametrize(
    ("change", "match"),
    [
        (lambda t: t.drop(columns=["sonar_up", "action"]), "lacks column.*sonar_up, action"),
        (lambda t: t.assign(action=["SF"] * 19 + ["FLY"]), "action name.*FLY"),
        (lambda t: t.assign(action=[1] * 19 + [7]), r"action\(s\) \[7\]"),
        (lambda t: t.assign(**{f"input_{i}": 0.0 for i in range(26)}), "coded for 26 inputs.*22"),
        (lambda t: t.assign(sonar_left=[1.0] * 5 + [-1.0] * 15), "sonar_left is negative"),
    ],
)
def test_a_drive_that_does_not_match_is_refused_naming_what(
    tmp_path: Path, change: object, match: str
) -> None:
    path = _write(tmp_path, change(_good()))  # type: ignore[operator]
    with pytest.raises(rrl.InvalidConfig, match=match):
        rrl.run("exploration", steps=20, demonstration__source=path, demonstration__steps=10)


def test_too_short_a_drive_and_an_unknown_source_are_refused(tmp_path: Path) -> None:
    path = _write(tmp_path, _good(10))
    with pytest.raises(rrl.InvalidConfig, match="needs a recorded drive of 11 rows"):
        rrl.run("exploration", steps=20, demonstration__source=path, demonstration__steps=10)
    with pytest.raises(rrl.InvalidConfig, match="neither a demonstrator"):
        rrl.run("exploration", steps=20, demonstration__source="nobody", demonstration__steps=5)
    with pytest.raises(rrl.InvalidConfig, match="more than the run's steps"):
        rrl.run("exploration", steps=20, demonstration__source="wander", demonstration__steps=50)


def test_a_demonstrator_of_ones_own_drives_from_a_toml_file(tmp_path: Path) -> None:
    rules = tmp_path / "left.toml"
    rules.write_text('epsilon = 0.0\n[[rules]]\nwhen = "otherwise"\naction = 0\n')
    r = rrl.run(
        "exploration",
        seed=0,
        steps=60,
        demonstration__source=str(rules),
        demonstration__steps=40,
    )
    assert (r.metrics["action"][:40] == 0).all()
    bad = tmp_path / "bad.toml"
    bad.write_text('[[rules]]\nwhen = "otherwise"\naction = 9\n')
    with pytest.raises(rrl.InvalidConfig, match=r"bad.toml.*rules\[0\].action"):
        rrl.run("exploration", steps=20, demonstration__source=str(bad), demonstration__steps=5)
