"""``rrl drive``, headless: key events in, a recording out that replays as a demonstration."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import numpy.typing as npt

import rrl
from rrl.cli import main
from rrl.demonstration import load_recording
from rrl.drive import KEYS, Drive, drive


class Frames:
    """A display that keeps what it is shown."""

    def __init__(self) -> None:
        self.shown: list[tuple[int, ...]] = []
        self.closed = False

    def show(self, frame: npt.NDArray[np.uint8]) -> None:
        self.shown.append(frame.shape)

    def close(self) -> None:
        self.closed = True


def test_six_keys_drive_the_six_actions_and_other_keys_do_nothing() -> None:
    d = Drive("room", seed=0)
    assert sorted(KEYS.values()) == list(range(6))
    assert not d.press("z")
    for key in "qweasd":
        assert d.press(key)
    assert [r["action"] for r in d.rows] == [0, 1, 2, 3, 4, 5]
    assert not d.press("x") and d.done and not d.press("w")


def test_a_headless_drive_is_shown_recorded_and_replays(tmp_path: Path) -> None:
    shown = Frames()
    keys = "w" * 30 + "q" * 5 + "w" * 30 + "x" + "www"
    d = drive(tmp_path / "drive.parquet", keys=keys, display=shown)
    assert len(d.rows) == 65 and len(shown.shown) == 65 and shown.closed
    rec = load_recording(tmp_path / "drive.parquet")
    assert rec["action"].tolist() == [1] * 30 + [0] * 5 + [1] * 30
    r = rrl.run(
        "exploration",
        seed=0,
        steps=100,
        demonstration__source=str(tmp_path / "drive.parquet"),
        demonstration__steps=64,
    )
    assert r.metrics["demonstrated"].sum() == 64
    assert r.metrics["action"][:64].tolist() == rec["action"][:64].tolist()


def test_the_drive_command_headless(tmp_path: Path, capsys: object) -> None:
    out = tmp_path / "d.parquet"
    assert main(["drive", "--out", str(out), "--keys", "wwwee"]) == 0
    assert len(load_recording(out)) == 5
