"""What the single and the vector car envs share: ids, observation modes and spaces,
argument checks, and the matplotlib window of ``render_mode="human"``.

Both envs check their keyword arguments here, so that a wrong one raises the same
:class:`rrl.InvalidConfig` naming it whichever env is made.
"""

from __future__ import annotations

import importlib.util
import os
from typing import Any, cast

import numpy as np
import numpy.typing as npt
from gymnasium import spaces
from gymnasium.error import DependencyNotInstalled

from .._rrl import N_RAW, Arena, Teacher, World
from ..errors import InvalidConfig

__all__ = [
    "ENV_ID",
    "OBS_MODES",
    "ArenaSpec",
    "Obs",
    "TeacherSpec",
    "Window",
    "check_max_episode_steps",
    "check_obs_mode",
    "check_render_mode",
    "observation_space",
    "render_modes",
]

ENV_ID = "rrl/CarSonar-v0"
"""The Gymnasium id of :class:`CarEnv` (``vector_entry_point``: ``CarVectorEnv``)."""

OBS_MODES: tuple[str, ...] = ("coded", "raw")
"""``coded``: MODEL.md §2's input vector in [0, 1]; ``raw``: bumpers (0/1) then the five
sonar ranges (m), left, forward, right, up, rear."""

ArenaSpec = Arena | str | os.PathLike[str]
TeacherSpec = Teacher | str | os.PathLike[str]
Obs = npt.NDArray[np.float32]


def render_modes() -> list[str]:
    """``rgb_array`` always; ``human`` when matplotlib is importable."""
    if importlib.util.find_spec("matplotlib") is None:
        return ["rgb_array"]
    return ["human", "rgb_array"]


def observation_space(world: World, obs_mode: str) -> spaces.Space[Obs]:
    """The single-car observation space of ``obs_mode`` for ``world``'s config: a
    float32 ``Box``, [0, 1] when coded; bumpers [0, 1] and ranges [0, d_max] when raw."""
    if obs_mode == "coded":
        box = spaces.Box(0.0, 1.0, shape=(world.n_inputs,), dtype=np.float32)
    else:
        high = np.ones(N_RAW, dtype=np.float32)
        high[2:] = [s["d_max"] for s in world.config["sonars"]]
        box = spaces.Box(np.zeros(N_RAW, dtype=np.float32), high, dtype=np.float32)
    return cast("spaces.Space[Obs]", box)


def check_obs_mode(obs_mode: str) -> None:
    """Raise ``InvalidConfig`` naming ``obs_mode`` unless it is one of ``OBS_MODES``."""
    if obs_mode not in OBS_MODES:
        raise InvalidConfig(
            f"invalid keyword `obs_mode`: expected one of {', '.join(OBS_MODES)}, got {obs_mode!r}"
        )


def check_max_episode_steps(max_episode_steps: int | None) -> None:
    """Raise ``InvalidConfig`` unless ``max_episode_steps`` is None or at least 1."""
    if max_episode_steps is not None and max_episode_steps < 1:
        raise InvalidConfig(
            f"invalid keyword `max_episode_steps`: must be >= 1 or None, got {max_episode_steps}"
        )


def check_render_mode(render_mode: str | None, modes: list[str]) -> None:
    """Raise for an unknown render mode, or for ``human`` without matplotlib."""
    if render_mode is None or render_mode in modes:
        return
    if render_mode == "human":
        raise DependencyNotInstalled(
            'render_mode="human" draws with matplotlib, which is not installed; '
            'run `pip install matplotlib`, or use render_mode="rgb_array"'
        )
    raise InvalidConfig(
        f"invalid keyword `render_mode`: expected None or one of {', '.join(modes)}, "
        f"got {render_mode!r}"
    )


class Window:
    """A matplotlib window showing rgb frames (``render_mode="human"``)."""

    NON_INTERACTIVE = frozenset({"agg", "cairo", "pdf", "pgf", "ps", "svg", "template"})

    def __init__(self, title: str) -> None:
        import matplotlib.pyplot as plt

        self._plt = plt
        self._fig, self._ax = plt.subplots()
        self._ax.set_title(title)
        self._ax.set_axis_off()
        self._image: Any = None
        self._interactive = plt.get_backend().lower() not in self.NON_INTERACTIVE
        if self._interactive:
            plt.ion()
            plt.show(block=False)

    def show(self, frame: npt.NDArray[np.uint8], fps: float) -> None:
        if self._image is None:
            self._image = self._ax.imshow(frame)
        else:
            self._image.set_data(frame)
        self._fig.canvas.draw_idle()
        if self._interactive:
            self._plt.pause(1.0 / fps)

    def close(self) -> None:
        self._plt.close(self._fig)
