"""``rrl.CarEnv``: the simulated car as a Gymnasium environment (``rrl/CarSonar-v0``).

A thin Python class over :class:`rrl.World`: the physics, the sensor coding and the
teacher's reinforcement (MODEL.md §4) all run in Rust. One step holds one of MODEL.md
§3's six actions for one control step. The env never ends an episode itself: the
registered ``TimeLimit`` (``max_episode_steps=2000``) truncates it, so that there is one
place that does, as Gymnasium expects.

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

from typing import Any, SupportsFloat

import gymnasium as gym
import numpy as np
import numpy.typing as npt
from gymnasium import spaces
from gymnasium.envs.registration import EnvSpec

from .._rrl import N_ACTIONS, Arena, StepOutcome, Teacher, World, render
from ..errors import InvalidConfig
from ..suggest import check_arena, check_keywords, check_teacher
from .common import (
    ENV_ID,
    ArenaSpec,
    Obs,
    TeacherSpec,
    Window,
    check_obs_mode,
    check_render_mode,
    observation_space,
    render_modes,
)

__all__ = ["CarEnv", "make_car_env"]

OWN_KEYWORDS = ("arena", "obs_mode", "teacher", "render_mode", "render_size", "max_episode_steps")
"""``CarEnv``'s own keywords (beside the car's, :func:`rrl.car_config_names`), which a
misspelt keyword is matched against too; ``max_episode_steps`` is ``gym.make``'s."""


