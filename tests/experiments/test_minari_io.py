"""Recorded drives as Minari datasets (the optional extra): written, read, replayed."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import rrl

pytest.importorskip("minari")

from rrl.demonstration import load_recording
from rrl.minari_io import read_minari, write_minari

pytestmark = pytest.mark.filterwarnings("ignore::UserWarning:minari")


@pytest.fixture
def datasets(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    monkeypatch.setenv("MINARI_DATASETS_PATH", str(tmp_path / "minari"))
    return tmp_path


def test_a_drive_goes_to_minari_and_back_and_replays(datasets: Path) -> None:
    src = rrl.run(
        "exploration", seed=3, steps=120, demonstration__source="wander", demonstration__steps=120
    )
    folder = src.save(datasets / "wander")
    drive = load_recording(folder)
    ds = write_minari(folder, "rrl/wander-v0")
    assert ds.total_episodes == 1 and ds.total_steps == len(drive) - 1
    back = read_minari("rrl/wander-v0")
    # The last reading closes the episode: its own action is not in the dataset.
    assert back["action"][:-1].tolist() == drive["action"][:-1].tolist()
    for c in ("sonar_left", "sonar_forward", "bumper_front"):
        assert np.array_equal(back[c].to_numpy(), drive[c].to_numpy())
    r = rrl.run(
        "exploration",
        seed=0,
        steps=150,
        demonstration__source="minari:rrl/wander-v0",
        demonstration__steps=100,
    )
    assert r.metrics["demonstrated"].sum() == 100
    assert r.metrics["action"][:100].tolist() == drive["action"][:100].tolist()


def test_a_dataset_of_coded_observations_or_another_action_space_is_refused(
    datasets: Path,
) -> None:
    import minari
    from gymnasium import spaces
    from minari.data_collector import EpisodeBuffer

    def make(name: str, obs_dim: int, n_actions: int) -> None:
        buffer = EpisodeBuffer(
            id=0,
            observations=np.zeros((4, obs_dim), np.float32),
            actions=np.zeros(3, np.int64),
            rewards=[0.0] * 3,
            terminations=[False] * 3,
            truncations=[False, False, True],
        )
        minari.create_dataset_from_buffers(
            name,
            [buffer],
            observation_space=spaces.Box(0.0, 1.0, (obs_dim,), np.float32),
            action_space=spaces.Discrete(n_actions),
            algorithm_name="test",
            data_format="arrow",
            author="rrl",
            author_email="rrl@localhost",
            code_permalink="rrl: tests",
            description="a test dataset",
        )

    make("rrl/coded-v0", 22, 6)
    with pytest.raises(rrl.InvalidConfig, match=r"shape \(22,\).*7 raw readings"):
        read_minari("rrl/coded-v0")
    make("rrl/four-v0", 7, 4)
    with pytest.raises(rrl.InvalidConfig, match=r"Discrete\(6\)"):
        rrl.run(
            "exploration",
            steps=10,
            demonstration__source="minari:rrl/four-v0",
            demonstration__steps=2,
        )
    with pytest.raises(rrl.InvalidConfig, match="does not load"):
        read_minari("rrl/nothing-v0")
