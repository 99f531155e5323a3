"""Experiment configuration: what a run is, validated before anything runs.

An experiment is arena + car/sensor config + coding + network parameters + teacher +
number of steps + seed. It is written as a TOML file (``experiments/*.toml``); every
field below has its unit and default, and the defaults are the paper's. A file is
parsed, overrides are applied (``--set network.alpha=0.2``), and the result is checked
field by field (pydantic, then the Rust core's own checks) before a world or a network
is made. Errors name the field and the allowed values.
"""

from __future__ import annotations

import dataclasses
import json
import sys
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any, Literal

from pydantic import BaseModel, ConfigDict, Field, ValidationError, create_model, model_validator

from . import _rrl
from .config import PRESETS, NetworkConfig
from .errors import InvalidConfig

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


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True, validate_default=True)


class ArenaSpec(_Strict):
    """Where the car drives."""

    name: str = "room"
    """A shipped arena (``room``, ``lab``, ``corridor``, ``clutter``) or a path to an
    arena TOML file (relative paths are taken from the experiment file's folder)."""
    random_seed: int | None = Field(default=None, ge=0, lt=2**64)
    """When set, a random arena from the seeded generator instead of ``name``."""


class CarSpec(_Strict):
    """The car, its sonars and the coding of their readings (SPEC 2). Lengths in m."""

    length: float = 0.45
    """Body length (m)."""
    width: float = 0.25
    """Body width (m)."""
    wheelbase: float = 0.30
    """Distance between the axles (m)."""
    steering_deg: float = 25.0
    """Steering angle of a turn (degrees)."""
    speed: float = 0.30
    """Speed while an action is held (m/s)."""
    step_duration: float = 1.0
    """Simulated time one action is held (s)."""
    segments: int = 4
    """Shape-cast segments per control step (more for fast turns)."""
    skin: float = 0.002
    """Gap the car keeps from an obstacle after a contact (m)."""
    sonar_cone_deg: float = 30.0
    """Opening angle of each sonar cone (degrees)."""
    sonar_rays: int = 5
    """Rays sampling each cone."""
    sonar_d_min: float = 0.15
    """Shortest range a sonar reads (m)."""
    sonar_d_max: float | None = None
    """Longest range; no echo reads this (m). Unset: ``d_max``, so that "no echo"
    codes as the coding's far end (SPEC 2)."""
    sonar_incidence_deg: float = 22.5
    """A surface met further than this off its normal gives no echo (degrees)."""
    sonar_noise: float = 0.0
    """Standard deviation of Gaussian range noise (m)."""
    sonar_dropout: float = 0.0
    """Probability that a reading is lost (reads ``sonar_d_max``), in [0, 1]."""
    sonar_thin_ref_width: float = 0.15
    """Targets narrower than this are heard only at range <= d_max * width / this (m)."""
    units_per_sonar: int = 4
    """Gaussian units per sonar in the coded input (SPEC 2's K)."""
    d_max: float = 3.0
    """Range the coding spans (m); units are centred at k * d_max / (K - 1)."""

    def keywords(self) -> dict[str, Any]:
        """The keywords of ``rrl.World`` (the fields that are set)."""
        return self.model_dump(exclude_none=True)


def _network_spec() -> type[BaseModel]:
    """The ``[network]`` table: every field of :class:`rrl.NetworkConfig` (documented
    there, with the paper's defaults) except the sizes that follow from the coding
    (``n_inputs`` = 2 + 5 * units_per_sonar) and the actions (6)."""
    fields: dict[str, Any] = {
        f.name: (f.type, f.default)
        for f in dataclasses.fields(NetworkConfig)
        if f.name not in ("n_inputs", "n_actions")
    }
    return create_model("NetworkSpec", __base__=_Strict, **fields)


if TYPE_CHECKING:
    NetworkSpec = _Strict
else:
    NetworkSpec = _network_spec()
"""The network's parameters (SPEC 1, Appendix D): ``rrl.NetworkConfig`` without the
sizes that the coding and the actions fix."""