class CarEnv(gym.Env[Obs, np.int64]):
    """The paper's car in an arena, as a Gymnasium env.

    ## Description

    A car with two bumpers and five sonars (left, forward, right, up, rear) drives in
    an arena; a teacher (MODEL.md §4) rewards or punishes each move. The task is the
    paper's: learn online, without episodes, to avoid collisions (or to explore).

    ## Action Space

    ``Discrete(6)``: MODEL.md §3's actions, ``rrl.ACTIONS``: 0 LF, 1 SF, 2 RF (left,
    straight, right, forward), 3 LR, 4 SR, 5 RR (the same in reverse). Each is held
    for one control step. Anything else raises :class:`rrl.InvalidAction`.

    ## Observation Space

    ``obs_mode="coded"`` (the default): MODEL.md §2's input vector, a float32 ``Box``
    in [0, 1] of length ``2 + 5 * units_per_sonar`` (22 by default): the two bumpers,
    then each sonar's range coded over ``units_per_sonar`` units. ``"raw"``: float32
    ``bumper_front, bumper_rear`` (0/1), then the five sonar ranges in metres.

    ## Rewards

    The teacher's reinforcement R for the move and the reading after it (policy 3B by
    default; MODEL.md §4 gives each policy's values).

    ## Starting State

    A start pose of the arena, drawn by the Rust world's generator. ``reset(seed=s)``
    re-seeds the world, so the same seed gives the same trajectory bit for bit;
    ``reset()`` continues the world's own generator (the first unseeded reset seeds it
    from ``np_random``).

    ## Episode End

    A hit never ends an episode: ``terminated`` is always False, and ``CarEnv`` itself
    never truncates. ``gym.make("rrl/CarSonar-v0")`` wraps it in Gymnasium's
    ``TimeLimit``, which truncates after ``max_episode_steps`` (2000 as registered;
    ``gym.make(..., max_episode_steps=n)`` to change it). A ``CarEnv`` made directly
    runs until you stop (wrap it in ``gymnasium.wrappers.TimeLimit`` for episodes).

    ## Arguments

    Args:
        arena: an :class:`rrl.Arena` (for example a family's draw,
            ``rrl.arenas.family("maze", seed=3)``), a shipped arena's name
            (``Arena.names()``: ``room``, ``lab``, ``corridor``, ``clutter``) or a path
            to an arena TOML file.
        obs_mode: ``"coded"`` or ``"raw"`` (see Observation Space).
        teacher: the reinforcement policy giving the reward (MODEL.md §4): a shipped name
            (``policy3b``, the default; ``policy1``, ``policy2``, ``policy3a``,
            ``exploration``; also ``1``, ``2``, ``3A``, ``3B``), TOML text with
            ``[[rules]]``, a path to such a file, or an :class:`rrl.Teacher`.
        render_mode: ``None``, ``"rgb_array"`` or ``"human"`` (needs matplotlib): the
            live view of :mod:`rrl.live` (the car, its sonar cones and echoes, the
            bumpers lit when pressed, the trail, and the learning curve of the rewards
            so far), drawn each step and shown in a window when there is one.
        render_size: ``(width, height)`` of ``rgb_array`` frames in pixels (the live view
            of ``human`` has its own size).
        **config: the car, sensor and coding keywords of :func:`rrl.car_config_names`
            (``speed`` m/s, ``steering_deg``, ``sonar_cone_deg``, ``sonar_noise`` m,
            ``sonar_dropout``, ``d_max`` m, ``units_per_sonar``, ``sonars={...}``, ...).
            An unknown keyword raises :class:`rrl.InvalidConfig` naming it.

    ``info`` carries ``pose`` (float32 x, y in m, heading in rad), ``bumper_front``,
    ``bumper_rear``, ``hit`` (bool), ``sonar`` (float32 ranges, m) and
    ``distance_moved`` (m).

    ## Version History

    - v0: the car, sensors and teachers of MODEL.md §2-4.
    """

    metadata: dict[str, Any] = {"render_modes": render_modes(), "render_fps": 4}  # noqa: RUF012

    def __init__(
        self,
        arena: ArenaSpec = "room",
        *,
        obs_mode: str = "coded",
        teacher: TeacherSpec = "policy3b",
        render_mode: str | None = None,
        render_size: tuple[int, int] = (480, 320),
        **config: Any,
    ) -> None:
        if "max_episode_steps" in config:
            raise InvalidConfig(
                "CarEnv does not truncate episodes: pass max_episode_steps to gym.make "
                "(rrl/CarSonar-v0 registers 2000), or wrap the env in "
                "gymnasium.wrappers.TimeLimit"
            )
        check_keywords(config, OWN_KEYWORDS)
        check_obs_mode(obs_mode)
        check_render_mode(render_mode, self.metadata["render_modes"])
        self.world = World(check_arena(arena), 0, **config)
        self.teacher = Teacher.load(check_teacher(teacher))
        self.obs_mode = obs_mode
        self.render_mode = render_mode
        self.render_size = render_size
        self.action_space = spaces.Discrete(N_ACTIONS)
        self.observation_space = observation_space(self.world, obs_mode)
        self._world_seeded = False
        self._window: Window | None = None
        self._live: Any = None  # rrl.live.LiveView of render_mode="human", made on first use
        # How to rebuild this env (gym.make replaces it with the registered spec).
        kwargs = {
            "arena": arena,
            "obs_mode": obs_mode,
            "teacher": teacher,
            "render_mode": render_mode,
            "render_size": render_size,
            **config,
        }
        self.spec = EnvSpec(ENV_ID, entry_point="rrl.envs:CarEnv", kwargs=kwargs)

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
        if self.render_mode == "human":
            reading = self.world.reading
            view = self._live_view()
            view.reset_trail()
            view.show_pose(
                *self.world.pose, reading.sonar, reading.bumper_front, reading.bumper_rear
            )
            self.render()
        return self._observe(), self._info(None)

    def step(self, action: Any) -> tuple[Obs, SupportsFloat, bool, bool, dict[str, Any]]:
        """Hold ``action`` (0 LF, 1 SF, 2 RF, 3 LR, 4 SR, 5 RR) for one control step;
        the reward is the teacher's R for it. Raises ``InvalidAction`` otherwise."""
        outcome = self.world.step(action)
        reward = self.teacher.reinforcement(int(action), outcome.reading)
        if self.render_mode == "human":
            self._record(int(action), outcome, float(reward))
            self.render()
        return self._observe(), reward, False, False, self._info(outcome)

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
        if self.render_mode == "rgb_array":
            return render(self.world, width, height)
        frame = self._live_view().frame()
        if self._window is None:
            self._window = Window(f"rrl: {self.world.arena.name}")
        self._window.show(frame, self.metadata["render_fps"])
        return None

    def _live_view(self) -> Any:
        if self._live is None:
            from ..live import LiveView

            self._live = LiveView(
                self.world.arena, self.world.config, title=f"rrl: {self.world.arena.name}"
            )
        return self._live

    def _record(self, action: int, outcome: StepOutcome, reward: float) -> None:
        from ..live import StepRecord

        view = self._live_view()
        x, y, heading = outcome.pose
        reading = outcome.reading
        view.update(
            StepRecord(
                step=view.n_steps,
                x=x,
                y=y,
                heading=heading,
                sonar=tuple(reading.sonar),
                bumper_front=reading.bumper_front,
                bumper_rear=reading.bumper_rear,
                hit=reading.hit,
                reward=reward,
                action=action,
            )
        )

    def close(self) -> None:
        """Close the window, if one is open."""
        if self._window is not None:
            self._window.close()
            self._window = None


def make_car_env(**kwargs: Any) -> CarEnv:
    """The entry point of ``rrl/CarSonar-v0``: a :class:`CarEnv` of ``kwargs``. A
    function, not the class, so that ``gym.make`` leaves an unknown ``render_mode`` to
    :class:`CarEnv`'s check (an :class:`rrl.InvalidConfig` naming it) instead of
    warning first."""
    return CarEnv(**kwargs)
