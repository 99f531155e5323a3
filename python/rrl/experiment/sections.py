"""The tables of an experiment file: ``[arena]``, ``[car]``, ``[network]``, ``[teacher]``.

Each is a strict pydantic model (unknown keys are errors, instances are frozen, and
values are not coerced: ``steps = true`` or ``alpha = "0.1"`` is refused, not read as
1 or 0.1; numpy scalars count as the Python numbers they hold) whose fields carry their
unit and default; the defaults are the paper's. The whole experiment, which holds
one of each, is :class:`rrl.experiment.ExperimentConfig` (:mod:`rrl.experiment.model`).
"""

from __future__ import annotations

import dataclasses
from typing import TYPE_CHECKING, Any, Literal

from pydantic import BaseModel, ConfigDict, Field, create_model, field_validator, model_validator

from .. import _rrl
from ..config import NetworkConfig
from ..suggest import check_teacher, unknown

__all__ = [
    "ArenaSpec",
    "CarSpec",
    "DemonstrationSpec",
    "NetworkSpec",
    "StageSpec",
    "TeacherSpec",
    "Until",
]


class StrictModel(BaseModel):
    """A frozen pydantic model that refuses unknown keys and coerced values."""

    model_config = ConfigDict(extra="forbid", frozen=True, validate_default=True, strict=True)

    @model_validator(mode="before")
    @classmethod
    def _plain_numbers(cls, data: Any) -> Any:
        # A numpy scalar (np.int64 from a grid, np.float32) is the number it holds;
        # strict mode would refuse it. Bools stay bools, and are refused as numbers.
        if isinstance(data, dict):
            return {k: _plain(v) for k, v in data.items()}
        return data


def _plain(v: Any) -> Any:
    import numpy as np

    return v.item() if isinstance(v, np.generic) and not isinstance(v, np.bool_) else v


class ArenaSpec(StrictModel):
    """Where the car drives: a shipped arena or a file (``name``), a random arena
    (``random_seed``), or a draw of a seeded family (``family`` with ``seed``)."""

    name: str = "room"
    """A shipped arena (``room``, ``lab``, ``corridor``, ``clutter``) or a path to an
    arena TOML file (relative paths are taken from the experiment file's folder). Not
    used when ``random_seed`` or ``family`` is set."""
    random_seed: int | None = Field(default=None, ge=0, lt=2**64)
    """When set, a random arena from the seeded generator instead of ``name``."""
    family: str | None = None
    """When set, arena ``seed`` of this family (``rrl.arenas.FAMILIES``: ``furnished``,
    ``maze``, ``hall``, ``forest``, ``polygon``) instead of ``name``; needs ``seed`` (no
    default, so that a run always says which draw it used) and excludes
    ``random_seed``. Tune on ``rrl.arenas.TUNE_SEEDS``, report on ``REPORT_SEEDS``."""
    seed: int | None = Field(default=None, ge=0, lt=2**64)
    """The family's arena seed (only with ``family``)."""

    @model_validator(mode="after")
    def _one_generator(self) -> ArenaSpec:
        if self.family is None:
            if self.seed is not None:
                raise ValueError("`seed` is the seed of a `family`: set `family` too")
            return self
        if self.random_seed is not None:
            raise ValueError("give `family` (with `seed`) or `random_seed`, not both")
        if self.family not in _rrl.Arena.families():
            known = _rrl.Arena.families()
            raise ValueError(unknown("arena family", self.family, known, known_label="families"))
        if self.seed is None:
            raise ValueError(f"`family = {self.family!r}` needs `seed` (the draw's seed)")
        return self


