"""Experiment configuration: what a run is, validated before anything runs.

An experiment is arena + car/sensor config + coding + network parameters + teacher +
number of steps + seed, written as a TOML file (``rrl/experiments/*.toml``). A file is
parsed (:mod:`.load`), overrides are applied (``--set network.alpha=0.2``,
:mod:`.overrides`), and the result is checked field by field by the config model
(:mod:`.model`, whose tables are :mod:`.sections`) before a world or a network is made.
Errors name the field and the allowed values.
"""

from __future__ import annotations

from .load import EXPERIMENTS_DIR, load_config, resolve_experiment, shipped_experiments
from .model import ExperimentConfig, check_key
from .overrides import apply_overrides, parse_sets, parse_value, switch_preset
from .sections import ArenaSpec, CarSpec, NetworkSpec, StageSpec, StrictModel, TeacherSpec, Until

__all__ = [
    "EXPERIMENTS_DIR",
    "ArenaSpec",
    "CarSpec",
    "ExperimentConfig",
    "NetworkSpec",
    "StageSpec",
    "StrictModel",
    "TeacherSpec",
    "Until",
    "apply_overrides",
    "check_key",
    "load_config",
    "parse_sets",
    "parse_value",
    "resolve_experiment",
    "shipped_experiments",
    "switch_preset",
]
