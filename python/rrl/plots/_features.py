"""Figure 5: the network's inputs by name and its most used feature detectors."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
import pandas as pd

from ._common import ACTION_LABELS, ACTION_NAMES, SONARS

_RANGE_LABELS = ("near-range", "mid-range", "far-range", "max-range")  # centres 0, 1, 2, 3 m


def input_names(units_per_sonar: int = 4, d_max: float = 3.0) -> list[str]:
    """Names of the network's inputs under MODEL.md §2's coding, for the paper's Figure 5.

    Two bumpers, then ``units_per_sonar`` Gaussian units per sonar with centres
    ``k * d_max / (K - 1)``. With K = 4 and d_max = 3 m the units are named as the paper
    names them ("mid-range left sonar"; the 3 m unit, which also fires when there is no
    echo, is "max-range"); otherwise by centre ("forward sonar ≈1.5 m").

    >>> names = input_names()
    >>> len(names), names[0], names[3], names[21]
    (22, 'front bumper', 'mid-range left sonar', 'max-range rear sonar')
    >>> input_names(7)[2 + 3]
    'left sonar ≈1.5 m'
    """
    if units_per_sonar < 2:
        raise ValueError(f"units_per_sonar must be >= 2, got {units_per_sonar}")
    if not d_max > 0:
        raise ValueError(f"d_max must be > 0, got {d_max}")
    centres = [k * d_max / (units_per_sonar - 1) for k in range(units_per_sonar)]
    by_range = units_per_sonar == len(_RANGE_LABELS) and np.allclose(centres, [0, 1, 2, 3])
    names = ["front bumper", "rear bumper"]
    for sonar in SONARS:
        for k, centre in enumerate(centres):
            if by_range:
                names.append(f"{_RANGE_LABELS[k]} {sonar} sonar")
            else:
                names.append(f"{sonar} sonar ≈{_metres(centre)} m")
    return names


def feature_table(
    state: Mapping[str, Any],
    n: int = 5,
    names: Sequence[str] | None = None,
    *,
    input_factor: float = 1.5,
    max_inputs: int = 4,
    min_action_weight: float = 0.3,
) -> pd.DataFrame:
    """The most used feature detectors and the actions they vote for: the paper's Figure 5.

    Features are ranked by ``solid`` (R̄, their accumulated positive participation), or,
    when that is all zero (an untrained network), by how concentrated their weights are
    (sum of squared W times sum of squared W'); ``df.attrs["ranked_by"]`` says which.
    For each of the top ``n``: the inputs whose W weight is at least ``input_factor``
    times the uniform share of its connected inputs (at most ``max_inputs``, strongest
    first; the top 3 when none stands out), and the actions whose W' weight is at least
    ``min_action_weight`` (else the strongest one). ``names`` default to
    :func:`input_names` for the state's input count.

    Columns: ``rank``, ``feature`` (index), ``solid``, ``inputs`` and ``input_weights``
    (tuples), ``actions`` (tuple of ``ACTION_NAMES``) and ``action_weights``.
    """
    w_in = np.asarray(state["w_in"], dtype=np.float64)
    w_out = np.asarray(state["w_out"], dtype=np.float64)
    n_in, n_feat = w_in.shape
    if w_out.shape[0] != n_feat:
        raise ValueError(f"w_out has {w_out.shape[0]} rows, w_in {n_feat} columns")
    if names is None:
        names = _default_names(n_in)
    if len(names) != n_in:
        raise ValueError(f"{len(names)} input names for {n_in} inputs")
    mask = state.get("mask_in")
    connected = (np.asarray(mask) != 0) if mask is not None else np.ones_like(w_in, dtype=bool)
    solid = np.asarray(state.get("solid", np.zeros(n_feat)), dtype=np.float64)
    if np.any(solid > 0):
        score, ranked_by = solid, "solid"
    else:
        score = np.sum(w_in**2, axis=0) * np.sum(w_out**2, axis=1)
        ranked_by = "concentration"
    order = np.argsort(-score, kind="stable")[: max(0, n)]

    rows = []
    for rank, j in enumerate(order, start=1):
        column = np.where(connected[:, j], w_in[:, j], 0.0)
        share = 1.0 / max(int(connected[:, j].sum()), 1)
        strongest = np.argsort(-column, kind="stable")
        inputs = [i for i in strongest if column[i] >= input_factor * share][:max_inputs]
        if not inputs:
            inputs = [i for i in strongest[:3] if column[i] > 0]
        votes = np.argsort(-w_out[j], kind="stable")
        acts = [a for a in votes if w_out[j, a] >= min_action_weight] or [votes[0]]
        rows.append(
            {
                "rank": rank,
                "feature": int(j),
                "solid": float(solid[j]),
                "inputs": tuple(names[i] for i in inputs),
                "input_weights": tuple(round(float(column[i]), 3) for i in inputs),
                "actions": tuple(_action_name(a, w_out.shape[1]) for a in acts),
                "action_weights": tuple(round(float(w_out[j, a]), 3) for a in acts),
            }
        )
    columns = ["rank", "feature", "solid", "inputs", "input_weights", "actions", "action_weights"]
    df = pd.DataFrame(rows, columns=columns)
    df.attrs["ranked_by"] = ranked_by
    return df


def feature_table_markdown(df: pd.DataFrame) -> str:
    """:func:`feature_table`'s result as a Markdown table laid out like the paper's Figure 5.

    One row per feature: its index, R̄, the sensory inputs with their W weights, and the
    supported actions with their W' weights.
    """
    lines = [
        "| # | feature | R̄ | sensory inputs (W) | supported actions (W') |",
        "|---:|---:|---:|---|---|",
    ]
    for row in df.itertuples(index=False):
        inputs = "<br>".join(
            f"{name} ({w:.2f})" for name, w in zip(row.inputs, row.input_weights, strict=True)
        )
        actions = "<br>".join(
            f"{_action_label(name)} ({w:.2f})"
            for name, w in zip(row.actions, row.action_weights, strict=True)
        )
        lines.append(f"| {row.rank} | {row.feature} | {row.solid:.3g} | {inputs} | {actions} |")
    ranked_by = df.attrs.get("ranked_by")
    if ranked_by == "concentration":
        lines.append("")
        lines.append("_R̄ is zero everywhere: features ranked by weight concentration._")
    return "\n".join(lines) + "\n"


def _metres(value: float) -> str:
    return f"{value:.2f}".rstrip("0").rstrip(".")


def _default_names(n_in: int) -> list[str]:
    if n_in > 2 and (n_in - 2) % len(SONARS) == 0 and (n_in - 2) // len(SONARS) >= 2:
        return input_names((n_in - 2) // len(SONARS))
    return [f"input {i}" for i in range(n_in)]


def _action_name(a: int, n_act: int) -> str:
    return ACTION_NAMES[a] if n_act == len(ACTION_NAMES) else f"action {a}"


def _action_label(name: str) -> str:
    if name in ACTION_NAMES:
        return f"{name} {ACTION_LABELS[ACTION_NAMES.index(name)]}"
    return name