class CarSpec(StrictModel):
    """The car, its sonars and the coding of their readings (MODEL.md §2). Lengths in m."""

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
    slide: bool = True
    """A glancing contact slides the car along the obstacle for the rest of the step
    (false: every contact stops the car where it touched)."""
    bumper_friction: float = 0.3
    """Coulomb friction between bumper and obstacle: a contact slides when the contact
    point's speed along the surface exceeds this times its speed into it."""
    sonar_cone_deg: float = 30.0
    """Opening angle of each sonar cone (degrees)."""
    sonar_rays: int = 5
    """Rays sampling each cone."""
    sonar_d_min: float = 0.15
    """Shortest range a sonar reads (m)."""
    sonar_d_max: float | None = None
    """Longest range; no echo reads this (m). Unset: ``d_max``, so that "no echo"
    codes as the coding's far end (MODEL.md §2)."""
    sonar_incidence_deg: float = 22.5
    """A surface met further than this off its normal gives no echo (degrees)."""
    sonar_noise: float = 0.0
    """Standard deviation of Gaussian range noise (m)."""
    sonar_dropout: float = 0.0
    """Probability that a reading is lost (reads ``sonar_d_max``), in [0, 1]."""
    sonar_thin_ref_width: float = 0.15
    """Targets narrower than this are heard only at range <= d_max * width / this (m)."""
    units_per_sonar: int = 4
    """Gaussian units per sonar in the coded input (MODEL.md §2's K)."""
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
    return create_model("NetworkSpec", __base__=StrictModel, **fields)


if TYPE_CHECKING:
    NetworkSpec = StrictModel
else:
    NetworkSpec = _network_spec()
"""The network's parameters (MODEL.md §1, Appendix D): ``rrl.NetworkConfig`` without the
sizes that the coding and the actions fix."""


Until = Literal["forever"] | dict[str, Any]


class StageSpec(StrictModel):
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


class TeacherSpec(StrictModel):
    """The teacher (MODEL.md §4): an ordered list of rules, first match gives R. Give one of
    ``policy``, ``rules``, ``stages`` or ``python``."""

    policy: str | None = None
    """A shipped policy name; ``policy3b`` when nothing is given."""
    rules: list[dict[str, Any]] | None = None
    """Rules written out (see :class:`StageSpec`)."""
    stages: list[StageSpec] | None = None
    """A schedule of teachers (staged learning)."""
    python: str | None = None
    """``module:function`` of a Python callable ``f(action, reading) -> float``. Opt-in
    and slower: the loop then runs in Python, one call per step. Importing it runs code,
    so :func:`rrl.run` refuses it unless called with ``allow_python=True``
    (``--allow-python``); loading the config imports nothing."""

    @field_validator("python")
    @classmethod
    def _module_function(cls, spec: str | None) -> str | None:
        if spec is None:
            return None
        module, _, name = spec.partition(":")
        if not (name.isidentifier() and all(p.isidentifier() for p in module.split("."))):
            raise ValueError(f"must be `module:function` (dotted module), got {spec!r}")
        return spec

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
    check_teacher(policy, aliases=_POLICY_ALIASES)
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


class DemonstrationSpec(StrictModel):
    """Learning by demonstration (the paper's future work; MODEL.md §1.3): the run's first
    ``steps`` steps are driven by ``source`` while the network learns from them, then
    the network drives and learns from the teacher as usual."""

    source: str
    """``wander`` (the shipped demonstrator, run in the Rust loop), a ``*.toml`` file of
    demonstrator rules (``rrl-sim``'s ``Demonstrator`` format), a run folder, or a
    Parquet file of a recorded drive (sensor columns and ``action``; ``rrl drive`` writes
    one). Relative paths are taken from the experiment file's folder."""
    steps: int = Field(300, ge=0, le=10**8)
    """Demonstrated steps, from the first (at most the run's ``steps``)."""
    reward: float = Field(float(_rrl.DEMONSTRATION_REWARD), ge=-1e6, le=1e6)
    """rho, the reinforcement a demonstrated action carries in the controller's updates
    (MODEL.md §1.3); the predictor learns from the teacher's R alone."""

    @field_validator("source")
    @classmethod
    def _not_empty(cls, source: str) -> str:
        if not source.strip():
            raise ValueError("must name a demonstrator (wander), a run folder or a Parquet file")
        return source
