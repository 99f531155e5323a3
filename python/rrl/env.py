"""``rrl.CarEnv``: the simulated car as a Gymnasium environment (``rrl/CarSonar-v0``).

A thin Python class over :class:`rrl.World`: the physics, the sensor coding and the
teacher's reinforcement (MODEL.md §4) all run in Rust. One step holds one of MODEL.md §3's six
actions for one control step.

>>> import gymnasium as gym
>>> import rrl
>>> env = gym.make("rrl/CarSonar-v0", arena="lab", speed=0.4)
>>> obs, info = env.reset(seed=1)
>>> obs.shape, obs.dtype.name
((22,), 'float32')
>>> obs, reward, terminated, truncated, info = env.step(1)   # straight forward
>>> reward in (0.8, -1.0), terminated
(True, False)
"""

from __future__ import annotations

import importlib.util
import os
from typing import Any, SupportsFloat, cast

import gymnasium as gym
import numpy as np
import numpy.typing as npt
from gymnasium import spaces
from gymnasium.envs.registration import EnvSpec
from gymnasium.error import DependencyNotInstalled

from ._rrl import N_ACTIONS, N_RAW, Arena, StepOutcome, Teacher, World, render

__all__ = ["ENV_ID", "OBS_MODES", "CarEnv", "make_car_env"]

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
        from .errors import InvalidConfig

        raise InvalidConfig(
            f"invalid keyword `obs_mode`: expected one of {', '.join(OBS_MODES)}, got {obs_mode!r}"
        )


def check_max_episode_steps(max_episode_steps: int | None) -> None:
    """Raise ``InvalidConfig`` unless ``max_episode_steps`` is None or at least 1."""
    if max_episode_steps is not None and max_episode_steps < 1:
        from .errors import InvalidConfig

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
    from .errors import InvalidConfig

    raise InvalidConfig(
        f"invalid keyword `render_mode`: expected None or one of {', '.join(modes)}, "
        f"got {render_mode!r}"
    )


class _Window:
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


