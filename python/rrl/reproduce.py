"""``rrl reproduce``: the paper's experiments, over seeds, with our numbers beside its.

Experiment 1 (collision avoidance) runs policies 1, 2, 3A and 3B side by side;
Experiment 2 runs the exploration policy. Every claim of SPEC 5 becomes a number read
from the logs (``rrl.analysis``) with the rule used to call it matched, so a reader
sees where the paper's results are reached and where not. The report folder holds
``report.md``, the figures, and the run directories behind every number.
"""

from __future__ import annotations

import json
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from . import analysis
from .runs import load
from .sweep import sweep

Bounds = tuple[tuple[float, float], tuple[float, float]]

POLICIES = ("policy1", "policy2", "policy3a", "policy3b")


@dataclass
class Claim:
    """One result of the paper, our measurement of it, and whether it is matched."""

    experiment: str
    claim: str
    paper: str
    ours: str
    matched: bool | None
    """None for a number that is only reported (the paper states no figure)."""
    rule: str


def _nanmedian(values: Sequence[float]) -> float:
    v = np.asarray(values, dtype=float)
    return float(np.median(v[~np.isnan(v)])) if (~np.isnan(v)).any() else float("nan")


def _rise(m: pd.DataFrame) -> float:
    """How much of the run's gain in mean reward (from steps 0-100 to the second half)
    is already there at steps 200-300; NaN when there is no gain to speak of."""
    n = len(m)
    start = analysis.mean_between(m, "reward", 0, 100)
    early = analysis.mean_between(m, "reward", 200, 300)
    level = analysis.mean_between(m, "reward", n // 2, n)
    gain = level - start
    return (early - start) / gain if gain > 0.05 and not np.isnan(early) else float("nan")


def _median_iqr(values: Sequence[float | None]) -> tuple[float, str]:
    """Median and IQR over runs, a run that never got there counting as infinitely
    late (censored, not dropped): the median is "never" when most runs never did."""
    v = np.array([np.inf if x is None else x for x in values], dtype=float)
    if len(v) == 0:
        return float("nan"), "no runs"
    med = float(np.median(v))
    q1, q3 = np.percentile(v, [25, 75], method="nearest")  # inf-safe
    never = int(np.isinf(v).sum())
    extra = f", {never}/{len(v)} never" if never else ""

    def fmt(x: float) -> str:
        return "never" if np.isinf(x) else f"{x:.0f}"

    return med, f"{fmt(med)} [IQR {fmt(q1)}-{fmt(q3)}{extra}]"


def _fraction(flags: list[bool]) -> tuple[float, str]:
    f = float(np.mean(flags)) if flags else float("nan")
    return f, f"{sum(flags)}/{len(flags)} seeds"


def _runs(frame: pd.DataFrame, variant: str) -> list[pd.DataFrame]:
    """The metrics of this sweep's runs of one variant (only the runs it just made)."""
    return [load(p).metrics for p in frame.loc[frame["variant"] == variant, "path"]]


def _metrics(frame: pd.DataFrame) -> pd.DataFrame:
    """All metrics of a sweep's runs, with ``variant`` and ``seed`` columns."""
    parts = []
    for row in frame.itertuples():
        m = load(str(row.path)).metrics
        m["variant"], m["seed"] = row.variant, row.seed
        parts.append(m)
    return pd.concat(parts, ignore_index=True)


def _collision_claims(frame: pd.DataFrame) -> list[Claim]:
    v = "teacher.policy=policy3b"
    runs = _runs(frame, v)
    out: list[Claim] = []
    dep = [analysis.departure_step(m) for m in runs]
    med, text = _median_iqr(dep)
    out.append(
        Claim(
            "1: collision (3B)",
            "internal reinforcement departs from actual",
            "~100 steps",
            text,
            50 <= med <= 200,
            "median departure step in [50, 200]",
        )
    )
    lev = [analysis.level_off_step(m) for m in runs]
    med, text = _median_iqr(lev)
    out.append(
        Claim(
            "1: collision (3B)",
            "reward curve levels off",
            "~600 steps",
            text,
            med <= 900,
            "median level-off step <= 900",
        )
    )
    rise = [_rise(m) for m in runs]
    r = _nanmedian(rise)
    out.append(
        Claim(
            "1: collision (3B)",
            "steep rise up to ~300 steps",
            "most of the gain by 300",
            f"reward at 200-300 is {r:.0%} of the level over the second half of the run",
            bool(r >= 0.8),
            "median ratio >= 80%",
        )
    )
    comp = [analysis.steps_to_competence(m) for m in runs]
    med, text = _median_iqr(comp)
    out.append(
        Claim(
            "1: collision (3B)",
            "steps to competence (hit rate < 2% over 100 steps)",
            "(not stated)",
            text,
            None,
            "reported only",
        )
    )
    return out


def _policy_claims(frame: pd.DataFrame) -> list[Claim]:
    p1, p2, p3a, p3b = (_runs(frame, f"teacher.policy={p}") for p in POLICIES)
    out = []
    f, text = _fraction([analysis.circling(m) for m in p2])
    out.append(
        Claim(
            "1: policy 2",
            "one-move local minimum (circling with one forward turn)",
            "often",
            text,
            f >= 0.5,
            "circling in >= half the seeds",
        )
    )
    rates = [analysis.bump_and_back_up_rate(m) for m in p3a]
    f, _ = _fraction([r > 0.2 for r in rates])
    out.append(
        Claim(
            "1: policy 3A",
            "bump-and-back-up cycles",
            "common",
            f"{f:.0%} of seeds with > 20% of front hits in a cycle; median rate "
            f"{np.median(rates):.2f}",
            f >= 0.5,
            ">= half the seeds",
        )
    )
    c1 = [analysis.steps_to_competence(m) for m in p1]
    c3 = [analysis.steps_to_competence(m) for m in p3b]
    m1, t1 = _median_iqr(c1)
    m3, _ = _median_iqr(c3)
    slow = bool(np.isfinite(m3) and m1 > m3)
    out.append(
        Claim(
            "1: policy 1",
            "punishment only learns slowly",
            "slower than 3B",
            f"steps to competence {t1} (3B: {m3:.0f})",
            bool(slow),
            "median steps to competence above 3B's",
        )
    )
    hits = {
        name: float(np.mean([m["hit"].tail(200).mean() for m in runs]))
        for name, runs in zip(POLICIES, (p1, p2, p3a, p3b), strict=True)
    }
    listed = ", ".join(f"{k} {v:.1%}" for k, v in hits.items())
    best = min(hits.values())
    out.append(
        Claim(
            "1: all policies",
            "3B gives the best collision avoidance (mean hit rate, last 200 steps)",
            "3B best",
            listed,
            hits["policy3b"] <= best + 1e-9,
            "3B's mean hit rate is the lowest (ties count)",
        )
    )
    return out


def _exploration_claims(frame: pd.DataFrame, bounds: Bounds) -> list[Claim]:
    runs = _runs(frame, "base")
    out = []
    neg = [analysis.first_nonnegative_step(m) for m in runs]
    med, text = _median_iqr(neg)
    out.append(
        Claim(
            "2: exploration",
            "negative average reinforcement at first",
            "~400 steps",
            text,
            200 <= med <= 800,
            "median first step of a non-negative mean in [200, 800]",
        )
    )
    final = [float(m["reward"].tail(100).mean()) for m in runs]
    f = float(np.median(final))
    out.append(
        Claim(
            "2: exploration",
            "average reinforcement at 2000 steps",
            "just below 0.25 (max 0.3)",
            f"{f:+.3f}",
            0.2 <= f <= 0.3,
            "median over the last 100 steps in [0.2, 0.3]",
        )
    )
    cov = [analysis.coverage(m, bounds) for m in runs]
    hits = [int(m["hit"].tail(100).sum()) for m in runs]
    ok = [c >= 0.8 and h == 0 for c, h in zip(cov, hits, strict=True)]
    frac, text = _fraction(ok)
    out.append(
        Claim(
            "2: exploration",
            "last 100 steps: whole length of the room, no hit",
            "yes",
            f"{text} (median coverage {np.median(cov):.0%}, median hits {np.median(hits):.0f})",
            frac >= 0.5,
            ">= half the seeds cover >= 80% of the length with no hit",
        )
    )
    return out


def _summary_markdown(frame: pd.DataFrame) -> str:
    cols = ["mean_reward", "final_reward", "final_hit_rate"]
    med = frame.groupby("variant")[cols].median()
    rows = ["| variant | " + " | ".join(cols) + " |", "|---" * (len(cols) + 1) + "|"]
    for name, row in med.iterrows():
        rows.append(f"| {name} | " + " | ".join(f"{row[c]:+.3f}" for c in cols) + " |")
    return "\n".join(rows)


def _table(claims: list[Claim]) -> str:
    rows = ["| experiment | claim | paper | ours | matched | rule |", "|---|---|---|---|---|---|"]
    for c in claims:
        verdict = "—" if c.matched is None else ("yes" if c.matched else "**no**")
        rows.append(f"| {c.experiment} | {c.claim} | {c.paper} | {c.ours} | {verdict} | {c.rule} |")
    return "\n".join(rows)


def reproduce(
    out: Path,
    seeds: int = 10,
    steps: int = 2000,
    progress: Callable[[str], None] = print,
) -> Path:
    """Run the experiments and write ``out/report.md`` with figures; returns its path."""
    from . import plots

    out.mkdir(parents=True, exist_ok=True)
    runs = out / "runs"
    progress(f"policies 1, 2, 3A, 3B x {seeds} seeds ...")
    pol = sweep("policies", seeds=seeds, out=runs / "policies", steps=steps, progress=False)
    progress(f"exploration x {seeds} seeds ...")
    exp = sweep("exploration", seeds=seeds, out=runs / "exploration", steps=steps, progress=False)
    first = load(runs / "policies" / "teacher.policy=policy3b" / "seed-0")
    world = first.world()
    bounds = world.arena.bounds
    claims = _collision_claims(pol) + _policy_claims(pol)
    claims += _exploration_claims(exp, bounds)

    figs = out / "figures"
    figs.mkdir(exist_ok=True)
    plots.reinforcement_curves(
        _metrics(pol),
        path=figs / "policies.png",
        title="Experiment 1: policies 1, 2, 3A, 3B",
    )
    plots.reinforcement_curves(
        _metrics(exp),
        path=figs / "exploration.png",
        title="Experiment 2: exploration",
    )
    ex0 = load(runs / "exploration" / "base" / "seed-0")
    plots.paths(ex0.metrics, world.arena.obstacles(), bounds, path=figs / "exploration_paths.png")
    plots.paths(first.metrics, world.arena.obstacles(), bounds, path=figs / "collision_paths.png")
    features = plots.feature_table_markdown(plots.feature_table(first.network.state()))

    text = f"""# rrl reproduces Fagg, Lotspeich, Hoff & Bekey

Command: `rrl reproduce --out {out} --seeds {seeds} --steps {steps}`.
Each number is the median over {seeds} seeds (IQR in brackets) of a quantity read from
the logs by `rrl.analysis`; the rule that decides "matched" is in the last column.
The runs behind every number are in `runs/` (the command above recreates them bit for
bit).

{_table(claims)}

## Experiment 1: collision avoidance

![policies](figures/policies.png)

Paths of policy 3B, seed 0, first and last 100 steps (hits marked):

![paths](figures/collision_paths.png)

Most used feature detectors of policy 3B, seed 0 (the paper's Figure 5):

{features}

## Experiment 2: exploration

![exploration](figures/exploration.png)

![exploration paths](figures/exploration_paths.png)

## Summary over runs

{_summary_markdown(pd.concat([pol, exp]))}
"""
    report = out / "report.md"
    report.write_text(text)
    (out / "claims.json").write_text(json.dumps([c.__dict__ for c in claims], indent=2) + "\n")
    return report
