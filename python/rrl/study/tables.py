"""The tables of ``docs/RESULTS.md``, each built from the per-run measures of
``rrl.study.design`` (``m``) and ``rrl.study.methods`` (``mm``): IQMs with 95% bootstrap intervals,
censored medians of "steps until", and the paper's claims judged by their rules."""

from __future__ import annotations

import pandas as pd

from .. import analysis
from . import claims, design
from .claims import fmt_iqm, fmt_steps

EXPERIMENTS = ("collision", "exploration")
MAIN_VARIANT = {"collision": "policy 3B", "exploration": "exploration"}


def markdown(frame: pd.DataFrame) -> str:
    """``frame`` as a Markdown table (its values as ``str`` gives them)."""
    cols = list(frame.columns)
    lines = ["| " + " | ".join(cols) + " |", "|" + "---|" * len(cols)]
    lines += [
        "| " + " | ".join(str(v) for v in row) + " |" for row in frame.itertuples(index=False)
    ]
    return "\n".join(lines)


def _summary(d: pd.DataFrame, name: str) -> dict[str, str]:
    return {
        "method": name,
        "steps to competence": fmt_steps(d["competence"]),
        "lasting competence": fmt_steps(d["lasting"]),
        "final hit rate": fmt_iqm(d["final_hit"], pct=True)
        + f"; mean {100 * d['final_hit'].mean():.1f}%",
        "final reward": fmt_iqm(d["final_reward"]),
        "µs / step": f"{d['us_per_step'].median():.0f}",
    }


def _main_runs(m: pd.DataFrame, experiment: str, preset: str) -> pd.DataFrame:
    sel = (m["group"] == "reproduction") & (m["experiment"] == experiment) & (m["preset"] == preset)
    return m[sel & (m["variant"] == MAIN_VARIANT[experiment])]


def headline(m: pd.DataFrame, mm: pd.DataFrame, experiment: str) -> pd.DataFrame:
    """rrl with both presets, then every other method, on one experiment."""
    rows = [
        _summary(_main_runs(m, experiment, p), f"rrl, `{p}` preset") for p in design.PRESET_NAMES
    ]
    tuned = m[(m["group"] == "tuned") & (m["experiment"] == experiment)]
    if len(tuned):
        seeds = f"seeds {tuned['seed'].min()}-{tuned['seed'].max()}"
        rows.append(_summary(tuned, f"rrl, exploration-tuned geometry ({seeds}, held out)"))
    d = mm[mm["experiment"] == experiment]
    rows += [_summary(d[d["method"] == name], name) for name in dict.fromkeys(d["method"])]
    return pd.DataFrame(rows)


def claims_table(m: pd.DataFrame) -> pd.DataFrame:
    """Each of the paper's claims, checked on each preset's runs."""
    rows = []
    for c in claims.CLAIMS:
        row = {"exp.": c.experiment, "claim": c.claim, "paper": c.paper, "rule": c.rule}
        exp = "collision" if c.experiment == "1" else "exploration"
        for p in design.PRESET_NAMES:
            every = m[(m["group"] == "reproduction") & (m["preset"] == p)]
            ours, ok = c.measure(_main_runs(m, exp, p), every)
            verdict = "" if ok is None else (" — matched" if ok else " — **not matched**")
            row[f"`{p}`"] = ours + verdict
        rows.append(row)
    return pd.DataFrame(rows)


def preset_claims(m: pd.DataFrame, preset: str) -> pd.DataFrame:
    """Each of the paper's claims on one preset's runs, with its verdict and rule."""
    every = m[(m["group"] == "reproduction") & (m["preset"] == preset)]
    rows = []
    for c in claims.CLAIMS:
        exp = "collision" if c.experiment == "1" else "exploration"
        ours, ok = c.measure(_main_runs(m, exp, preset), every)
        verdict = "—" if ok is None else ("yes" if ok else "**no**")
        rows.append(
            {
                "experiment": c.experiment,
                "claim": c.claim,
                "paper": c.paper,
                "ours": ours,
                "matched": verdict,
                "rule": c.rule,
            }
        )
    return pd.DataFrame(rows)


