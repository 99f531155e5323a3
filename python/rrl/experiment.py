"""Experiment configuration: what a run is, validated before anything runs.

An experiment is arena + car/sensor config + coding + network parameters + teacher +
number of steps + seed. It is written as a TOML file (``experiments/*.toml``); every
field has its unit and default (the top-level ones below, those of the ``[arena]``,
``[car]``, ``[network]`` and ``[teacher]`` tables in :mod:`rrl.experiment_sections`),
and the defaults are the paper's. A file is
parsed, overrides are applied (``--set network.alpha=0.2``), and the result is checked
field by field (pydantic, then the Rust core's own checks) before a world or a network
is made. Errors name the field and the allowed values.
"""

from __future__ import annotations

import json
import sys
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from pydantic import BaseModel, Field, ValidationError, model_validator

from . import _rrl
from .config import DEFAULT_PRESET, PRESETS, NetworkConfig
from .errors import InvalidConfig
from .experiment_sections import (
    ArenaSpec,
    CarSpec,
    NetworkSpec,
    StageSpec,
    TeacherSpec,
    _Strict,
)
from .experiment_sections import Until as Until  # still importable from here

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - Python 3.10
    import tomli as tomllib

__all__ = [
    "ArenaSpec",
    "CarSpec",
    "ExperimentConfig",
    "NetworkSpec",
    "StageSpec",
    "TeacherSpec",
    "apply_overrides",
    "load_config",
]


class ExperimentConfig(_Strict):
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
            raise ValueError(f"unknown preset `{name}`; presets: {', '.join(PRESETS)}")
        network = dict(data.get("network") or {})
        for key, value in PRESETS[name].changes.items():
            network.setdefault(key, value)
        return {**data, "network": network}

    @model_validator(mode="after")
    def _check_with_the_core(self) -> ExperimentConfig:
        _rrl.validate_car_config(**self.car.keywords())
        _rrl.validate_config(n_inputs=self.n_inputs, **self.network.model_dump())
        for key in self.grid:
            _check_path(key)
        if self.record_g and self.steps * self.network.model_dump()["n_features"] > 1 << 28:
            raise ValueError("record_g keeps steps * n_features values: at most 2^28")
        if self.teacher.python is not None and self.teacher.stages is not None:
            raise ValueError("teacher.python and teacher.stages cannot be combined")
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
        return str(path)

    def to_dict(self) -> dict[str, Any]:
        """The resolved configuration as plain data (JSON-safe)."""
        return self.model_dump(mode="json")

    def to_json(self) -> str:
        """The resolved configuration as JSON."""
        return json.dumps(self.to_dict(), indent=2, sort_keys=True)


def _check_path(key: str) -> None:
    section, _, field = key.partition(".")
    models: dict[str, type[BaseModel]] = {
        "car": CarSpec,
        "network": NetworkSpec,
        "arena": ArenaSpec,
        "teacher": TeacherSpec,
    }
    top = set(ExperimentConfig.model_fields)
    if not field:
        if section not in top:
            raise InvalidConfig(f"unknown field `{key}`; top-level fields: {sorted(top)}")
        return
    if section not in models:
        raise InvalidConfig(f"unknown section `{section}` in `{key}`; sections: {sorted(models)}")
    if field not in models[section].model_fields:
        known = sorted(models[section].model_fields)
        raise InvalidConfig(f"unknown field `{key}`; `{section}` has: {', '.join(known)}")


def switch_preset(data: dict[str, Any], name: Any) -> dict[str, Any]:
    """``data`` with preset ``name``: every network field that some preset sets takes
    this preset's value (``paper``'s where this one keeps the paper's)."""
    if name not in PRESETS:
        raise InvalidConfig(f"unknown preset `{name}`; presets: {', '.join(PRESETS)}")
    owned = {k for p in PRESETS.values() for k in p.changes}
    paper = NetworkConfig().to_dict()  # the paper's defaults, as written in config.py
    values = {k: PRESETS[name].changes.get(k, paper[k]) for k in owned}
    return {**data, "preset": name, "network": {**(data.get("network") or {}), **values}}


def parse_value(text: str) -> Any:
    """A command-line value: a TOML literal (``0.2``, ``true``, ``"lab"``, ``[1, 2]``),
    or the bare text when it is not one (``lab``)."""
    try:
        return tomllib.loads(f"v = {text}")["v"]
    except tomllib.TOMLDecodeError:
        return text


