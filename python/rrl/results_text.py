"""The prose of ``docs/RESULTS.md`` that reads the numbers: every figure quoted here is
computed from the study's measures when the document is written, never typed in."""

from __future__ import annotations

import dataclasses
import importlib

import pandas as pd

from .analysis import iqm
from .claims import censored_median

CONFIGS = (
    ("Q-learning (tabular)", "rrl.baselines", "QLearningConfig"),
    ("SARSA(lambda) (tile coding)", "rrl.baselines", "SarsaLambdaConfig"),
    ("localist code (rrl's rule)", "rrl.ablations", "LocalistConfig"),
    ("distributed (backprop actor-critic)", "rrl.ablations", "BackpropConfig"),
    ("DQN (SB3)", "rrl.baselines_sb3", "DQNConfig"),
    ("PPO (SB3)", "rrl.baselines_sb3", "PPOConfig"),
)


def _sel(m: pd.DataFrame, **kw: object) -> pd.DataFrame:
    for k, v in kw.items():
        m = m[m[k] == v]
    return m


def _pct(x: float) -> str:
    return f"{100 * x:.1f}%"


def _sens(
    m: pd.DataFrame, exp: str, axis: str, value: float, preset: str = "paper"
) -> pd.DataFrame:
    d = _sel(m, group="sensitivity", experiment=exp, axis=axis, preset=preset)
    return d[(d["value"] - value).abs() < 1e-9]


def findings(m: pd.DataFrame, mm: pd.DataFrame) -> str:
    """The summary at the top: what is matched, what is not, and why."""
    c = {
        p: _sel(m, group="reproduction", experiment="collision", variant="policy 3B", preset=p)
        for p in ("paper", "fast-predictor")
    }
    e = {
        p: _sel(m, group="reproduction", experiment="exploration", variant="exploration", preset=p)
        for p in ("paper", "fast-predictor")
    }
    mu = {v: _sens(m, "exploration", "network.mu", v) for v in (0.0, 0.01, 0.05)}
    mu_c = {v: _sens(m, "collision", "network.mu", v) for v in (0.0, 0.01, 0.05)}
    nopred = _sel(
        m,
        group="ablation",
        experiment="exploration",
        variant="no predictor (R' = R)",
        preset="paper",
    )
    circ = {p: e[p]["circling"].mean() for p in e}
    lines = [
        "## Summary",
        "",
        f"- **Experiment 1 (collision avoidance, policy 3B) is reproduced** with the paper's "
        f"parameters in its shape (R' departs from R after a median "
        f"{censored_median(c['paper']['departure']):.0f} steps; the reward rises steeply, then "
        f"levels off), but {int(c['paper']['competence'].isna().sum())} of {len(c['paper'])} "
        f"seeds never reach competence and the IQM final hit rate is "
        f"{_pct(iqm(c['paper']['final_hit']))}: those cars end in a corner or in a "
        "bump-and-back-up cycle and stay there.",
        f"- **Experiment 2 (exploration) is not reproduced with the paper's parameters**: IQM "
        f"reward over the last 100 steps {iqm(e['paper']['last100_reward']):+.3f} (paper: just "
        "below +0.25); the cars keep driving into walls.",
        "- **Why: the TD predictor learns too slowly to matter.** With the paper's mu = 0.01, "
        "R' stays close to R for hundreds of steps, so whatever the car does while not hitting "
        "is reinforced (R = +0.8 or +0.3 every step) and habits set in before the predictor "
        "can centre R'. Evidence, exploration: the IQM final reward is "
        f"{iqm(mu[0.0]['last100_reward']):+.3f} with mu = 0 (no predictor at all), "
        f"{iqm(mu[0.01]['last100_reward']):+.3f} with mu = 0.01, and "
        f"{iqm(mu[0.05]['last100_reward']):+.3f} with mu = 0.05; the `no predictor` ablation "
        f"gives {iqm(nopred['last100_reward']):+.3f}. Collision, final hit rate: "
        f"{_pct(iqm(mu_c[0.0]['final_hit']))} (mu = 0), {_pct(iqm(mu_c[0.01]['final_hit']))} "
        f"(0.01), {_pct(iqm(mu_c[0.05]['final_hit']))} (0.05).",
        "- **The `fast-predictor` preset** (the paper's parameters with mu = 0.05; `paper` "
        "stays the default): experiment 1 reaches competence in "
        f"{int(c['fast-predictor']['competence'].notna().sum())}/{len(c['fast-predictor'])} "
        f"seeds (IQM final hit rate {_pct(iqm(c['fast-predictor']['final_hit']))}); experiment 2 "
        f"ends at {iqm(e['fast-predictor']['last100_reward']):+.3f}, still short of the "
        f"paper's +0.25: {_pct(circ['fast-predictor'])} of seeds settle into circling with one "
        "forward turn (+0.1 a step, the policy-2 local minimum), the others drive the length "
        "of the room with some hits.",
        _sweep_line(m),
        _speed_line(c, mm),
    ]
    return "\n".join(lines)


def _sweep_line(m: pd.DataFrame) -> str:
    d = _sel(m, group="sensitivity", experiment="exploration")
    scores = d.groupby(["axis", "value", "preset"])["last100_reward"].apply(iqm)
    best = scores.idxmax()
    reach = scores[scores >= 0.2]
    return (
        f"- Of {len(scores)} sensitivity settings (both presets), {len(reach)} reach an IQM "
        f"exploration reward of +0.2 over the last 100 steps; the best is {best[0]} = "
        f"{best[1]:g} from `{best[2]}` at {scores.max():+.3f}."
    )


def _speed_line(c: dict[str, pd.DataFrame], mm: pd.DataFrame) -> str:
    d = _sel(mm, experiment="collision")
    med = {name: censored_median(g["competence"]) for name, g in d.groupby("method")}
    ours = {p: censored_median(c[p]["competence"]) for p in c}
    slower = [n for n, v in med.items() if v > max(ours.values())]
    faster = [n for n, v in med.items() if v <= min(ours.values())]
    return (
        f"- Steps to competence in experiment 1 (median): rrl {ours['paper']:.0f} (`paper`), "
        f"{ours['fast-predictor']:.0f} (`fast-predictor`); "
        + ", ".join(f"{n} {v:.0f}" for n, v in med.items())
        + f". Slower than rrl with either preset: {', '.join(slower) or 'none'}; "
        f"as fast or faster than both: {', '.join(faster) or 'none'}."
    )


def method_notes() -> str:
    """The settings of every other method, read from its config dataclass."""
    lines = ["### Settings of the other methods", ""]
    for name, module, cls in CONFIGS:
        try:
            config = getattr(importlib.import_module(module), cls)()
        except (ImportError, AttributeError):
            lines.append(f"- {name}: not available in this install.")
            continue
        fields = ", ".join(
            f"{f.name} = {getattr(config, f.name)!r}" for f in dataclasses.fields(config)
        )
        doc = (type(config).__doc__ or "").strip().splitlines()[0]
        lines.append(f"- **{name}** ({doc}): {fields}.")
    return "\n".join(lines)
