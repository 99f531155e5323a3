"""The experiment config model: what a run is, validated before anything runs.

An experiment is arena + car/sensor config + coding + network parameters + teacher +
number of steps + seed. Every field has its unit and default (the top-level ones
below, those of the ``[arena]``, ``[car]``, ``[network]`` and ``[teacher]`` tables in
:mod:`rrl.experiment.sections`), and the defaults are the paper's. The model checks
field by field (pydantic, then the Rust core's own checks) before a world or a network
is made, so that a wrong config fails here, naming the field and the allowed values,
and not midway through a run.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from pydantic import BaseModel, Field, model_validator

from .. import _rrl
from ..config import DEFAULT_PRESET, PRESETS
from ..errors import InvalidConfig
from ..suggest import check_arena, did_you_mean, unknown
from .sections import (
    ArenaSpec,
    CarSpec,
    DemonstrationSpec,
    NetworkSpec,
    StrictModel,
    TeacherSpec,
)

__all__ = ["ExperimentConfig", "check_key"]


class ExperimentConfig(StrictModel):
    """A whole experiment. Build one from a TOML file with :func:`load_config`."""

    name: str = "experiment"
    """A label for the run directory and reports."""
    preset: str = DEFAULT_PRESET
    """Network parameters to start from (``rrl.PRESETS``): ``robust`` (the default),
    ``paper`` (Appendix D) or ``fast-predictor``; fields set in ``[network]`` win over
    the preset."""
    steps: int = Field(2000, ge=1, le=10**8)
    """Control steps to run."""
    seed: int = Field(0, ge=0, lt=2**64)
    """Seeds the network, the world (start pose, sonar noise) and nothing else."""
    episode_steps: int | None = Field(None, ge=1)
    """Put the car back at a start every this many steps (and reset the traces);
    unset learns continuously, as the paper does."""
    record_g: bool = False
    """Keep the feature activity G of every step (for the activity raster)."""
    arena: ArenaSpec = ArenaSpec()
    car: CarSpec = CarSpec()
    network: NetworkSpec = NetworkSpec()
    teacher: TeacherSpec = TeacherSpec()
    demonstration: DemonstrationSpec | None = None
    """``[demonstration]``: the first steps driven by a demonstrator (MODEL.md §1.3);
    unset, the network drives from the first step. Left out of :meth:`to_dict` when
    unset, so that configs without it keep their hash."""
    grid: dict[str, list[Any]] = Field(default_factory=dict)
    """Default parameter grid for ``rrl sweep`` (``"network.alpha" = [0.05, 0.1]``)."""
    base_dir: str | None = None
    """Folder that relative arena paths are resolved against (set by the loader)."""

    @model_validator(mode="before")
    @classmethod
    def _fill_from_preset(cls, data: Any) -> Any:
        if not isinstance(data, dict):
            return data
        name = data.get("preset", DEFAULT_PRESET)
        if name not in PRESETS:
            raise ValueError(unknown("preset", name, PRESETS, known_label="presets"))
        network = dict(data.get("network") or {})
        for key, value in PRESETS[name].changes.items():
            network.setdefault(key, value)
        return {**data, "network": network}

    @model_validator(mode="after")
    def _check_with_the_core(self) -> ExperimentConfig:
        _rrl.validate_car_config(**self.car.keywords())
        _rrl.validate_config(n_inputs=self.n_inputs, **self.network.model_dump())
        for key in self.grid:
            check_key(key)
        if self.record_g and self.steps * self.network.model_dump()["n_features"] > 1 << 28:
            raise ValueError("record_g keeps steps * n_features values: at most 2^28")
        if self.teacher.python is not None and self.teacher.stages is not None:
            raise ValueError("teacher.python and teacher.stages cannot be combined")
        if self.demonstration is not None and self.demonstration.steps > self.steps:
            raise ValueError(
                f"demonstration.steps = {self.demonstration.steps} is more than the "
                f"run's steps = {self.steps}"
            )
        return self

    @property
    def n_inputs(self) -> int:
        """Inputs of the network: 2 bumpers + 5 sonars x units_per_sonar."""
        return 2 + 5 * self.car.units_per_sonar

    def network_keywords(self) -> dict[str, Any]:
        """Keywords of ``rrl.Network`` (sizes included)."""
        return {"n_inputs": self.n_inputs, "n_actions": 6, **self.network.model_dump()}

    def arena_spec(self) -> str | _rrl.Arena:
        """The arena as ``rrl.World`` takes it: a name, a path, a random arena or a
        family's draw."""
        if self.arena.random_seed is not None:
            return _rrl.Arena.random(self.arena.random_seed)
        if self.arena.family is not None and self.arena.seed is not None:
            return _rrl.Arena.family(self.arena.family, self.arena.seed)
        name = self.arena.name
        if name in _rrl.Arena.names():
            return name
        path = Path(name)
        if not path.is_absolute() and self.base_dir is not None:
            path = Path(self.base_dir) / path
        if not path.exists() and "/" not in name and not name.endswith(".toml"):
            return str(check_arena(name))  # a misspelt shipped name: named as one
        return str(check_arena(str(path)))

    def to_dict(self) -> dict[str, Any]:
        """The resolved configuration as plain data (JSON-safe)."""
        out = self.model_dump(mode="json")
        if out.get("demonstration") is None:
            out.pop("demonstration", None)
        return out

    def to_json(self) -> str:
        """The resolved configuration as JSON."""
        return json.dumps(self.to_dict(), indent=2, sort_keys=True)


def check_key(key: str) -> None:
    """Raise ``InvalidConfig`` unless ``key`` (``section.field`` or a top-level field)
    names a field of the experiment config, listing the known ones."""
    section, _, field = key.partition(".")
    models: dict[str, type[BaseModel]] = {
        "car": CarSpec,
        "network": NetworkSpec,
        "arena": ArenaSpec,
        "teacher": TeacherSpec,
        "demonstration": DemonstrationSpec,
    }
    top = sorted(ExperimentConfig.model_fields)
    if not field:
        if section not in top:
            raise InvalidConfig(unknown("field", key, top, known_label="top-level fields"))
        return
    if section not in models:
        raise InvalidConfig(unknown("section", section, sorted(models), known_label="sections"))
    known = sorted(models[section].model_fields)
    if field not in known:
        hint = did_you_mean(field, known)
        raise InvalidConfig(
            f"unknown field `{key}`"
            + (f"; {hint}" if hint else "")
            + f"; `{section}` has: {', '.join(known)}"
        )
