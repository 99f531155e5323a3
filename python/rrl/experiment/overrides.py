"""Overrides of an experiment config: ``--set section.field=value`` and ``preset=``.

Command-line text is parsed once (:func:`parse_sets`, :func:`parse_value`: TOML
literals, or the bare text), then set into the config's plain data
(:func:`apply_overrides`), each key checked against the config model's fields so that a
misspelt key is an error naming the known ones, before pydantic validates the result.
Switching ``preset`` rewrites every network field a preset owns, first, so that
``network.*`` overrides given with it win.
"""

from __future__ import annotations

import json
import sys
from collections.abc import Mapping, Sequence
from typing import Any

from ..config import PRESETS, NetworkConfig
from ..errors import InvalidConfig
from ..suggest import unknown
from .model import check_key

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - Python 3.10
    import tomli as tomllib

__all__ = ["apply_overrides", "parse_sets", "parse_value", "switch_preset"]


def switch_preset(data: dict[str, Any], name: Any) -> dict[str, Any]:
    """``data`` with preset ``name``: every network field that some preset sets takes
    this preset's value (``paper``'s where this one keeps the paper's)."""
    if name not in PRESETS:
        raise InvalidConfig(unknown("preset", name, PRESETS, known_label="presets"))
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
        check_key(key)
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
