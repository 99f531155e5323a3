"""``rrl.env``: where :class:`rrl.CarEnv` used to live, kept importable for code that
names it (``from rrl.env import CarEnv``). The env is :mod:`rrl.envs`."""

from __future__ import annotations

from .envs.car import CarEnv, make_car_env
from .envs.common import ENV_ID, OBS_MODES, Obs

__all__ = ["ENV_ID", "OBS_MODES", "CarEnv", "Obs", "make_car_env"]
