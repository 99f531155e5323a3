"""The live view draws headless: frames, artists, titles, the car's pose, the cones,
the bumpers and the learning curve; playing it keeps the speed asked for; and watching
a run does not change it."""

from __future__ import annotations

import math
from pathlib import Path

import matplotlib
import numpy as np
import pandas as pd
import pytest

import rrl
from rrl import cli, live
from rrl.live import FrameRecorder, LiveView, StepRecord

matplotlib.use("Agg")


@pytest.fixture(scope="module")
def run_250() -> rrl.Run:
    return rrl.run("collision", seed=4, steps=250)


def _view(run: rrl.Run, **kw: object) -> LiveView:
    world = run.world()
    return LiveView(world.arena, world.config, title="collision", steps=len(run.metrics), **kw)


def test_a_frame_shows_the_car_its_sonars_and_the_curve(run_250: rrl.Run) -> None:
    view = _view(run_250)
    recs = list(live.records(run_250.metrics))
    for rec in recs:
        view.update(rec)
    frame = view.frame()
    assert frame.dtype == np.uint8 and frame.shape == (480, 1100, 3)
    assert len(np.unique(frame.reshape(-1, 3), axis=0)) > 50  # a picture, not a blank

    last = recs[-1]
    assert view.title_text.get_text() == "collision: step 250 of 250"
    assert view.ax_curve.get_title() == "learning curve: mean R and hits per 100 steps"
    # The car: its outline centred on the pose, its front edge along the heading.
    corners = view.car_patch.get_xy()[:4]
    np.testing.assert_allclose(corners.mean(axis=0), (last.x, last.y), atol=1e-6)
    front = (corners[0] + corners[1]) / 2 - (corners[2] + corners[3]) / 2
    assert math.isclose(math.atan2(front[1], front[0]), last.heading, abs_tol=1e-6)
    assert math.isclose(float(np.linalg.norm(front)), 0.45, rel_tol=1e-6)
    # Five cones, each drawn out to its reading, along its mount yaw; echoes where heard.
    assert len(view.cones) == 5 == len(view.echoes)
    for sc, cone, echo, reading in zip(
        run_250.world().config["sonars"], view.cones, view.echoes, last.sonar, strict=True
    ):
        assert cone.r == pytest.approx(reading)
        centre = (cone.theta1 + cone.theta2) / 2
        assert centre == pytest.approx(math.degrees(last.heading) + sc["mount_deg"])
        assert cone.theta2 - cone.theta1 == pytest.approx(sc["cone_deg"])
        assert echo.get_visible() == (reading < sc["d_max"] - 1e-6)
    # The curve: one point per finished block of 100 steps, the block's mean R and hits.
    m = run_250.metrics
    xs, ys = view.reward_line.get_data()
    assert list(xs) == [100, 200]
    np.testing.assert_allclose(ys, [m.reward[:100].mean(), m.reward[100:200].mean()])
    assert list(view.hits_line.get_data()[1]) == [int(m.hit[:100].sum()), int(m.hit[100:200].sum())]
    # The trail: the last positions, ending at the car.
    tx, ty = view.trail.get_data()
    assert len(tx) == 250 and (tx[-1], ty[-1]) == (last.x, last.y)
    assert set(view.artists) >= {view.car_patch, *view.cones, view.trail, view.reward_line}


def test_bumpers_light_when_pressed_and_the_trail_is_bounded(run_250: rrl.Run) -> None:
    view = _view(run_250, trail=20)
    rec = StepRecord(0, 3.0, 2.0, 0.5, (3.0, 1.0, 0.4, 3.0, 2.0), True, False, True, -1.0, 1)
    for _ in range(30):
        view.update(rec)
    assert view.bumpers["front"].get_color() != view.bumpers["rear"].get_color()
    assert matplotlib.colors.to_hex(view.bumpers["front"].get_color()) == "#ff1f1f"
    assert len(view.trail.get_data()[0]) == 20
    assert "bumper front" in view.status.get_text() and "SF" in view.status.get_text()
    assert [e.get_visible() for e in view.echoes] == [False, True, True, False, True]
    view.frame()