Until = Literal["forever"] | dict[str, Any]


class StageSpec(_Strict):
    """One stage of a staged teacher (the paper's staged learning)."""

    policy: str | None = None
    """A shipped policy (``policy1``, ``policy2``, ``policy3a``, ``policy3b``,
    ``exploration``), or"""
    rules: list[dict[str, Any]] | None = None
    """rules written out: ``[{when = {hit = "any"}, r = -1.0}, {when = "otherwise", r = 0.8}]``."""
    until: Until = "forever"
    """When the next stage takes over: ``"forever"``, ``{steps = 500}`` or
    ``{hit_rate_below = {rate = 0.05, window = 100}}``."""

    @model_validator(mode="after")
    def _one_teacher(self) -> StageSpec:
        if (self.policy is None) == (self.rules is None):
            raise ValueError("give exactly one of `policy` or `rules`")
        return self


class TeacherSpec(_Strict):
    """The teacher (SPEC 4): an ordered list of rules, first match gives R. Give one of
    ``policy``, ``rules``, ``stages`` or ``python``."""

    policy: str | None = None
    """A shipped policy name; ``policy3b`` when nothing is given."""
    rules: list[dict[str, Any]] | None = None
    """Rules written out (see :class:`StageSpec`)."""
    stages: list[StageSpec] | None = None
    """A schedule of teachers (staged learning)."""
    python: str | None = None
    """``module:function`` of a Python callable ``f(action, reading) -> float``. Opt-in
    and slower: the loop then runs in Python, one call per step."""

    @model_validator(mode="after")
    def _at_most_one(self) -> TeacherSpec:
        given = [k for k in ("policy", "rules", "stages", "python") if getattr(self, k) is not None]
        if len(given) > 1:
            raise ValueError(f"give only one of policy, rules, stages, python (got {given})")
        return self

    def schedule(self) -> list[tuple[_rrl.Teacher, dict[str, Any] | None]]:
        """The teacher as stages of (Teacher, until); ``None`` means forever."""
        if self.stages:
            return [(_teacher(s.policy, s.rules), _until(s.until)) for s in self.stages]
        return [
            (_teacher(self.policy or ("policy3b" if not self.rules else None), self.rules), None)
        ]


def _teacher(policy: str | None, rules: list[dict[str, Any]] | None) -> _rrl.Teacher:
    if rules is not None:
        return _rrl.Teacher.from_rules(rules)
    assert policy is not None
    return _rrl.Teacher.load(_POLICY_ALIASES.get(policy.lower(), policy))


def _until(until: Until) -> dict[str, Any] | None:
    return None if isinstance(until, str) else dict(until)


_POLICY_ALIASES = {
    "1": "policy1",
    "2": "policy2",
    "3a": "policy3a",
    "3b": "policy3b",
    "collision": "policy3b",
}


class ExperimentConfig(_Strict):
    """A whole experiment. Build one from a TOML file with :func:`load_config`."""

    name: str = "experiment"
    """A label for the run directory and reports."""
    preset: str = "paper"
    """Network parameters to start from (``rrl.PRESETS``): ``paper`` (Appendix D, the
    default) or ``fast-predictor``; fields set in ``[network]`` win over the preset."""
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
        if not isinstance(data, dict) or "preset" not in data:
            return data
        name = data["preset"]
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
        """The arena as ``rrl.World`` takes it: a name, a path, or a random arena."""
        if self.arena.random_seed is not None:
            return _rrl.Arena.random(self.arena.random_seed)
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
    out: dict[str, Any] = json.loads(json.dumps(data))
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
            data = tomllib.loads(path.read_text())
        except FileNotFoundError:
            known = ", ".join(shipped_experiments())
            raise InvalidConfig(
                f"experiment file {str(path)!r} does not exist (shipped experiments: {known})"
            ) from None
        except tomllib.TOMLDecodeError as e:
            raise InvalidConfig(f"{path}: {e}") from None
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
