"""Loading an experiment: a TOML file, a shipped experiment's name, a dict or a config,
with overrides, validated into an :class:`~rrl.experiment.ExperimentConfig`.

A validation error becomes one :class:`rrl.InvalidConfig` that names every wrong field
(``network.alpha``) and what it allows, so a config is refused before any run starts.
The shipped experiments live in ``rrl/experiments/*.toml``.
"""

from __future__ import annotations

import sys
from collections.abc import Mapping
from pathlib import Path
from typing import Any, get_args

from pydantic import BaseModel, ValidationError

from ..errors import InvalidConfig
from ..suggest import did_you_mean
from .model import ExperimentConfig
from .overrides import apply_overrides

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - Python 3.10
    import tomli as tomllib

__all__ = ["EXPERIMENTS_DIR", "load_config", "resolve_experiment", "shipped_experiments"]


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


EXPERIMENTS_DIR = Path(__file__).parent.parent / "experiments"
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
        if err["type"] == "extra_forbidden":  # a misspelt key, in a file or a dict
            lines.append(_unknown_field(err["loc"]))
            continue
        lines.append(f"`{where}`: {err['msg']}")
    return "invalid experiment config: " + "; ".join(lines)


def _unknown_field(loc: tuple[int | str, ...]) -> str:
    """``unknown field `network.alpah`; did you mean `alpha`?; `network` has: ...``."""
    where = ".".join(str(p) for p in loc)
    known = _fields_at(loc[:-1])
    hint = did_you_mean(str(loc[-1]), known)
    owner = f"`{'.'.join(str(p) for p in loc[:-1])}` has" if len(loc) > 1 else "top-level fields"
    return (
        f"unknown field `{where}`"
        + (f"; {hint}" if hint else "")
        + f"; {owner}: {', '.join(known)}"
    )


def _fields_at(loc: tuple[int | str, ...]) -> list[str]:
    """The field names of the model at ``loc`` in an experiment config (``()``: the
    top level, ``("network",)``, ``("teacher", "stages", 0)``), or ``[]``."""
    model: type[BaseModel] | None = ExperimentConfig
    for part in loc:
        if isinstance(part, int):
            continue
        field = model.model_fields.get(part) if model is not None else None
        if field is None:
            return []
        model = _model_in(field.annotation)
    return sorted(model.model_fields) if model is not None else []


def _model_in(annotation: Any) -> type[BaseModel] | None:
    """The pydantic model an annotation holds (``X``, ``X | None``, ``list[X]``), or None."""
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return annotation
    for arg in get_args(annotation):
        found = _model_in(arg)
        if found is not None:
            return found
    return None