def test_saved_frame_is_a_png(run_250: rrl.Run, tmp_path: Path) -> None:
    view = _view(run_250)
    for rec in live.records(run_250.metrics.head(120)):
        view.update(rec)
    view.save(tmp_path / "frame.png")
    assert (tmp_path / "frame.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


class _Clocked(FrameRecorder):
    """A recorder whose waits move a fake clock; drawing costs ``cost`` seconds."""

    def __init__(self, cost: float) -> None:
        super().__init__()
        self.now = 0.0
        self.cost = cost

    def clock(self) -> float:
        return self.now

    def show(self, frame: np.ndarray) -> None:
        super().show(frame)
        self.now += self.cost

    def wait(self, seconds: float) -> None:
        super().wait(seconds)
        self.now += seconds


def test_play_keeps_the_speed_asked_for(run_250: rrl.Run) -> None:
    recs = list(live.records(run_250.metrics.head(40)))
    fast = _Clocked(cost=0.001)
    assert live.play(_view(run_250), recs, fast, speed=20.0, clock=fast.clock) == 40
    assert fast.now == pytest.approx(40 / 20.0, abs=0.01)  # 20 steps per second
    assert fast.shown >= 40  # every step drawn (and the last once more)
    slow = _Clocked(cost=0.05)  # drawing cannot keep up with 100 steps/s: frames skipped
    view = _view(run_250)
    assert live.play(view, recs, slow, speed=100.0, clock=slow.clock) == 40
    assert view.n_steps == 40 and 5 < slow.shown < 40
    assert view.title_text.get_text().startswith("collision: step 40")
    unpaced = _Clocked(cost=0.0)
    assert live.play(_view(run_250), recs, unpaced, clock=unpaced.clock) == 40
    assert unpaced.shown == 40 and unpaced.waited == 0.0
    with pytest.raises(ValueError, match="positive"):
        live.play(_view(run_250), recs, unpaced, speed=0.0)


def test_a_closed_window_stops_watching(run_250: rrl.Run) -> None:
    class Closing(FrameRecorder):
        def show(self, frame: np.ndarray) -> None:
            super().show(frame)
            if self.shown == 5:
                self.close()

    display = Closing()
    assert live.play(_view(run_250), live.records(run_250.metrics), display) == 5


def test_watching_does_not_change_the_run(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    shown: list[FrameRecorder] = []

    def recorder(title: str = "") -> FrameRecorder:
        shown.append(FrameRecorder(keep_every=100))
        return shown[-1]

    monkeypatch.setattr(live.display, "auto_display", recorder)
    args = ["run", "collision", "--steps", "150", "--seed", "7", "--no-plots"]
    assert cli.main([*args, "--out", str(tmp_path / "plain")]) == 0
    assert shown == []
    assert cli.main([*args, "--out", str(tmp_path / "watched"), "--watch"]) == 0
    assert len(shown) == 1 and shown[0].shown == 150 and not shown[0].is_open
    plain = pd.read_parquet(tmp_path / "plain" / "metrics.parquet")
    watched = pd.read_parquet(tmp_path / "watched" / "metrics.parquet")
    pd.testing.assert_frame_equal(plain, watched)
    assert (tmp_path / "plain" / "network.rrl").read_bytes() == (
        tmp_path / "watched" / "network.rrl"
    ).read_bytes()
    assert cli.main([*args, "--out", str(tmp_path / "paced"), "--watch-speed", "0"]) == 2
    assert "--watch-speed must be positive" in capsys.readouterr().err


def test_watch_without_a_display_says_so_and_saves_the_run(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    out = tmp_path / "r"
    args = ["run", "collision", "--steps", "60", "--no-plots", "--watch", "--out", str(out)]
    assert cli.main(args) == 0
    err = capsys.readouterr().err
    assert "--watch: no window can open here" in err
    assert (out / "metrics.parquet").exists()


def test_human_render_mode_draws_the_live_view() -> None:
    env = rrl.CarEnv("lab", render_mode="human")
    env.reset(seed=3)
    view = env._live
    assert view is not None and view.n_steps == 0
    info: dict[str, object] = {}
    for t in range(120):
        _, _, _, _, info = env.step(t % 3)
    assert view.n_steps == 120 and len(view.curve_steps) == 1
    corners = view.car_patch.get_xy()[:4]
    np.testing.assert_allclose(corners.mean(axis=0), np.asarray(info["pose"])[:2], atol=1e-5)
    assert view.title_text.get_text() == "rrl: lab: step 120"
    env.close()


def test_the_block_under_way_is_drawn_open(run_250: rrl.Run) -> None:
    view = _view(run_250)
    for rec in live.records(run_250.metrics.head(130)):
        view.update(rec)
    xs, ys = view.reward_partial.get_data()
    assert list(xs) == [100, 130]
    assert ys[1] == pytest.approx(run_250.metrics.reward[100:130].mean())
    assert len(view.reward_line.get_data()[0]) == 1


def test_window_display_on_a_headless_backend(run_250: rrl.Run) -> None:
    import matplotlib.pyplot as plt

    before = len(plt.get_fignums())
    window = live.WindowDisplay("test")
    view = _view(run_250)
    assert live.play(view, live.records(run_250.metrics.head(3)), window, speed=1000.0) == 3
    assert len(plt.get_fignums()) == before + 1 and window.is_open
    window.close()
    assert len(plt.get_fignums()) == before and not window.is_open


def test_a_real_window_under_xvfb(tmp_path: Path) -> None:
    """The window backend on a real (virtual) X display, when Xvfb and Tk are here."""
    import os
    import shutil
    import subprocess
    import sys
    import time

    pytest.importorskip("tkinter")
    xvfb = shutil.which("Xvfb")
    if xvfb is None:
        pytest.skip("no Xvfb")
    if Path("/tmp/.X11-unix/X93").exists():
        pytest.skip("display :93 is taken")
    server = subprocess.Popen([xvfb, ":93", "-screen", "0", "1280x800x24"])
    try:
        for _ in range(100):  # the server is up when its socket is
            if Path("/tmp/.X11-unix/X93").exists():
                break
            time.sleep(0.05)
        code = (
            "import rrl\n"
            "from rrl import live\n"
            "assert live.display_problem() is None, live.display_problem()\n"
            "r = rrl.run('collision', seed=1, steps=40)\n"
            "d = live.auto_display('t')\n"
            "assert isinstance(d, live.WindowDisplay)\n"
            "view = live.watch(r, speed=200, display=d, hold=False)\n"
            "assert d.is_open and view.n_steps == 40\n"
            "import matplotlib.pyplot as plt\n"
            "plt.close('all')\n"
            "assert not d.is_open\n"
            "print('ok')\n"
        )
        env = {**os.environ, "DISPLAY": ":93", "MPLBACKEND": "TkAgg"}
        out = subprocess.run(
            [sys.executable, "-c", code], env=env, capture_output=True, text=True, timeout=120
        )
        assert out.stdout.strip() == "ok", out.stderr
    finally:
        server.terminate()
        server.wait(timeout=10)
