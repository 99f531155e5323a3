"""``rrl.vector``: where :class:`rrl.CarVectorEnv` used to live, kept importable for code
that names it (``from rrl.vector import CarVectorEnv``). The env is :mod:`rrl.envs`."""

from __future__ import annotations

from .envs.vector import CarVectorEnv

__all__ = ["CarVectorEnv"]
