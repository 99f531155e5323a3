"""The network's configuration: MODEL.md §1's parameters with the paper's defaults
(Appendix D). The Rust core is the one source of truth for the defaults; a test checks
that this file agrees with it."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Any

from . import _rrl
from .errors import InvalidConfig

__all__ = ["DEFAULT_PRESET", "PRESETS", "NetworkConfig", "Preset"]


@dataclass(frozen=True)
class NetworkConfig:
    """Sizes and parameters of the network (MODEL.md §1). Build one with keywords, or take
    :meth:`paper`. Values are checked by :meth:`validate` (and when a network is made).
    """

    n_inputs: int = 22
    """Number of inputs (22 for MODEL.md §2's coding: 2 bumpers + 5 sonars x 4 units)."""
    n_features: int = 250
    """Number of feature detectors in the 1-D field."""
    n_actions: int = 6
    """Number of actions (MODEL.md §3: LF, SF, RF, LR, SR, RR)."""
    neighborhood: int = 5
    """N: winner-take-all reach, in units; j competes with j-N..j+N (eq. 2)."""
    local_neighborhood: int = 1
    """N': a non-winner this close to a winner is partly active (eq. 3), in units."""
    gamma: float = 0.35
    """gamma: activity scale of a winner's local neighbours (eq. 3), in [0, 1]."""
    p_in: float = 0.35
    """Probability that an input connects to a feature, in [0, 1]."""
    p_out: float = 1.0
    """Probability that a feature connects to an action, in [0, 1]."""
    noise_f: float = 0.05
    """Feature noise gain: uniform in [-noise_f, noise_f] (eq. 1)."""
    noise_a: float = 0.15
    """Action noise gain: uniform in [-noise_a, noise_a] (eq. 4)."""
    scale: float = 4.0
    """Exponent of the sub-threshold non-linearity (A.1), > 0."""
    offset: float = 0.05
    """The sliding threshold sits this far below the largest net input seen (A.2)."""
    alpha: float = 0.1
    """alpha: learning rate of W (eq. 24)."""
    alpha_out: float = 0.15
    """alpha': learning rate of W' (eq. 25)."""
    tau: float = 1.0
    """tau: eligibility time constant of W, in steps (eq. 14); 0 = no memory."""
    tau_out: float = 1.0
    """tau': eligibility time constant of W', in steps (eq. 15)."""
    lambda_: float = 0.85
    """lambda: discount of future reinforcement (eq. 20), in [0, 1]."""
    mu: float = 0.01
    """mu: predictor learning rate (B.5)."""
    upsilon: float = 0.5
    """upsilon: decay of the predictor's trace of past states (B.8), in [0, 1]."""
    accum_rate: float = 0.05
    """Rate of weight solidification (eq. 23)."""
    direct_punishment: float = 0.0
    """beta, beyond the paper: the share of the teacher's punishment R < 0 that reaches
    the controller's updates (eq. 24-25) even where the predictor expects it: they use
    R' + beta * min(R, 0) in place of R'. 0 is the paper's rule; ``robust`` uses 0.3."""

    @classmethod
    def paper(cls) -> NetworkConfig:
        """Appendix D's parameters, as the Rust core defines them."""
        return cls(**_rrl.paper_config())

    @classmethod
    def preset(cls, name: str) -> NetworkConfig:
        """A shipped preset by name (:data:`PRESETS`): ``robust``, ``paper`` or
        ``fast-predictor``."""
        return cls.paper().replace(**_preset(name).changes)

    @classmethod
    def default(cls) -> NetworkConfig:
        """The preset a user gets without asking (:data:`DEFAULT_PRESET`, ``robust``)."""
        return cls.preset(DEFAULT_PRESET)

    def validate(self) -> NetworkConfig:
        """Check every field; raises :class:`rrl.InvalidConfig` naming the first bad one."""
        _rrl.validate_config(**self.to_dict())
        return self

    def to_dict(self) -> dict[str, Any]:
        """The fields as a plain dict (MODEL.md names)."""
        return dataclasses.asdict(self)

    def replace(self, **changes: Any) -> NetworkConfig:
        """A copy with some fields changed."""
        return dataclasses.replace(self, **changes)

    def network(self, seed: int = 0) -> _rrl.Network:
        """A new :class:`rrl.Network` with this configuration."""
        return _rrl.Network(seed=seed, **self.to_dict())


@dataclass(frozen=True)
class Preset:
    """A named set of network parameters: the paper's, with ``changes``."""

    name: str
    changes: dict[str, float | int]
    """The fields that differ from the paper's (Appendix D)."""
    why: str
    """What it is for, and the measurement behind it."""


PRESETS: dict[str, Preset] = {
    "paper": Preset("paper", {}, "Appendix D's parameters, unchanged."),
    "fast-predictor": Preset(
        "fast-predictor",
        {"mu": 0.05},
        "The paper's parameters with the TD predictor's learning rate mu (B.5) raised "
        "from 0.01 to 0.05. With the paper's mu the predictor is slow (P reaches 90% of "
        "its final level after a median 353 steps of collision avoidance, 122 with "
        "mu = 0.05: python benches/predictor_speed.py), so R' stays close to R and a car "
        "keeps repeating what it was rewarded for: bump-and-back-up cycles under policy "
        "3B and wall-bound straight runs under the exploration policy. Collision "
        "avoidance at 1000 steps, runs with a final hit rate at most half a random "
        "policy's: 33/40 with `paper`, 40/40 (tests/test_runs.py); exploration at 2000 "
        "steps, IQM reward over the last 100 steps -0.61 with `paper`, +0.11 "
        "(docs/RESULTS.md, Summary).",
    ),
    "robust": Preset(
        "robust",
        {"n_features": 500, "mu": 0.025, "alpha_out": 0.3, "direct_punishment": 0.3},
        "The learner that carries to rooms nobody tuned for (docs/RESULTS.md, 'Beyond the "
        "tuned room'). Four changes from the paper's parameters, each measured on the "
        "tuning seeds of rrl.arenas' families and ablated in the report: a field of 500 "
        "feature detectors instead of 250 (room to tell a near obstacle ahead from open "
        "space: with 250, collision avoidance in leg forests stayed above a third of a "
        "random policy's hit rate in a third of the runs); the TD predictor's rate mu = "
        "0.025, fast-predictor's 0.05 per 250 features (with mu = 0.01, R' stays near R "
        "and whatever the car did while not hitting keeps being reinforced); alpha_out = "
        "0.3, so the controller follows what the predictor learns; and direct_punishment "
        "= 0.3, a share of the teacher's punishment that reaches eq. 24-25 even where the "
        "predictor already expects it (without it, a car repeating a move that hits gets "
        "R' = 0 once the predictor has learned the hit, and never unlearns the move). "
        "Collision avoidance (policy 3B) over tuning seeds 0-39 of every family: 97-100% "
        "of runs end below a third of a random policy's hit rate, none wedged; on the "
        "report seeds 1000-1019, 95-100% in every family, none wedged, and as rapid as "
        "`paper` in `room` (median lasting competence 107 steps against 108). It does "
        "not make the exploration experiment explore: runs end circling or hitting "
        "(docs/RESULTS.md says why).",
    ),
}
"""Shipped presets. ``paper`` is Appendix D, never altered to fit a result; ``robust`` is
the default (:data:`DEFAULT_PRESET`)."""

DEFAULT_PRESET = "robust"
"""The preset of an experiment that names none, of ``rrl demo`` and of the shipped
experiment files; ``paper`` is one word away (``--preset paper``)."""


def _preset(name: str) -> Preset:
    try:
        return PRESETS[name]
    except KeyError:
        from .suggest import unknown

        raise InvalidConfig(unknown("preset", name, PRESETS, known_label="presets")) from None
