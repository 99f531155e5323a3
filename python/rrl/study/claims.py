"""The paper's results (MODEL.md §5) as rules over the study's measures, and Figure 5's
feature detectors probed across seeds.

Each claim is checked from the per-run measures of ``rrl.study.study_measures`` (one
row per run) by a rule written beside it, so "matched" is decided by the logs, not by
eye. Aggregates over seeds are :mod:`rrl.analysis.stats`'s: the interquartile mean
(IQM) with a 95% percentile bootstrap interval, or, for "steps until", the median with
never-reached runs counted as infinitely late.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from .. import _rrl
from ..analysis import censored_median, iqm, iqm_ci, reached

ACTIONS = tuple(_rrl.ACTION_NAMES)


def fmt_iqm(values: pd.Series | np.ndarray, pct: bool = False) -> str:
    """``0.79 [0.77, 0.80]``, or percentages."""
    m, lo, hi = iqm_ci(values)
    if np.isnan(m):
        return "—"
    if pct:
        return f"{100 * m:.1f}% [{100 * lo:.1f}, {100 * hi:.1f}]"
    return f"{m:+.3f} [{lo:+.3f}, {hi:+.3f}]"


def fmt_steps(values: pd.Series | np.ndarray) -> str:
    """``121 (18/20 seeds)``: the censored median and how many runs got there."""
    med = censored_median(values)
    text = "never" if np.isinf(med) else f"{med:.0f}"
    return f"{text} ({reached(values)}/{len(values)} seeds)"


@dataclass(frozen=True)
class Claim:
    """One result of the paper and the rule that decides whether we reach it."""

    experiment: str
    claim: str
    paper: str
    rule: str
    measure: Callable[[pd.DataFrame, pd.DataFrame], tuple[str, bool | None]]
    """``(runs of the variant, runs of every variant of the preset) -> (ours, matched)``."""


def _departure(d: pd.DataFrame, _: pd.DataFrame) -> tuple[str, bool | None]:
    return fmt_steps(d["departure"]), 50 <= censored_median(d["departure"]) <= 200


def _rise(d: pd.DataFrame, _: pd.DataFrame) -> tuple[str, bool | None]:
    """Steps 200-300 against steps 0-100 and the level of the last 200 steps."""
    start, early = (iqm(d[f"reward@{t}"]) for t in (100, 300))
    level = iqm(d["final_reward"])
    if np.isnan(early):
        return "not measured (runs shorter than 300 steps)", None
    gain = level - start
    if gain <= 0.05:
        return f"no gain to speak of ({start:+.2f} -> {level:+.2f})", False
    r = (early - start) / gain
    return f"{r:.0%} of the gain by step 300", r >= 0.8


def _level_off(d: pd.DataFrame, _: pd.DataFrame) -> tuple[str, bool | None]:
    return fmt_steps(d["level_off"]), censored_median(d["level_off"]) <= 900


def _competence(d: pd.DataFrame, _: pd.DataFrame) -> tuple[str, bool | None]:
    return fmt_steps(d["competence"]), None


def _policy(all_runs: pd.DataFrame, label: str) -> pd.DataFrame:
    return all_runs[(all_runs["variant"] == label) & (all_runs["experiment"] == "collision")]


def _circling(_: pd.DataFrame, a: pd.DataFrame) -> tuple[str, bool | None]:
    f = float(_policy(a, "policy 2")["circling"].mean())
    return f"{f:.0%} of seeds circle (one forward turn >= 80% of the last 200 steps)", f >= 0.5


def _bump(_: pd.DataFrame, a: pd.DataFrame) -> tuple[str, bool | None]:
    rates = _policy(a, "policy 3A")["bump_and_back_up"]
    f = float((rates > 0.2).mean())
    return f"{f:.0%} of seeds (median rate {rates.median():.2f})", f >= 0.5


def _slow(_: pd.DataFrame, a: pd.DataFrame) -> tuple[str, bool | None]:
    p1, p3 = _policy(a, "policy 1")["competence"], _policy(a, "policy 3B")["competence"]
    ok = censored_median(p1) > censored_median(p3)
    return f"{fmt_steps(p1)} vs 3B {fmt_steps(p3)}", ok


def _best(_: pd.DataFrame, a: pd.DataFrame) -> tuple[str, bool | None]:
    labels = ("policy 1", "policy 2", "policy 3A", "policy 3B")
    hits = {lab: iqm(_policy(a, lab)["final_hit"]) for lab in labels}
    text = ", ".join(f"{k[7:]} {100 * v:.1f}%" for k, v in hits.items())
    return text, hits["policy 3B"] <= min(hits.values()) + 1e-9


def _negative(d: pd.DataFrame, _: pd.DataFrame) -> tuple[str, bool | None]:
    return fmt_steps(d["nonnegative"]), 200 <= censored_median(d["nonnegative"]) <= 800


def _final(d: pd.DataFrame, _: pd.DataFrame) -> tuple[str, bool | None]:
    m = iqm(d["last100_reward"])
    return fmt_iqm(d["last100_reward"]), 0.2 <= m <= 0.3


def _whole_room(d: pd.DataFrame, _: pd.DataFrame) -> tuple[str, bool | None]:
    ok = (d["span"] >= 0.8) & (d["last100_hits"] == 0)
    return f"{int(ok.sum())}/{len(d)} seeds", bool(ok.mean() >= 0.5)


CLAIMS = (
    Claim("1", "R' departs from R", "~100 steps", "median in [50, 200]", _departure),
    Claim("1", "steep rise up to ~300 steps", "most of the gain", ">= 80% of it", _rise),
    Claim("1", "reward curve levels off", "~600 steps", "median <= 900", _level_off),
    Claim("1", "steps to competence (< 2% hits / 100)", "(not stated)", "reported", _competence),
    Claim("1", "policy 2: one-move local minimum", "tends to", ">= half the seeds", _circling),
    Claim("1", "policy 3A: bump-and-back-up cycles", "tends to", ">= half the seeds", _bump),
    Claim("1", "policy 1 learns slowly", "slower than 3B", "median competence later", _slow),
    Claim("1", "3B avoids best (IQM final hit rate)", "3B best", "3B lowest", _best),
    Claim("2", "negative reward at first", "~400 steps", "median in [200, 800]", _negative),
    Claim("2", "average reward, last 100 steps", "just below 0.25", "IQM in [0.2, 0.3]", _final),
    Claim("2", "last 100: whole room, no hit", "yes", ">= half the seeds", _whole_room),
)


@dataclass(frozen=True)
class Probe:
    """A situation of Figure 5, the action the paper's detectors support in it, and
    the inputs that make it (sonars left, forward, right, up, rear in m)."""

    situation: str
    paper: str
    front: bool
    rear: bool
    sonar: tuple[float, float, float, float, float]


PROBES = (
    Probe("mid-range left sonar, open ahead", "SF", False, False, (1.5, 3.0, 3.0, 3.0, 3.0)),
    Probe("front bumper, near forward sonar", "SR", True, False, (3.0, 0.15, 3.0, 3.0, 3.0)),
    Probe("open space (far up sonar)", "SF", False, False, (3.0, 3.0, 3.0, 3.0, 3.0)),
    Probe("rear bumper", "RF", False, True, (3.0, 3.0, 3.0, 3.0, 0.15)),
    Probe("near forward and right sonars", "LR", False, False, (3.0, 0.4, 0.4, 3.0, 3.0)),
)


def probe_action(net: _rrl.Network, probe: Probe, votes: int = 15) -> int:
    """The action ``net`` chooses most often in the probe's situation (no learning)."""
    coded = _rrl.Coding(k=4, d_max=3.0).encode(_rrl.Reading(probe.front, probe.rear, probe.sonar))
    twin = net.copy()
    picks = np.bincount([twin.act(coded) for _ in range(votes)], minlength=len(ACTIONS))
    return int(np.argmax(picks))


def figure5_table(run_dirs: list[Path]) -> pd.DataFrame:
    """Per probe: how many seeds' final networks choose the paper's action, how many
    choose one of the same direction (forward or reverse), and the most common choice."""
    nets = [_rrl.Network.load(d / "network.rrl") for d in run_dirs]
    rows = []
    for p in PROBES:
        picks = [ACTIONS[probe_action(n, p)] for n in nets]
        same_dir = [a[1] == p.paper[1] for a in picks]
        common = pd.Series(picks).value_counts()
        rows.append(
            {
                "situation": p.situation,
                "paper": p.paper,
                "as the paper": f"{picks.count(p.paper)}/{len(picks)}",
                "same direction": f"{sum(same_dir)}/{len(picks)}",
                "most chosen": ", ".join(f"{a} {c}" for a, c in common.head(3).items()),
            }
        )
    return pd.DataFrame(rows)
