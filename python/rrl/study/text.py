"""The prose of ``docs/RESULTS.md`` that reads the numbers: every figure quoted here is
computed from the study's measures when the document is written, never typed in."""

from __future__ import annotations

import dataclasses
import importlib

import pandas as pd

from ..analysis import censored_median, iqm

CONFIGS = (
    ("random policy", "rrl.baselines", None),
    ("Q-learning (tabular)", "rrl.baselines", "QLearningConfig"),
    ("SARSA(lambda) (tile coding)", "rrl.baselines", "SarsaLambdaConfig"),
    ("localist code (rrl's rule)", "rrl.baselines", "LocalistConfig"),
    ("distributed (backprop actor-critic)", "rrl.baselines", "BackpropConfig"),
    ("DQN (SB3)", "rrl.baselines.sb3", "DQNConfig"),
    ("PPO (SB3)", "rrl.baselines.sb3", "PPOConfig"),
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


def _claims_line(m: pd.DataFrame, experiment: str, preset: str) -> str:
    """``3 of 4 claims matched (not: ...)`` for one experiment and preset."""
    from .claims import CLAIMS

    exp = "collision" if experiment == "1" else "exploration"
    main = "policy 3B" if experiment == "1" else "exploration"
    every = _sel(m, group="reproduction", preset=preset)
    d = _sel(every, experiment=exp, variant=main)
    judged = [(c.claim, c.measure(d, every)[1]) for c in CLAIMS if c.experiment == experiment]
    judged = [(name, ok) for name, ok in judged if ok is not None]
    missed = [name for name, ok in judged if not ok]
    text = f"{len(judged) - len(missed)} of {len(judged)} claims matched"
    return text + (f" (not: {'; '.join(missed)})" if missed else "")


def findings(m: pd.DataFrame, mm: pd.DataFrame) -> str:
    """The summary at the top: what is matched, what is not, and why."""
    presets = ("paper", "fast-predictor")
    c = {
        p: _sel(m, group="reproduction", experiment="collision", variant="policy 3B", preset=p)
        for p in presets
    }
    e = {
        p: _sel(m, group="reproduction", experiment="exploration", variant="exploration", preset=p)
        for p in presets
    }
    mu = {v: _sens(m, "exploration", "network.mu", v) for v in (0.0, 0.01, 0.05)}
    mu_c = {v: _sens(m, "collision", "network.mu", v) for v in (0.0, 0.01, 0.05)}
    tuned = _sel(m, group="tuned", experiment="exploration")
    circ = e["fast-predictor"]["circling"].mean()
    lines = [
        "## Summary",
        "",
        "- **Experiment 1 (collision avoidance, policy 3B)**: with `paper`, "
        f"{_claims_line(m, '1', 'paper')}; with `fast-predictor`, "
        f"{_claims_line(m, '1', 'fast-predictor')}. With `paper`, "
        f"{int(c['paper']['lasting'].isna().sum())} of {len(c['paper'])} seeds never stay "
        f"competent to the end (mean final hit rate {_pct(c['paper']['final_hit'].mean())}, "
        f"IQM {_pct(iqm(c['paper']['final_hit']))}); with `fast-predictor`, "
        f"{int(c['fast-predictor']['lasting'].isna().sum())} (mean "
        f"{_pct(c['fast-predictor']['final_hit'].mean())}).",
        "- **Experiment 2 (exploration)**: with `paper`, "
        f"{_claims_line(m, '2', 'paper')}: IQM reward over the last 100 steps "
        f"{iqm(e['paper']['last100_reward']):+.3f} (the paper: just below +0.25) and a final "
        f"hit rate of {_pct(iqm(e['paper']['final_hit']))}. With `fast-predictor`, "
        f"{_claims_line(m, '2', 'fast-predictor')}: "
        f"{iqm(e['fast-predictor']['last100_reward']):+.3f}, with {_pct(circ)} of seeds "
        "circling with one forward turn at the end (+0.1 a step: the policy-2 local "
        "minimum).",
        (
            "- **A setting that reaches it**: `experiments/exploration-tuned.toml` "
            "(`fast-predictor`, 35° steering, 60° sonar cones), on held-out seeds: IQM "
            f"reward over the last 100 steps {iqm(tuned['last100_reward']):+.3f}, "
            f"{_claims_tuned(tuned)}."
        )
        if len(tuned)
        else None,
        "- **The predictor's learning rate decides it.** B.5's mu = 0.01 leaves the "
        "internal reinforcement close to the actual one for a long time: the mean R' over "
        f"the first 200 steps of experiment 2 is {_mean(mu[0.01], 'r_internal@200'):+.3f} "
        f"against R = {_mean(mu[0.01], 'reward@200'):+.3f} (mu = 0.05: "
        f"{_mean(mu[0.05], 'r_internal@200'):+.3f} against {_mean(mu[0.05], 'reward@200'):+.3f}), "
        "so whatever the car does while it is not hitting keeps being reinforced. IQM final "
        f"reward of experiment 2: {iqm(mu[0.0]['last100_reward']):+.3f} with mu = 0 (R' = R), "
        f"{iqm(mu[0.01]['last100_reward']):+.3f} with 0.01, {iqm(mu[0.05]['last100_reward']):+.3f} "
        f"with 0.05; mean final hit rate of experiment 1: {_pct(mu_c[0.0]['final_hit'].mean())}, "
        f"{_pct(mu_c[0.01]['final_hit'].mean())}, {_pct(mu_c[0.05]['final_hit'].mean())}.",
        _sweep_line(m),
        _speed_line(c, mm),
    ]
    return "\n".join(line for line in lines if line is not None)


def _claims_tuned(d: pd.DataFrame) -> str:
    from .claims import CLAIMS

    judged = [(c.claim, c.measure(d, d)[1]) for c in CLAIMS if c.experiment == "2"]
    missed = [name for name, ok in judged if not ok]
    text = f"{len(judged) - len(missed)} of {len(judged)} of the paper's exploration claims matched"
    return text + (f" (not: {'; '.join(missed)})" if missed else "")


def _mean(d: pd.DataFrame, column: str) -> float:
    return float(d[column].mean())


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
    med = {name: censored_median(g["lasting"]) for name, g in d.groupby("method", sort=False)}
    ours = {p: censored_median(c[p]["lasting"]) for p in c}
    slower = [n for n, v in med.items() if v > max(ours.values())]
    faster = [n for n, v in med.items() if v <= min(ours.values()) and v != float("inf")]

    def fmt(v: float) -> str:
        return "never" if v == float("inf") else f"{v:.0f}"

    return (
        "- Lasting competence in experiment 1 (median step from which the 100-step hit "
        f"rate stays below 2%; first-crossing competence is met by a random policy too): "
        f"rrl {fmt(ours['paper'])} (`paper`), {fmt(ours['fast-predictor'])} "
        "(`fast-predictor`); "
        + ", ".join(f"{n} {fmt(v)}" for n, v in med.items())
        + f". Later than rrl with either preset: {', '.join(slower) or 'none'}; as early "
        f"or earlier than both: {', '.join(faster) or 'none'}."
    )


def method_notes() -> str:
    """The settings of every other method, read from its config dataclass."""
    lines = ["### Settings of the other methods", ""]
    for name, module, cls in CONFIGS:
        if cls is None:
            lines.append(f"- **{name}**: uniformly random actions, no learning.")
            continue
        try:
            config = getattr(importlib.import_module(module), cls)()
        except (ImportError, AttributeError):
            lines.append(f"- {name}: not available in this install.")
            continue
        fields = ", ".join(
            f"{f.name} = {getattr(config, f.name)!r}" for f in dataclasses.fields(config)
        )
        doc = " ".join((type(config).__doc__ or "").split()).split(". ")[0].rstrip(".")
        lines.append(f"- **{name}** ({doc}.): {fields}.")
    return "\n".join(lines)
