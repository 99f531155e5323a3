"""Tests of rrl.plots: every figure draws something, files are real images, Figure 5's table."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest

pytest.importorskip("pandas")
pytest.importorskip("matplotlib")

import pandas as pd
from matplotlib.figure import Figure
from matplotlib.image import imread
from PIL import Image

import rrl
from rrl import plots

BOUNDS = ((0.0, 0.0), (6.0, 4.0))
ARENA: list[dict[str, Any]] = [
    {"kind": "segment", "a": [0.0, 0.0], "b": [6.0, 0.0], "layer": "both"},
    {"kind": "segment", "a": [6.0, 0.0], "b": [6.0, 4.0], "layer": "both"},
    {"kind": "segment", "a": [6.0, 4.0], "b": [0.0, 4.0], "layer": "both"},
    {"kind": "segment", "a": [0.0, 4.0], "b": [0.0, 0.0], "layer": "both"},
    {
        "kind": "box",
        "center": [2.0, 2.0],
        "half_extents": [0.3, 0.2],
        "rotation": 0.4,
        "layer": "floor",
    },
    {"kind": "box", "center": [4.5, 1.0], "half_extents": [0.5, 0.4], "layer": "tall"},
    {"shape": "circle", "center": [4.0, 3.0], "radius": 0.05, "layer": "floor"},
]


def _run(seed: int, steps: int = 300, variant: str | None = None) -> pd.DataFrame:
    """A random walk in the 6 x 4 m box with a reward that improves over time."""
    rng = np.random.default_rng(seed)
    heading = np.cumsum(rng.normal(0.0, 0.4, steps))
    x = np.clip(3.0 + np.cumsum(0.1 * np.cos(heading)), 0.2, 5.8)
    y = np.clip(2.0 + np.cumsum(0.1 * np.sin(heading)), 0.2, 3.8)
    hit = (x <= 0.2) | (x >= 5.8) | (y <= 0.2) | (y >= 3.8)
    reward = np.where(hit, -1.0, 0.8)
    df = pd.DataFrame(
        {
            "step": np.arange(steps),
            "reward": reward,
            "r_internal": reward - np.linspace(0.8, 0.1, steps) + rng.normal(0, 0.05, steps),
            "prediction": np.linspace(0.0, 0.7, steps),
            "action": rng.integers(0, 6, steps),
            "hit": hit,
            "bumper_front": hit & (rng.random(steps) < 0.5),
            "bumper_rear": np.zeros(steps, dtype=bool),
            "x": x,
            "y": y,
            "heading": heading,
            **{f"sonar_{s}": rng.uniform(0.0, 3.0, steps) for s in plots.SONARS},
            "stage": (np.arange(steps) >= steps // 2).astype(int),
            "episode": np.arange(steps) // 120,
            "n_winners": rng.integers(1, 5, steps),
            "seed": seed,
        }
    )
    if variant is not None:
        df["variant"] = variant
    return df


@pytest.fixture(scope="module")
def sweep() -> pd.DataFrame:
    return pd.concat([_run(s) for s in range(3)], ignore_index=True)


@pytest.fixture(scope="module")
def state() -> dict[str, np.ndarray]:
    rng = np.random.default_rng(1)
    n_in, n_feat, n_act = 22, 40, 6
    mask_in = rng.random((n_in, n_feat)) < 0.4
    mask_in[0, :] = True  # every column connected to something
    w_in = np.where(mask_in, rng.random((n_in, n_feat)), 0.0)
    w_in[0, 7] = 50.0  # feature 7 listens to the front bumper
    w_in /= w_in.sum(axis=0, keepdims=True)
    w_out = rng.random((n_feat, n_act))
    w_out[7] = [0.0, 0.0, 0.0, 0.0, 5.0, 0.0]  # and votes straight reverse
    w_out /= w_out.sum(axis=1, keepdims=True)
    solid = np.zeros(n_feat)
    solid[[7, 3, 11, 20, 30, 35]] = [9.0, 5.0, 4.0, 3.0, 2.0, 1.0]
    return {
        "w_in": w_in.astype(np.float32),
        "mask_in": mask_in,
        "w_out": w_out.astype(np.float32),
        "solid": solid.astype(np.float32),
        "g": np.zeros(n_feat, dtype=np.float32),
    }


def _assert_image(path: Path) -> None:
    assert path.stat().st_size > 0
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert float(np.std(imread(path))) > 0.0


# ----------------------------------------------------------------------------- figures


@pytest.mark.parametrize("shape", ["single", "seeds", "variants"])
def test_reinforcement_curves_draws_both_curves(
    sweep: pd.DataFrame, tmp_path: Path, shape: str
) -> None:
    data = {
        "single": _run(0).drop(columns="seed"),
        "seeds": sweep,
        "variants": pd.concat([_run(0, variant="3A"), _run(1, variant="3B")]),
    }[shape]
    fig = plots.reinforcement_curves(data, window=20, path=tmp_path / "r.png", title="t")
    assert isinstance(fig, Figure)
    assert len(fig.axes) == (2 if shape == "variants" else 1)
    labels = [line.get_label() for line in fig.axes[0].get_lines()]
    assert labels[:2] == ["actual R", "internal R'"]
    _assert_image(tmp_path / "r.png")


def test_reinforcement_curves_band_spans_the_seeds(sweep: pd.DataFrame) -> None:
    fig = plots.reinforcement_curves(sweep, window=10)
    assert len(fig.axes[0].collections) == 2  # one IQR band per curve


def test_reinforcement_curves_rejects_unknown_stat(sweep: pd.DataFrame) -> None:
    with pytest.raises(ValueError, match="stat"):
        plots.reinforcement_curves(sweep, stat="mode")


def test_paths_draws_two_panels_with_hits(sweep: pd.DataFrame, tmp_path: Path) -> None:
    fig = plots.paths(sweep, ARENA, BOUNDS, first=100, last=100, path=tmp_path / "p.png")
    assert isinstance(fig, Figure)
    a, b = fig.axes
    assert a.get_title().startswith("A: first 100 steps")
    assert b.get_title().startswith("B: last 100 steps")
    _assert_image(tmp_path / "p.png")


def test_paths_takes_bounds_from_an_arena_object(sweep: pd.DataFrame) -> None:
    rrl = pytest.importorskip("rrl")
    arena = rrl.Arena.builtin("lab")
    fig = plots.paths(sweep, arena, None, seed=2)
    (x0, _), (x1, _) = arena.bounds
    lo, hi = fig.axes[0].get_xlim()
    assert lo <= x0 and hi >= x1


def test_paths_rejects_an_unknown_seed(sweep: pd.DataFrame) -> None:
    with pytest.raises(ValueError, match="seed"):
        plots.paths(sweep, ARENA, BOUNDS, seed=99)


def test_activity_raster_downsamples(tmp_path: Path) -> None:
    g = np.random.default_rng(0).random((500, 30))
    fig = plots.activity_raster(g, path=tmp_path / "g.png", max_steps=100)
    (image,) = fig.axes[0].get_images()
    assert np.asarray(image.get_array()).shape == (30, 100)
    _assert_image(tmp_path / "g.png")


def test_activity_raster_rejects_a_vector() -> None:
    with pytest.raises(ValueError, match="steps, n_feat"):
        plots.activity_raster(np.zeros(5))


def test_action_frequencies_stack_to_one(sweep: pd.DataFrame, tmp_path: Path) -> None:
    fig = plots.action_frequencies(sweep, window=50, path=tmp_path / "a.png")
    assert isinstance(fig, Figure)
    top = np.asarray(fig.axes[0].collections[-1].get_paths()[0].vertices)[:, 1]
    assert np.isclose(top.max(), 1.0)
    _assert_image(tmp_path / "a.png")


def test_animate_writes_a_gif_with_frames(sweep: pd.DataFrame, tmp_path: Path) -> None:
    out = plots.animate(sweep, ARENA, BOUNDS, tmp_path / "car.gif", every=15, tail=10)
    assert out == tmp_path / "car.gif"
    with Image.open(out) as gif:
        assert gif.n_frames == 20


# ----------------------------------------------------------------------------- Figure 5


def test_input_names_default_coding() -> None:
    names = plots.input_names()
    assert len(names) == 22
    assert names[:2] == ["front bumper", "rear bumper"]
    assert names[2:6] == [
        "near-range left sonar",
        "mid-range left sonar",
        "far-range left sonar",
        "max-range left sonar",
    ]
    assert names[7] == "mid-range forward sonar"
    assert names[-1] == "max-range rear sonar"


@pytest.mark.parametrize(
    ("k", "index", "expected"),
    [(7, 2 + 7 + 3, "forward sonar ≈1.5 m"), (2, 2, "left sonar ≈0 m"), (3, 4, "left sonar ≈3 m")],
)
def test_input_names_other_codings(k: int, index: int, expected: str) -> None:
    names = plots.input_names(k)
    assert len(names) == 2 + 5 * k
    assert names[index] == expected


def test_input_names_rejects_one_unit() -> None:
    with pytest.raises(ValueError, match="units_per_sonar"):
        plots.input_names(1)


def test_feature_table_ranks_by_solid(state: dict[str, np.ndarray]) -> None:
    df = plots.feature_table(state, n=5)
    assert list(df.columns) == [
        "rank",
        "feature",
        "solid",
        "inputs",
        "input_weights",
        "actions",
        "action_weights",
    ]
    assert df.attrs["ranked_by"] == "solid"
    assert list(df["feature"]) == [7, 3, 11, 20, 30]
    top = df.iloc[0]
    assert top["inputs"][0] == "front bumper"
    assert top["actions"] == ("SR",)
    names = set(plots.input_names())
    assert all(set(row) <= names for row in df["inputs"])
    assert all(set(row) <= set(plots.ACTION_NAMES) and row for row in df["actions"])


def test_feature_table_falls_back_to_concentration(state: dict[str, np.ndarray]) -> None:
    untrained = {**state, "solid": np.zeros_like(state["solid"])}
    df = plots.feature_table(untrained, n=3)
    assert df.attrs["ranked_by"] == "concentration"
    assert len(df) == 3
    assert 7 in set(df["feature"])  # the most concentrated column and row


def test_feature_table_markdown(state: dict[str, np.ndarray]) -> None:
    text = plots.feature_table_markdown(plots.feature_table(state, n=2))
    lines = text.strip().splitlines()
    assert len(lines) == 4
    assert "front bumper" in lines[2]
    assert "SR straight reverse" in lines[2]


def test_feature_table_rejects_wrong_names(state: dict[str, np.ndarray]) -> None:
    with pytest.raises(ValueError, match="input names"):
        plots.feature_table(state, names=["a", "b"])


# ----------------------------------------------------------------------------- save_all


def test_save_all_writes_every_file(
    sweep: pd.DataFrame, state: dict[str, np.ndarray], tmp_path: Path
) -> None:
    g = np.random.default_rng(0).random((300, 40))
    out = plots.save_all(
        sweep, state, ARENA, BOUNDS, tmp_path / "figs", g_history=g, gif=True, max_frames=10
    )
    assert set(out) == {"reinforcement", "paths", "actions", "activity", "features", "animation"}
    for key in ("reinforcement", "paths", "actions", "activity"):
        assert out[key].name == f"{key}.png"
        _assert_image(out[key])
    assert out["features"].read_text().startswith("| # | feature |")
    with Image.open(out["animation"]) as gif:
        assert gif.n_frames > 1


def test_save_all_skips_what_it_lacks(sweep: pd.DataFrame, tmp_path: Path) -> None:
    out = plots.save_all(sweep, None, ARENA, BOUNDS, tmp_path)
    assert set(out) == {"reinforcement", "paths", "actions"}


def test_the_study_figures_draw_one_panel_per_axis_and_one_bar_per_method(
    tmp_path: Path,
) -> None:
    from rrl.plots import study_figures

    rows = [
        {
            "group": "sensitivity",
            "experiment": "collision",
            "axis": axis,
            "preset": preset,
            "value": value,
            "final_hit": 0.1 * value + seed / 100,
            "seed": seed,
        }
        for axis in ("network.alpha", "car.speed", "network.beta")
        for preset in ("paper", "fast-predictor")
        for value in (1.0, 2.0)
        for seed in range(4)
    ]
    fig = study_figures.sensitivity(
        pd.DataFrame(rows), "collision", "final_hit", tmp_path / "s.png"
    )
    visible = [ax for ax in fig.axes if ax.get_visible()]
    assert [ax.get_title() for ax in visible] == ["network.alpha", "car.speed", "network.beta"]
    assert (tmp_path / "s.png").stat().st_size > 1000
    table = pd.DataFrame(
        [
            {"experiment": "collision", "method": m, "seed": s, "final_hit": h, "final_reward": -h}
            for m, h in (("rrl", 0.02), ("random policy", 0.3))
            for s in range(5)
        ]
    )
    fig = study_figures.methods(table, "collision", tmp_path / "m.png")
    labels = [t.get_text() for t in fig.axes[0].get_yticklabels()]
    assert labels == ["rrl", "random policy"]
    bars = [p.get_width() for p in fig.axes[0].patches]
    assert bars == pytest.approx([0.02, 0.3])


def test_draw_arena_draws_a_shipped_arena_and_names_missing_bounds() -> None:
    fig = Figure()
    ax = fig.subplots()
    plots.draw_arena(ax, rrl.Arena.builtin("lab"))
    assert ax.patches, "no obstacle or bounds drawn"
    assert ax.get_aspect() == 1.0
    with pytest.raises(rrl.InvalidArena, match="bounds"):
        plots.draw_arena(ax, [{"kind": "circle", "centre": (1.0, 1.0), "radius": 0.1}])
