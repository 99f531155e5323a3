"""The one place that words a misspelt name: what was asked for, the closest known
name (``difflib``), and every known one.

Config fields (``--set`` keys and keys inside experiment TOML files), presets,
teachers, arenas, arena families and the env's keywords are all refused with
:func:`unknown`, so that each message reads the same. What the Rust bindings refuse
themselves (``rrl.Network(alhpa=...)``, ``rrl.World("rooom")``, ``rrl.Teacher.load``)
is reworded by :func:`reworded` when :class:`rrl.InvalidConfig` or
:class:`rrl.InvalidArena` is made, so it gets the same suggestion:

>>> from rrl.suggest import unknown
>>> unknown("keyword", "teachr", ["arena", "teacher", "speed"])
'unknown keyword `teachr`; did you mean `teacher`? (known: arena, teacher, speed)'
>>> unknown("preset", "nope", ["robust", "paper"], known_label="presets")
'unknown preset `nope`; presets: robust, paper'
"""

from __future__ import annotations

import difflib
import os
import re
from collections.abc import Iterable
from pathlib import Path
from typing import Any

from .errors import InvalidArena, InvalidConfig, MissingArenaFile, MissingFile

__all__ = [
    "check_arena",
    "check_keywords",
    "check_teacher",
    "closest",
    "did_you_mean",
    "reworded",
    "unknown",
]

CUTOFF = 0.6
"""How alike (``difflib``'s ratio, 0-1) a known name must be to be suggested."""


def closest(name: str, known: Iterable[str]) -> str | None:
    """The known name most like ``name`` (case ignored), or ``None`` when none is close."""
    options = list(known)
    lowered = {k.lower(): k for k in options}
    match = difflib.get_close_matches(str(name).lower(), list(lowered), n=1, cutoff=CUTOFF)
    return lowered[match[0]] if match else None


def did_you_mean(name: str, known: Iterable[str]) -> str:
    """``"did you mean `x`?"`` for the closest known name, or ``""``."""
    best = closest(name, known)
    return f"did you mean `{best}`?" if best is not None else ""


def unknown(what: str, name: str, known: Iterable[str], *, known_label: str | None = None) -> str:
    """``unknown <what> `<name>`; did you mean `<closest>`? (known: a, b, ...)``.

    ``known_label`` replaces the parenthesised ``(known: ...)`` with ``; <label>: ...``
    (``presets: robust, paper, ...``)."""
    options = list(known)
    hint = did_you_mean(name, options)
    head = f"unknown {what} `{name}`" + (f"; {hint}" if hint else "")
    listed = ", ".join(options)
    if known_label is not None:
        return f"{head}; {known_label}: {listed}"
    return f"{head} (known: {listed})"


def _looks_like_path(spec: object) -> bool:
    text = os.fspath(spec)  # type: ignore[call-overload]
    return not isinstance(spec, str) or "/" in text or os.sep in text or text.endswith(".toml")


def check_keywords(given: Iterable[str], own: Iterable[str], what: str = "keyword") -> None:
    """Raise :class:`rrl.InvalidConfig` for the first of ``given`` that is neither one
    of ``own`` (an env's own arguments: ``arena``, ``teacher``, ...) nor a car, sensor or
    coding keyword (:func:`rrl.car_config_names`), suggesting the closest of all."""
    from ._rrl import car_config_names

    known = [*own, *car_config_names()]
    for key in given:
        if key not in known:
            raise InvalidConfig(unknown(what, key, known))


def check_arena(spec: Any) -> Any:
    """``spec`` unchanged when it can name an arena: an ``rrl.Arena``, a shipped name or
    an existing file. A path that does not exist raises :class:`rrl.MissingArenaFile`
    (``no arena file `...```), any other name :class:`rrl.InvalidArena` with the closest
    shipped name."""
    from ._rrl import Arena

    if not isinstance(spec, str | os.PathLike):
        return spec  # an Arena, or a wrong type the world names
    if isinstance(spec, str) and spec in Arena.names():
        return spec
    if Path(spec).exists():
        return spec
    if _looks_like_path(spec):
        raise MissingArenaFile(f"no arena file `{os.fspath(spec)}`")
    names = Arena.names()
    raise InvalidArena(
        unknown("arena", os.fspath(spec), names, known_label="shipped arenas")
        + "; or give the path of an arena TOML file"
    )


def check_teacher(spec: Any, aliases: Iterable[str] = ()) -> Any:
    """``spec`` unchanged when it can name a teacher: an ``rrl.Teacher``, a shipped
    policy (or one of ``aliases``: ``3B``, ``1``, ...), TOML text with ``[[rules]]`` or an
    existing file. A path that does not exist raises :class:`rrl.MissingFile` (``no
    teacher file `...```), any other name :class:`rrl.InvalidConfig` with the closest
    shipped policy."""
    from ._rrl import Teacher

    if not isinstance(spec, str | os.PathLike):
        return spec
    if isinstance(spec, str):
        if "[" in spec or "\n" in spec:  # TOML text: the loader names its line
            return spec
        names = Teacher.names()
        accepted = {n.lower() for n in names} | {"1", "2", "3a", "3b"}
        accepted |= {a.lower() for a in aliases}
        if spec.lower() in accepted:
            return spec
    if Path(spec).exists():
        return spec
    if _looks_like_path(spec):
        raise MissingFile(f"no teacher file `{os.fspath(spec)}`")
    raise InvalidConfig(unknown("teacher", os.fspath(spec), Teacher.names()))


# The Rust bindings word an unknown name themselves (the car's keywords, the network's
# parameters, a shipped teacher or arena); their messages are reworded here, when the
# exception is made, so that they read as the rest and carry the suggestion.
_RUST_LISTS = re.compile(r"unknown (keyword|parameter) `([^`]+)`; expected one of: (.+)$")
_RUST_KNOWN = re.compile(r"unknown (teacher|arena|arena family) `([^`]+)` \(known: ([^)]+)\)$")
_RUST_ARENA = re.compile(r"no shipped arena named `([^`]+)` \(known: ([^)]+)\) and no such file$")


def reworded(message: str) -> tuple[str, bool]:
    """``message`` of an unknown name with the closest known one added (and an arena
    path that does not exist said as ``no arena file `...```), and whether it names a
    missing file. Any other message is returned as it is."""
    if "did you mean" in message:
        return message, False
    if m := _RUST_ARENA.search(message):
        head, name, known = message[: m.start()], m.group(1), m.group(2).split(", ")
        if _looks_like_path(name):
            return f"{head}no arena file `{name}`", True
        text = unknown("arena", name, known, known_label="shipped arenas")
        return f"{head}{text}; or give the path of an arena TOML file", False
    for pattern in (_RUST_LISTS, _RUST_KNOWN):
        if m := pattern.search(message):
            what, name, known = m.group(1), m.group(2), m.group(3).split(", ")
            return message[: m.start()] + unknown(what, name, known), False
    return message, False
