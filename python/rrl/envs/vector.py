"""``rrl.CarVectorEnv``: N cars stepped in Rust in one call (a native Gymnasium vector env).

Each call to :meth:`CarVectorEnv.step` steps every car in one Rust call with the GIL
released (:class:`rrl.VecWorld`), then codes the readings and applies the teacher,
also in Rust. Car ``i`` runs exactly as ``CarEnv`` reset with ``seed + i``: the batch
equals a ``SyncVectorEnv`` of ``CarEnv`` seeded alike.

>>> import gymnasium as gym
>>> import rrl
>>> envs = gym.make_vec("rrl/CarSonar-v0", num_envs=4, vectorization_mode="vector_entry_point")
>>> obs, info = envs.reset(seed=0)
>>> obs.shape
(4, 22)
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
import numpy.typing as npt
from gymnasium import spaces
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from .._rrl import N_ACTIONS, N_RAW, Teacher, VecWorld, render
from ..suggest import check_arena, check_keywords, check_teacher
from .common import (
    ArenaSpec,
    Obs,
    TeacherSpec,
    check_max_episode_steps,
    check_obs_mode,
    check_render_mode,
    observation_space,
)

__all__ = ["CarVectorEnv"]

OWN_KEYWORDS = (
    "num_envs",
    "arena",
    "obs_mode",
    "teacher",
    "max_episode_steps",
    "render_mode",
    "render_size",
)
"""``CarVectorEnv``'s own keywords, beside the car's (:func:`rrl.car_config_names`)."""

INFO_KEYS = ("pose", "bumper_front", "bumper_rear", "hit", "sonar", "distance_moved")


class CarVectorEnv(VectorEnv[Obs, npt.NDArray[np.int64], npt.NDArray[Any]]):
    """``num_envs`` cars on one arena and config, stepped together in Rust.

    ## Description

    :class:`rrl.CarEnv`'s task for ``num_envs`` cars at once; car ``i`` runs exactly
    as a ``CarEnv`` reset with ``seed + i``.

    ## Action Space

    ``MultiDiscrete`` of ``num_envs`` times ``CarEnv``'s ``Discrete(6)``.

    ## Observation Space

    ``CarEnv``'s, batched: float32 ``(num_envs, n)``.

    ## Rewards

    Each car's teacher reinforcement, as ``CarEnv``'s; 0 on a car's autoreset step.

    ## Starting State

    ``reset(seed=s)`` seeds car ``i`` with ``s + i`` (or takes a list of seeds);
    ``options={"reset_mask": mask}`` resets only the masked cars.

    ## Episode End

    ``terminated`` is always False. A vector env has no ``TimeLimit`` wrapper, so this
    one truncates each car itself after ``max_episode_steps`` (2000 by default, as the
    registration's; ``None``: never). Autoreset: ``AutoresetMode.NEXT_STEP``
    (``metadata["autoreset_mode"]``), as in Gymnasium 1.x: the step after a car's
    episode ends resets that car and returns its first observation with reward 0 and
    both flags False, ignoring its action.

    ## Arguments

    ``num_envs``, ``max_episode_steps``, and :class:`rrl.CarEnv`'s arguments
    (``arena``, ``obs_mode``, ``teacher``, ``render_mode`` (``rgb_array`` only),
    ``render_size`` and the car/sensor keywords). ``info`` holds arrays over the cars
    (``pose`` (N, 3), ``bumper_front``, ``bumper_rear``, ``hit``, ``sonar`` (N, 5),
    ``distance_moved``) with their ``_key`` masks.
    """

    metadata: dict[str, Any] = {  # noqa: RUF012 (Gymnasium declares it per instance)
        "render_modes": ["rgb_array"],
        "render_fps": 4,
        "autoreset_mode": AutoresetMode.NEXT_STEP,
    }

    def __init__(
        self,
        num_envs: int = 1,
        arena: ArenaSpec = "room",
        *,
        obs_mode: str = "coded",
        teacher: TeacherSpec = "policy3b",
        max_episode_steps: int | None = 2000,
        render_mode: str | None = None,
        render_size: tuple[int, int] = (480, 320),
        **config: Any,
    ) -> None:
        check_keywords(config, OWN_KEYWORDS)
        check_obs_mode(obs_mode)
        check_render_mode(render_mode, self.metadata["render_modes"])
        check_max_episode_steps(max_episode_steps)
        self.worlds = VecWorld(num_envs, check_arena(arena), 0, **config)
        self.teacher = Teacher.load(check_teacher(teacher))
        self.num_envs = num_envs
        self.obs_mode = obs_mode
        self.max_episode_steps = max_episode_steps
        self.render_mode = render_mode
        self.render_size = render_size
        self.single_action_space = spaces.Discrete(N_ACTIONS)
        self.action_space = batch_space(self.single_action_space, num_envs)
        self.single_observation_space = observation_space(self.worlds.world(0), obs_mode)
        self.observation_space = batch_space(self.single_observation_space, num_envs)
        self._width = self.worlds.n_inputs if obs_mode == "coded" else N_RAW
        self._steps = np.zeros(num_envs, dtype=np.int64)
        self._autoreset = np.zeros(num_envs, dtype=np.bool_)
        self._world_seeded = False
        # Every car reports every info key: one shared, read-only `_key` mask.
        self._all = np.ones(num_envs, dtype=np.bool_)
        self._all.flags.writeable = False

    def _observe(self) -> Obs:
        obs = np.empty((self.num_envs, self._width), dtype=np.float32)
        if self.obs_mode == "coded":
            self.worlds.encode(obs)
        else:
            self.worlds.read_raw(obs)
        return obs

    def _info(self) -> dict[str, Any]:
        info: dict[str, Any] = self.worlds.info()
        info.update({f"_{key}": self._all for key in INFO_KEYS})
        return info

    def reset(
        self,
        *,
        seed: int | Sequence[int | None] | None = None,
        options: dict[str, Any] | None = None,
    ) -> tuple[Obs, dict[str, Any]]:
        """Reset the cars (all, or ``options["reset_mask"]``'s)."""
        first = seed if isinstance(seed, int) or seed is None else None
        super().reset(seed=first)
        mask = np.ones(self.num_envs, dtype=np.bool_)
        if options is not None and "reset_mask" in options:
            mask = np.asarray(options["reset_mask"], dtype=np.bool_)
            if mask.shape != (self.num_envs,):
                from ..errors import ShapeMismatch

                raise ShapeMismatch(
                    f"`reset_mask` must have shape ({self.num_envs},), got {mask.shape}"
                )
        if seed is None and not self._world_seeded:
            seed = int(self.np_random.integers(2**63))
        if isinstance(seed, int):
            seeds: list[int | None] = [(seed + i) % 2**64 for i in range(self.num_envs)]
        elif seed is None:
            seeds = [None] * self.num_envs
        else:
            seeds = list(seed)
            if len(seeds) != self.num_envs:
                from ..errors import ShapeMismatch

                raise ShapeMismatch(f"expected {self.num_envs} seeds, got {len(seeds)}")
        for i in np.flatnonzero(mask):
            s = seeds[i]
            self.worlds.reset_world(int(i), None if s is None else s % 2**64)
        self._world_seeded = True
        self._steps[mask] = 0
        self._autoreset[mask] = False
        return self._observe(), self._info()

    def step(
        self, actions: npt.ArrayLike
    ) -> tuple[Obs, npt.NDArray[Any], npt.NDArray[Any], npt.NDArray[Any], dict[str, Any]]:
        """Step every car (``InvalidAction`` for an action outside 0..6)."""
        actions = np.asarray(actions)
        active = ~self._autoreset
        rewards = np.zeros(self.num_envs, dtype=np.float64)
        # The cars whose episode ended are reset in the same call, after every argument
        # is checked: a refused step resets nothing, so a retry does not reset twice.
        reset = self._autoreset.tolist()
        self.worlds.step(actions, active.tolist(), self.teacher, rewards, reset=reset)
        self._steps = np.where(active, self._steps + 1, 0)
        terminations = np.zeros(self.num_envs, dtype=np.bool_)
        if self.max_episode_steps is None:
            truncations = np.zeros(self.num_envs, dtype=np.bool_)
        else:
            truncations = active & (self._steps >= self.max_episode_steps)
        self._autoreset = terminations | truncations
        return self._observe(), rewards, terminations, truncations, self._info()

    def render(self) -> tuple[npt.NDArray[np.uint8], ...] | None:
        """``rgb_array``: one (height, width, 3) uint8 frame per car."""
        if self.render_mode is None:
            return None
        width, height = self.render_size
        return tuple(render(self.worlds, width, height, i) for i in range(self.num_envs))
