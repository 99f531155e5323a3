"""The tables and prose of docs/RESULTS.md's "Beyond the tuned room", from the per-run
measures of :func:`rrl.study.beyond.run` (``m``): each learner in each place, beside the
targets a learner that carries to rooms nobody tuned for must reach (:data:`TARGETS`)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd

from .. import analysis
from ..analysis import censored_median
from . import beyond
from .tables import markdown

ROBUST = "rrl, `robust`"
PAPER = "rrl, `paper`"


def random_rates(m: pd.DataFrame) -> pd.Series:
    """The random policy's hit rate in each (place, seed)'s arena, over its collision run."""
    r = m[(m["method"] == "random policy") & (m["experiment"] == "collision")]
    return r.set_index(["arena", "seed"])["hit_rate"]


def summarize(d: pd.DataFrame, experiment: str, rates: pd.Series) -> dict[str, float]:
    """One learner's runs in one place, as the targets read them."""
    common = {
        "wedged": float(d["wedged"].sum()),
        "coverage": float(d["coverage"].median()),
        "rocking": float(d["rocking"].median()),
        "distance": float(d["distance"].median()),
    }
    if experiment == "collision":
        third = rates.reindex(pd.MultiIndex.from_arrays([d["arena"], d["seed"]])) / 3
        below = d["final_hit"].to_numpy() < third.to_numpy()
        return {
            **common,
            "below": float(below.mean()),
            "final_hit": analysis.iqm(d["final_hit"].to_numpy()),
            "lasting": censored_median(d["lasting"].to_numpy()),
        }
    return {
        **common,
        "reward": analysis.iqm(d["last300_reward"].to_numpy()),
        "few_hits": float((d["last100_hits"] <= 2).mean()),
    }


def table(m: pd.DataFrame) -> pd.DataFrame:
    """Every (method, experiment, place) summarized: one row each."""
    rates = random_rates(m)
    rows = []
    for (method, exp, place), d in m.groupby(["method", "experiment", "arena"], sort=False):
        rows.append(
            {"method": method, "experiment": exp, "arena": place, **summarize(d, exp, rates)}
        )
    return pd.DataFrame(rows)


@dataclass(frozen=True)
class Target:
    """One target: the measure, its bar in ``room`` and in a family, and which way."""

    experiment: str
    measure: str
    label: str
    room: float
    family: float
    at_least: bool = True

    def bar(self, place: str) -> float:
        return self.room if place == "room" else self.family

    def met(self, value: float, place: str) -> bool:
        return value >= self.bar(place) if self.at_least else value <= self.bar(place)


TARGETS = (
    Target("collision", "below", "collision: seeds below random / 3", 0.9, 0.9),
    Target("collision", "wedged", "collision: wedged runs", 0, 0, at_least=False),
    Target("exploration", "reward", "exploration: IQM reward, last 300", 0.22, 0.15),
    Target("exploration", "coverage", "exploration: median coverage", 0.4, 0.4),
    Target("exploration", "few_hits", "exploration: seeds with <= 2 hits / 100", 0.8, 0.8),
    Target("exploration", "wedged", "exploration: wedged runs", 0, 0, at_least=False),
)
"""The targets, each in ``room`` and in every family (20 report seeds, 2000 steps)."""

RAPID = 0.2
"""``robust``'s median lasting competence in ``room`` within this share of ``paper``'s."""


def _fmt(measure: str, value: float) -> str:
    if measure == "wedged":
        return f"{value:.0f}"
    if measure in ("below", "coverage", "few_hits", "final_hit", "rocking"):
        return f"{100 * value:.0f}%"
    if measure == "distance":
        return f"{value:.0f} m"
    if measure == "lasting":
        return "never" if not np.isfinite(value) else f"{value:.0f}"
    return f"{value:+.3f}"


def _get(s: pd.DataFrame, method: str, exp: str, place: str, measure: str) -> float:
    row = s[(s["method"] == method) & (s["experiment"] == exp) & (s["arena"] == place)]
    return float(row[measure].iloc[0]) if len(row) else float("nan")


def targets_table(s: pd.DataFrame, method: str = ROBUST) -> pd.DataFrame:
    """Each target in each place for ``method``: its value, and whether it is met."""
    rows = []
    for place in beyond.PLACES:
        row = {"place": place}
        for t in TARGETS:
            v = _get(s, method, t.experiment, place, t.measure)
            verdict = "met" if t.met(v, place) else "**not met**"
            row[t.label] = f"{_fmt(t.measure, v)} ({verdict}; bar {_fmt(t.measure, t.bar(place))})"
        rows.append(row)
    return pd.DataFrame(rows)


def place_table(s: pd.DataFrame, exp: str, measures: tuple[str, ...]) -> pd.DataFrame:
    """One row per method, one column per place: the measures, slash-separated."""
    rows = []
    for method in dict.fromkeys(s.loc[s["experiment"] == exp, "method"]):
        row = {"method": method}
        for place in beyond.PLACES:
            row[place] = " / ".join(_fmt(k, _get(s, method, exp, place, k)) for k in measures)
        rows.append(row)
    return pd.DataFrame(rows)


