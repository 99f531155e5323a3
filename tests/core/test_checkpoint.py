"""net.save / Network.load: bit-for-bit continuation, and bad files refused by name."""

from __future__ import annotations

import os
import stat
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import rrl


def drive(net: rrl.Network, start: int, stop: int) -> list[int]:
    out = []
    for t in range(start, stop):
        x = np.random.default_rng(t).uniform(0, 1, net.n_inputs).astype(np.float32)
        out.append(net.step(x, -1.0 if t % 9 == 0 else 0.8))
    return out


def test_save_load_continue_equals_the_uninterrupted_run(tmp_path: Path) -> None:
    a = rrl.Network(seed=11)
    drive(a, 0, 120)
    a.save(tmp_path / "net.rrl")
    b = rrl.Network.load(tmp_path / "net.rrl")
    assert drive(a, 120, 300) == drive(b, 120, 300)
    for k, v in a.state().items():
        np.testing.assert_array_equal(b.state()[k], v, err_msg=k)
    c = rrl.Network.from_bytes(a.to_bytes())
    assert drive(a, 300, 350) == drive(c, 300, 350)


@pytest.mark.parametrize(
    ("mangle", "match"),
    [
        (lambda b: b"XXXX" + b[4:], "magic"),
        (lambda b: b[:16], "truncated header"),
        (lambda b: b[:-3], "truncated payload"),
        (lambda b: b + b"\0", "trailing"),
        (lambda b: b[:8] + b"\x09\x00" + b[10:], "version"),
        (lambda b: b[:-5] + bytes([b[-5] ^ 1]) + b[-4:], "checksum"),
        (lambda b: b"", "magic"),
    ],
)
def test_bad_checkpoints_are_refused(tmp_path: Path, mangle: object, match: str) -> None:
    good = rrl.Network(n_features=30, seed=1).to_bytes()
    path = tmp_path / "bad.rrl"
    path.write_bytes(mangle(good))  # type: ignore[operator]
    with pytest.raises(rrl.CheckpointError, match=match):
        rrl.Network.load(path)
    with pytest.raises(rrl.CheckpointError, match=match):
        rrl.Network.from_bytes(path.read_bytes())


def test_a_failed_save_leaves_the_previous_checkpoint(tmp_path: Path) -> None:
    net = rrl.Network(seed=2)
    path = tmp_path / "net.rrl"
    net.save(path)
    before = path.read_bytes()
    with pytest.raises(rrl.FileError, match="cannot write"):
        net.save(tmp_path / "missing" / "net.rrl")
    assert path.read_bytes() == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["net.rrl"]
    with pytest.raises(rrl.FileError, match="cannot read"):
        rrl.Network.load(tmp_path / "nope.rrl")


def test_json_export_for_inspection() -> None:
    import json

    net = rrl.Network(n_features=20, seed=4)
    drive(net, 0, 10)
    doc = json.loads(net.to_json())
    assert doc["format_version"] == 2
    assert set(doc["state"]) == set(rrl.STATE_KEYS)
    assert doc["config"]["n_features"] == 20
    w = np.asarray(doc["state"]["w_in"], np.float32).reshape(22, 20)
    np.testing.assert_array_equal(w, net.state()["w_in"])


_LOAD = """
import sys, rrl
try:
    rrl.Network.load(sys.argv[1])
except rrl.RrlError as e:
    print(type(e).__name__, e)
"""


@pytest.mark.skipif(not hasattr(os, "mkfifo"), reason="needs POSIX pipes")
def test_loading_a_device_a_pipe_or_a_huge_file_is_refused_without_reading_it(
    tmp_path: Path,
) -> None:
    # The whole file was read before the magic was checked: /dev/zero ran out of
    # memory and a pipe with no writer blocked forever (run in a child to time it).
    fifo = tmp_path / "pipe.rrl"
    os.mkfifo(fifo)
    sparse = tmp_path / "sparse.rrl"
    with open(sparse, "wb") as f:
        f.truncate(64 << 30)
    for path, match in (
        ("/dev/zero", "not a regular file"),
        (str(fifo), "not a regular file"),
        (str(tmp_path), "not a regular file"),
        (str(sparse), "bad magic"),
    ):
        out = subprocess.run(
            [sys.executable, "-c", _LOAD, path], capture_output=True, text=True, timeout=60
        )
        assert out.returncode == 0 and match in out.stdout, (path, out.stdout, out.stderr)
        kind = "CheckpointError" if match == "bad magic" else "FileError"
        assert out.stdout.startswith(kind), out.stdout


@pytest.mark.skipif(not hasattr(os, "mkfifo"), reason="needs POSIX pipes and links")
def test_saving_follows_a_symlink_and_refuses_a_pipe(tmp_path: Path) -> None:
    net = rrl.Network(seed=1)
    (tmp_path / "real").mkdir()
    (tmp_path / "real" / "net.rrl").write_bytes(b"old")
    link = tmp_path / "net.rrl"
    link.symlink_to("real/net.rrl")
    net.save(link)
    assert link.is_symlink() and (tmp_path / "real" / "net.rrl").read_bytes() == net.to_bytes()
    fifo = tmp_path / "pipe.rrl"
    os.mkfifo(fifo)
    with pytest.raises(rrl.FileError, match="not a regular file"):
        net.save(fifo)
    assert stat.S_ISFIFO(os.lstat(fifo).st_mode)


def test_a_save_removes_what_killed_saves_left_behind(tmp_path: Path) -> None:
    dead = tmp_path / ".net.rrl.tmp-99999999-0"  # no such process (Linux pids < 2^22)
    dead.write_bytes(b"partial")
    rrl.Network(seed=2).save(tmp_path / "net.rrl")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["net.rrl"]