class CarEnv(gym.Env[Obs, np.int64]):
    """The paper's car in an arena, as a Gymnasium env.

    Args:
        arena: an :class:`rrl.Arena` (for example a family's draw,
            ``rrl.arenas.family("maze", seed=3)``), a shipped arena's name
            (``Arena.names()``: ``room``, ``lab``, ``corridor``, ``clutter``) or a path
            to an arena TOML file.
        obs_mode: ``"coded"`` (default; MODEL.md §2's input vector, float32 in [0, 1],
            length ``2 + 5 * units_per_sonar``) or ``"raw"`` (float32 ``bumper_front,
            bumper_rear`` (0/1), then the five sonar ranges in metres).
        teacher: the reinforcement policy giving the reward (MODEL.md §4): a shipped name
            (``policy3b``, the default; ``policy1``, ``policy2``, ``policy3a``,
            ``exploration``; also ``1``, ``2``, ``3A``, ``3B``), TOML text with
            ``[[rules]]``, a path to such a file, or an :class:`rrl.Teacher`.
        max_episode_steps: truncate after this many steps (default 2000; ``None``:
            never). A hit never ends an episode: ``terminated`` is always False.
        render_mode: ``None``, ``"rgb_array"`` or ``"human"`` (needs matplotlib).
        render_size: ``(width, height)`` of rendered frames in pixels.
        **config: the car, sensor and coding keywords of :func:`rrl.car_config_names`
            (``speed`` m/s, ``steering_deg``, ``sonar_cone_deg``, ``sonar_noise`` m,
            ``sonar_dropout``, ``d_max`` m, ``units_per_sonar``, ``sonars={...}``, ...).
            An unknown keyword raises :class:`rrl.InvalidConfig` naming it.

    ``info`` carries ``pose`` (float32 x, y in m, heading in rad), ``bumper_front``,
    ``bumper_rear``, ``hit`` (bool), ``sonar`` (float32 ranges, m) and
    ``distance_moved`` (m). ``reset(seed=s)`` re-seeds the Rust world, so the same
    seed gives the same trajectory bit for bit; ``reset()`` continues the world's own
    generator (the first unseeded reset seeds it from ``np_random``).
    """

    metadata: dict[str, Any] = {"render_modes": render_modes(), "render_fps": 4}  # noqa: RUF012

    def __init__(
        self,
        arena: ArenaSpec = "room",
        *,
        obs_mode: str = "coded",
        teacher: TeacherSpec = "policy3b",
        max_episode_steps: int | None = 2000,
        render_mode: str | None = None,
        render_size: tuple[int, int] = (480, 320),
        **config: Any,
    ) -> None:
        check_obs_mode(obs_mode)
        check_render_mode(render_mode, self.metadata["render_modes"])
        check_max_episode_steps(max_episode_steps)
        self.world = World(arena, 0, **config)
        self.teacher = Teacher.load(teacher)
        self.obs_mode = obs_mode
        self.max_episode_steps = max_episode_steps
        self.render_mode = render_mode
        self.render_size = render_size
        self.action_space = spaces.Discrete(N_ACTIONS)
        self.observation_space = observation_space(self.world, obs_mode)
        self._steps = 0
        self._world_seeded = False
        self._window: _Window | None = None
        # How to rebuild this env (gym.make replaces it with the registered spec).
        kwargs = {
            "arena": arena,
            "obs_mode": obs_mode,
            "teacher": teacher,
            "max_episode_steps": max_episode_steps,
            "render_mode": render_mode,
            "render_size": render_size,
            **config,
        }
        self.spec = EnvSpec(ENV_ID, entry_point="rrl.env:CarEnv", kwargs=kwargs)

    @property
    def arena(self) -> Arena:
        """The arena."""
        return self.world.arena

    def _observe(self) -> Obs:
        return self.world.encode() if self.obs_mode == "coded" else self.world.read_raw()

    def _info(self, outcome: StepOutcome | None) -> dict[str, Any]:
        if outcome is None:
            reading, pose, moved = self.world.reading, self.world.pose, 0.0
        else:
            reading, pose, moved = outcome.reading, outcome.pose, outcome.distance_moved
        return {
            "pose": np.array(pose, dtype=np.float32),
            "bumper_front": reading.bumper_front,
            "bumper_rear": reading.bumper_rear,
            "hit": reading.hit,
            "sonar": np.array(reading.sonar, dtype=np.float32),
            "distance_moved": float(moved),
        }

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[Obs, dict[str, Any]]:
        """Put the car at a start of the arena. ``options`` is not used."""
        super().reset(seed=seed)
        if seed is not None:
            self.world.reset(seed % 2**64)
        elif not self._world_seeded:
            self.world.reset(int(self.np_random.integers(2**63)))
        else:
            self.world.reset()
        self._world_seeded = True
        self._steps = 0
        if self.render_mode == "human":
            self.render()
        return self._observe(), self._info(None)

    def step(self, action: Any) -> tuple[Obs, SupportsFloat, bool, bool, dict[str, Any]]:
        """Hold ``action`` (0 LF, 1 SF, 2 RF, 3 LR, 4 SR, 5 RR) for one control step;
        the reward is the teacher's R for it. Raises ``InvalidAction`` otherwise."""
        outcome = self.world.step(action)
        reward = self.teacher.reinforcement(int(action), outcome.reading)
        self._steps += 1
        truncated = self.max_episode_steps is not None and self._steps >= self.max_episode_steps
        if self.render_mode == "human":
            self.render()
        return self._observe(), reward, False, truncated, self._info(outcome)

    def render(self) -> npt.NDArray[np.uint8] | None:
        """``rgb_array``: the frame, (height, width, 3) uint8; ``human``: draw it in a
        matplotlib window and return None."""
        if self.render_mode is None:
            gym.logger.warn(
                "render() called without a render_mode; "
                'pass render_mode="rgb_array" or "human" to CarEnv / gym.make'
            )
            return None
        width, height = self.render_size
        frame = render(self.world, width, height)
        if self.render_mode == "rgb_array":
            return frame
        if self._window is None:
            self._window = _Window(f"rrl: {self.world.arena.name}")
        self._window.show(frame, self.metadata["render_fps"])
        return None

    def close(self) -> None:
        """Close the window, if one is open."""
        if self._window is not None:
            self._window.close()
            self._window = None


def make_car_env(**kwargs: Any) -> CarEnv:
    """The entry point of ``rrl/CarSonar-v0``: a :class:`CarEnv` whose episode length
    is left to ``gym.make``'s ``TimeLimit`` (registered ``max_episode_steps=2000``)."""
    kwargs.setdefault("max_episode_steps", None)
    return CarEnv(**kwargs)