def apply_overrides(data: dict[str, Any], overrides: Mapping[str, Any]) -> dict[str, Any]:
    """Set ``section.field`` (or ``field``) keys into a config dict. Values are taken as
    they are (command-line text is parsed once, by :func:`parse_sets`)."""
    out: dict[str, Any] = json.loads(json.dumps(data, default=_plain_value))
    if "preset" in overrides:  # first, so that network.* overrides win over it
        out = switch_preset(out, overrides["preset"])
    for key, value in overrides.items():
        if key == "preset":
            continue
        _check_path(key)
        section, _, field = key.partition(".")
        if field:
            out.setdefault(section, {})[field] = value
        else:
            out[section] = value
    return out


def _plain_value(v: Any) -> Any:
    """A numpy value as the Python one it holds (config values are plain data)."""
    import numpy as np

    if isinstance(v, np.generic | np.ndarray):
        return v.tolist()
    raise InvalidConfig(
        f"config value {v!r} is a {type(v).__name__}, not a number, string, bool, list or table"
    )


def parse_sets(sets: Sequence[str]) -> dict[str, Any]:
    """``["network.alpha=0.2", ...]`` → ``{"network.alpha": 0.2}``."""
    out: dict[str, Any] = {}
    for item in sets:
        key, eq, value = item.partition("=")
        if not eq or not key.strip():
            raise InvalidConfig(f"override `{item}` is not of the form section.field=value")
        out[key.strip()] = parse_value(value.strip())
    return out


def load_config(
    source: str | Path | Mapping[str, Any] | ExperimentConfig | None = None,
    /,
    **overrides: Any,
) -> ExperimentConfig:
    """Parse, override and validate. ``source`` is a TOML path, a dict, a config, or
    ``None`` (the paper's collision-avoidance defaults). Keyword ``overrides`` use
    ``section__field`` for dotted keys (``network__alpha=0.2``) or a top-level field."""
    base_dir: str | None = None
    if source is None:
        data: dict[str, Any] = {}
    elif isinstance(source, ExperimentConfig):
        data = source.to_dict()
        base_dir = source.base_dir
    elif isinstance(source, Mapping):
        data = dict(source)
    else:
        path = resolve_experiment(source)
        try:
            if path.exists() and not path.is_file():  # a folder, or a pipe that would block
                raise InvalidConfig(f"experiment file {str(path)!r} is not a regular file")
            data = tomllib.loads(path.read_text(encoding="utf-8"))
        except FileNotFoundError:
            known = ", ".join(shipped_experiments())
            raise InvalidConfig(
                f"experiment file {str(path)!r} does not exist (shipped experiments: {known})"
            ) from None
        except (tomllib.TOMLDecodeError, UnicodeDecodeError) as e:
            raise InvalidConfig(f"{path}: {e}") from None
        except OSError as e:
            raise InvalidConfig(f"experiment file {str(path)!r} cannot be read: {e}") from None
        base_dir = str(path.resolve().parent)
    dotted = {k.replace("__", "."): v for k, v in overrides.items() if v is not None}
    data = apply_overrides(data, dotted)
    if base_dir is not None and "base_dir" not in data:
        data["base_dir"] = base_dir
    try:
        return ExperimentConfig.model_validate(data)
    except ValidationError as e:
        raise InvalidConfig(_describe(e)) from None


EXPERIMENTS_DIR = Path(__file__).parent / "experiments"
"""The shipped experiment files (also at ``experiments/`` in the repository)."""


def shipped_experiments() -> list[str]:
    """Names of the shipped experiments (``collision``, ``exploration``, ...)."""
    return sorted(p.stem for p in EXPERIMENTS_DIR.glob("*.toml"))


def resolve_experiment(source: str | Path) -> Path:
    """A path as given, or a shipped experiment's file when ``source`` is its name."""
    path = Path(source)
    if not path.exists() and str(source) in shipped_experiments():
        return EXPERIMENTS_DIR / f"{source}.toml"
    return path


def _describe(e: ValidationError) -> str:
    lines = []
    for err in e.errors():
        where = ".".join(str(p) for p in err["loc"]) or "config"
        lines.append(f"`{where}`: {err['msg']}")
    return "invalid experiment config: " + "; ".join(lines)
