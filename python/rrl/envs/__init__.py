"""The simulated car as Gymnasium environments: :class:`CarEnv` (one car,
``rrl/CarSonar-v0``) and :class:`CarVectorEnv` (N cars stepped in one Rust call, the
id's ``vector_entry_point``). Both are thin Python over the Rust world; :mod:`.common`
holds what they share (spaces, argument checks).
"""

from __future__ import annotations

from .car import CarEnv, make_car_env
from .common import ENV_ID, OBS_MODES
from .vector import CarVectorEnv

__all__ = ["ENV_ID", "OBS_MODES", "CarEnv", "CarVectorEnv", "make_car_env"]