def ablation_table(s: pd.DataFrame) -> pd.DataFrame:
    """``robust`` and each of its ablations, summed up over the places."""
    names = [ROBUST, *beyond.ABLATIONS]
    rows = []
    for name in names:
        col = s[(s["method"] == name) & (s["experiment"] == "collision")]
        exp = s[(s["method"] == name) & (s["experiment"] == "exploration")]
        rows.append(
            {
                "learner": name,
                "collision: seeds below random / 3 (worst place)": _fmt(
                    "below", col["below"].min()
                ),
                "collision: wedged runs (all places)": _fmt("wedged", col["wedged"].sum()),
                "collision: lasting competence in room": _fmt(
                    "lasting", _get(s, name, "collision", "room", "lasting")
                ),
                "exploration: IQM reward (mean of places)": _fmt("reward", exp["reward"].mean()),
                "exploration: median coverage (mean of places)": _fmt(
                    "coverage", exp["coverage"].mean()
                ),
            }
        )
    return pd.DataFrame(rows)


def findings(s: pd.DataFrame) -> str:
    """The section's summary, every number computed from ``s``."""
    lines = []
    for t in TARGETS:
        met = [p for p in beyond.PLACES if t.met(_get(s, ROBUST, t.experiment, p, t.measure), p)]
        missed = [p for p in beyond.PLACES if p not in met]
        tail = f"; not in {', '.join(missed)}" if missed else ""
        lines.append(f"- {t.label}: met in {len(met)} of {len(beyond.PLACES)} places{tail}.")
    fast, slow = (_get(s, n, "collision", "room", "lasting") for n in (ROBUST, PAPER))
    ok = np.isfinite(fast) and fast <= (1 + RAPID) * slow
    lines.append(
        f"- As rapid as `paper` in `room` (median lasting competence within {100 * RAPID:.0f}%): "
        f"`robust` {_fmt('lasting', fast)} against `paper`'s {_fmt('lasting', slow)} steps, "
        + ("met." if ok else "**not met**.")
    )
    return "\n".join(lines)


WHY = """Where the exploration targets are not reached, the runs end in one of two ways,
with every learner here: **circling** (one forward turn held: +0.1 a step, no hits,
coverage near 10%) or **exploring with hits** (coverage above half the floor, but
hits and the reverse moves after them cost more than the straight runs earn). The
exploration teacher makes circling the safe optimum as long as a straight run ends in a
hit often enough, and with this car it does: its sonars lose a wall met 37.5-52.5°
off its normal (neither the forward cone nor a side cone is within the 22.5° specular
limit), thin legs echo only within a metre, and a hit seen too late cannot be undone.
The baselines above meet the same ceiling, and longer runs do not lift it: tabular
Q-learning and SARSA(lambda) given 30,000 steps stay below the targets too
(`python benches/exploration_ceiling.py`, on tuning seeds).
`experiments/exploration-tuned.toml` (tighter steering, wider cones) shows how much of
the gap is the car: it reaches the paper's reward in `room`."""


def order(s: pd.DataFrame) -> pd.DataFrame:
    """Rows in report order: the presets, the ablations of ``robust``, the baselines."""
    names = [st.label for st in beyond.settings()] + list(beyond.BASELINES)
    rank = {n: i for i, n in enumerate(names)}
    return s.sort_values("method", key=lambda c: c.map(lambda n: rank.get(n, len(rank))))


def section(m: pd.DataFrame, steps: int = 2000) -> str:
    """The Markdown of "Beyond the tuned room"."""
    s = order(table(m))
    seeds = f"{beyond.SEEDS[0]}-{beyond.SEEDS[-1]}"
    parts = [
        "## Beyond the tuned room",
        f"Every learner below ran both of the paper's experiments for {steps} steps in `room` "
        f"and in arena s of each family of `rrl.arenas`, for the report seeds s = {seeds} "
        "(network, arena and world seed all s; `robust` was tuned on seeds 0-99 only). "
        "Collision runs count as below a random policy when their final hit rate (last "
        "200 steps) is under a third of the random policy's hit rate in the same arena. "
        "Coverage: the share of the arena's free 0.5 m cells the car's centre visited in "
        "the last 500 steps; wedged: 50 or more hits in a row in the last 500 steps; "
        "rocking: the share of the last 200 steps spent undoing the previous move.",
        findings(s),
        "### `robust` against the targets",
        markdown(targets_table(s)),
        "### Collision avoidance (policy 3B): seeds below random / 3, wedged runs",
        markdown(place_table(s, "collision", ("below", "wedged"))),
        "### Collision avoidance: what the car does",
        "Median coverage, rocking index and distance travelled over the last 500 steps.",
        markdown(place_table(s, "collision", ("coverage", "rocking", "distance"))),
        "### Exploration",
        "IQM reward over the last 300 steps, median coverage, seeds with at most 2 hits in "
        "the last 100 steps, wedged runs.",
        markdown(place_table(s, "exploration", ("reward", "coverage", "few_hits", "wedged"))),
        "### What each change of `robust` does (each undone alone)",
        markdown(ablation_table(s)),
    ]
    explore = [t for t in TARGETS if t.experiment == "exploration"]
    if any(
        not t.met(_get(s, ROBUST, t.experiment, p, t.measure), p)
        for t in explore
        for p in beyond.PLACES
    ):
        parts += ["### Why the exploration targets are not reached", WHY]
    return "\n\n".join(parts)
