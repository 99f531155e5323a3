"""rrl-onboard (examples/onboard) and Python share checkpoints: a network trained with
``rrl.run`` starts the binary (``--init``), which is driven through a pseudo-terminal
in closed loop with ``rrl.World``, and the checkpoint it saves loads with
``rrl.Network.load`` and goes on learning in Python."""

from __future__ import annotations

import os
import pty
import shutil
import subprocess
import tty
from pathlib import Path

import numpy as np
import pytest

import rrl

ROOT = Path(__file__).resolve().parents[2]
NAMES = ["LF", "SF", "RF", "LR", "SR", "RR"]


@pytest.fixture(scope="module")
def binary() -> Path:
    """The debug binary, built if `cargo test --workspace` has not built it yet."""
    target = Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target"))
    path = target / "debug" / "rrl-onboard"
    if not path.exists():
        if shutil.which("cargo") is None:
            pytest.fail("rrl-onboard is not built and cargo is not on PATH")
        subprocess.run(["cargo", "build", "-p", "rrl-onboard"], cwd=ROOT, check=True)
    return path


def read_line(fd: int) -> str:
    out = b""
    while not out.endswith(b"\n"):
        chunk = os.read(fd, 1)
        if not chunk:
            raise EOFError(out)
        out += chunk
    return out.decode().rstrip("\n")


def test_a_checkpoint_goes_from_python_to_the_robot_and_back(binary: Path, tmp_path: Path) -> None:
    init = tmp_path / "sim.ckpt"
    ckpt = tmp_path / "robot.ckpt"
    rrl.run("collision", seed=0, steps=300).network.save(init)

    master, slave = pty.openpty()
    tty.setraw(slave)  # as `stty raw -echo` sets up a serial line
    proc = subprocess.Popen(
        [binary, "--device", os.ttyname(slave), "--init", init, "--checkpoint", ckpt],
        stdin=subprocess.DEVNULL,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
    )
    try:
        assert read_line(master) == "# rrl-onboard protocol 1"
        world = rrl.World("room", seed=0)
        teacher = rrl.Teacher("policy3b")
        reading, reward = world.reading, "-"
        for _ in range(40):
            b = [int(reading.bumper_front), int(reading.bumper_rear)]
            line = " ".join(["F", *map(str, b), *map(repr, reading.sonar), reward])
            os.write(master, line.encode() + b"\n")
            tag, k, name = read_line(master).split(" ")
            assert tag == "A" and NAMES[int(k)] == name
            reading = world.step(int(k)).reading
            reward = repr(teacher.reinforcement(int(k), reading))
        os.write(master, b"Q\n")
        assert read_line(master) == "OK quit"
        _, stderr = proc.communicate(timeout=20)
    finally:
        proc.kill()
        os.close(master)
        os.close(slave)
    assert proc.returncode == 0, stderr.decode()
    assert b"network from --init" in stderr

    net = rrl.Network.load(ckpt)
    trained = rrl.Network.load(init)
    assert net.n_inputs == 22 and net.n_actions == 6
    assert not np.array_equal(net.state()["w_out"], trained.state()["w_out"]), "it learned"
    assert net.step(np.zeros(22, dtype=np.float32), 0.8) in range(6)