def curves_table(m: pd.DataFrame, presets: tuple[str, ...] = design.PRESET_NAMES) -> pd.DataFrame:
    """IQM [95% CI] of the reward and hit rate over the 100 steps ending at each checkpoint."""
    rows = []
    for exp in EXPERIMENTS:
        for p in presets:
            d = _main_runs(m, exp, p)
            for col, pct in (("reward", False), ("hit", True)):
                row = {"experiment": exp, "preset": p, "measure": col}
                for t in (100, 300, 600, 2000):
                    row[f"step {t}"] = fmt_iqm(d[f"{col}@{t}"], pct=pct)
                rows.append(row)
    return pd.DataFrame(rows)


def policies_table(m: pd.DataFrame, preset: str) -> pd.DataFrame:
    d = m[
        (m["group"] == "reproduction") & (m["experiment"] == "collision") & (m["preset"] == preset)
    ]
    rows = []
    for label in ("policy 1", "policy 2", "policy 3A", "policy 3B"):
        r = d[d["variant"] == label]
        rows.append(
            {
                "policy": label,
                **{k: v for k, v in _summary(r, label).items() if k not in ("method", "µs / step")},
                "circling": f"{int(r['circling'].sum())}/{len(r)}",
                "bump-and-back-up rate (median)": f"{r['bump_and_back_up'].median():.2f}",
                "dominant action share (median)": f"{r['dominant_share'].median():.2f}",
            }
        )
    return pd.DataFrame(rows)


def group_table(m: pd.DataFrame, mm: pd.DataFrame, group: str) -> pd.DataFrame:
    """Ablations or arenas: every variant, per experiment and preset."""
    rows = []
    for exp in EXPERIMENTS:
        for p in design.PRESET_NAMES:
            d = m[(m["group"] == group) & (m["experiment"] == exp) & (m["preset"] == p)]
            for label in dict.fromkeys(d["variant"]):
                s = _summary(d[d["variant"] == label], label)
                rows.append({"experiment": exp, "preset": p, **s})
        if group == "ablation":
            d = mm[(mm["kind"] == "ablation") & (mm["experiment"] == exp)]
            for name in dict.fromkeys(d["method"]):
                rows.append(
                    {"experiment": exp, "preset": "—", **_summary(d[d["method"] == name], name)}
                )
    out = pd.DataFrame(rows)
    return out.rename(columns={"method": "variant"})


def tuned_claims(m: pd.DataFrame) -> pd.DataFrame:
    """Experiment 2's claims on the tuned setting's runs (held-out seeds)."""
    d = m[(m["group"] == "tuned") & (m["experiment"] == "exploration")]
    rows = []
    for c in claims.CLAIMS:
        if c.experiment == "2":
            ours, ok = c.measure(d, d)
            verdict = "matched" if ok else "**not matched**"
            rows.append(
                {"claim": c.claim, "paper": c.paper, "rule": c.rule, "ours": ours, "": verdict}
            )
    return pd.DataFrame(rows)


def sensitivity_table(m: pd.DataFrame) -> pd.DataFrame:
    """Per sensitivity setting: does it reach the paper's results? Experiment 1: at least
    90% of seeds reach competence, median by step 600; experiment 2: IQM reward over the
    last 100 steps of at least 0.2 (the paper: just below 0.25)."""
    d = m[m["group"] == "sensitivity"]
    rows = []
    for (axis, value, preset), g in d.groupby(["axis", "value", "preset"], sort=False):
        c, e = g[g["experiment"] == "collision"], g[g["experiment"] == "exploration"]
        comp = c["competence"]
        reach1 = comp.notna().mean() >= 0.9 and analysis.censored_median(comp) <= 600
        reach2 = analysis.iqm(e["last100_reward"]) >= 0.2
        rows.append(
            {
                "setting": f"{axis} = {value:g}",
                "preset": preset,
                "exp. 1 competence": fmt_steps(comp),
                "exp. 1 final hit rate": fmt_iqm(c["final_hit"], pct=True),
                "exp. 2 reward, last 100": fmt_iqm(e["last100_reward"]),
                "exp. 2 competence": fmt_steps(e["competence"]),
                "reaches 1": "yes" if reach1 else "no",
                "reaches 2": "yes" if reach2 else "no",
            }
        )
    return pd.DataFrame(rows)
