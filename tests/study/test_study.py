"""The study: its variants are valid configs, its ablations do what they say, and
its measures and claims read runs correctly."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
import pytest

import rrl
from rrl import analysis, study
from rrl.study import claims


def test_every_variant_has_a_unique_folder_and_a_valid_config(tmp_path: Path) -> None:
    vs = study.variants()
    assert len({v.key for v in vs}) == len(vs)
    tasks = study.study_tasks(vs, [0], 50, tmp_path)  # resolves and validates each config
    assert len(tasks) == sum(len(v.seeds or [0]) for v in vs)
    by_key = {t.variant: t.config for t in tasks}
    fast = next(v for v in vs if v.preset == "fast-predictor" and v.group == "reproduction")
    assert by_key[fast.key]["network"]["mu"] == 0.05
    tau = next(v for v in vs if v.axis == "network.tau" and v.value == 4.0)
    assert by_key[tau.key]["network"]["tau_out"] == 4.0


def test_without_a_predictor_the_internal_reinforcement_is_the_actual_one() -> None:
    # The "no predictor" ablation (mu = 0): W̄ stays 0, so P = 0 and R' = R exactly (eq. 20).
    over = {k.replace(".", "__"): v for k, v in study.ABLATIONS["no predictor (R' = R)"].items()}
    m = rrl.run("collision", seed=1, steps=300, **over).metrics
    assert (m["prediction"] == 0).all()
    expected = m["reward"].to_numpy()[:-1].astype(np.float32)
    np.testing.assert_array_equal(m["r_internal"].to_numpy()[1:], expected)


def test_global_winner_take_all_leaves_one_winner_per_step() -> None:
    over = {
        k.replace(".", "__"): v
        for k, v in study.ABLATIONS["global winner-take-all (N = 249)"].items()
    }
    r = rrl.run("collision", seed=2, steps=50, record_g=True, preset="paper", **over)
    g = np.asarray(r.g)
    # one winner and at most its two partly active neighbours (N' = 1, gamma = 0.35)
    assert ((g > 0).sum(axis=1) <= 3).all() and (g > 0).any(axis=1).mean() > 0.9
    paper = np.asarray(rrl.run("collision", seed=2, steps=50, record_g=True, preset="paper").g)
    assert (paper > 0).sum(axis=1).mean() > 10  # the local rule: many winners at once


def test_a_scaled_room_is_an_arena_with_scaled_bounds() -> None:
    arena = rrl.Arena.from_toml(study.scaled_room(1.5))
    (x0, y0), (x1, y1) = arena.bounds
    assert (x1 - x0, y1 - y0) == pytest.approx((9.0, 6.0), abs=0.05)


def test_a_small_study_runs_resumes_and_is_measured(tmp_path: Path) -> None:
    vs = [v for v in study.variants() if v.group == "arena" and v.preset == "paper"][:2]
    vs += [v for v in study.variants() if v.axis == "room.scale" and v.value == 0.67][:1]
    frame = study.run_study(vs, [0, 1], 120, tmp_path, workers=2, progress=False)
    again = study.run_study(vs, [0, 1], 120, tmp_path, workers=2, progress=False)
    assert len(frame) == 6 and frame["path"].tolist() == again["path"].tolist()
    m = study.study_measures(vs, frame)
    assert set(m["variant"]) == {v.label for v in vs}
    assert {"final_hit", "reward@100", "us_per_step", "competence"} <= set(m.columns)
    assert m["us_per_step"].gt(0).all() and m["reward@2000"].isna().all()


def test_measures_of_a_hand_made_run() -> None:
    n = 400
    hit = np.zeros(n, bool)
    hit[:150:3] = True  # a hit every third step, then none
    frame = pd.DataFrame(
        {
            "step": np.arange(n),
            "reward": np.where(hit, -1.0, 0.8),
            "hit": hit,
            "action": np.ones(n, int),
            "bumper_front": hit,
            "x": np.linspace(0, 5, n),
        }
    )
    got = analysis.measures(frame)
    assert got["competence"] == analysis.steps_to_competence(frame)
    assert np.isnan(got["departure"])  # no R' column: a baseline's run
    assert got["final_hit"] == 0.0 and got["reward@300"] == pytest.approx(0.8)
    assert got["hit@100"] == pytest.approx(34 / 100)
    assert np.isnan(got["reward@600"])


def test_figure5_probes_read_a_trained_network(tmp_path: Path) -> None:
    r = rrl.run("collision", seed=0, steps=400)
    r.save(tmp_path / "run")
    table = claims.figure5_table([tmp_path / "run"])
    assert list(table["situation"]) == [p.situation for p in claims.PROBES]
    assert table["as the paper"].str.match(r"^[01]/1$").all()


def test_steps_until_read_as_the_censored_median_and_how_many_got_there() -> None:
    assert claims.fmt_steps(np.array([100.0, 300.0, np.nan])) == "300 (2/3 seeds)"
    assert claims.fmt_steps(np.array([np.nan, np.nan])) == "never (0/2 seeds)"
    assert claims.fmt_iqm(np.array([np.nan])) == "—"
    # the claims aggregate with the library's statistics, not copies of their own
    assert claims.iqm_ci is analysis.stats.iqm_ci
    assert claims.censored_median is analysis.stats.censored_median
