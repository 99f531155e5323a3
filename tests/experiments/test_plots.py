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
    # R and R' above, the hits per 100 steps below, for each panel
    assert len(fig.axes) == (4 if shape == "variants" else 2)
    labels = [line.get_label() for line in fig.axes[0].get_lines()]
    assert labels[:2] == ["actual R", "internal R'"]
    _assert_image(tmp_path / "r.png")


def test_reinforcement_curves_band_spans_the_seeds(sweep: pd.DataFrame) -> None:
    fig = plots.reinforcement_curves(sweep, window=10)
    assert len(fig.axes[0].collections) == 2  # one IQR band per curve
    assert len(fig.axes[1].collections) == 1  # and one for the hits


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
    assert [ax.get_xlabel() for ax in visible] == [
        "learning rate \u03b1 of W",
        "speed (m/s)",
        "network: beta",  # a field without words of its own: its section and name
    ]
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


# ----------------------------------------------------------------------------- readable alone


def _texts(fig: Figure) -> dict[str, Any]:
    """Every text a reader sees: the heading, panel titles, axis labels, legend entries
    and legend titles."""
    legends = [*fig.legends, *(ax.get_legend() for ax in fig.axes if ax.get_legend())]
    return {
        # wrapped to the figure's width: compared as one line
        "heading": " ".join(fig._suptitle.get_text().split()) if fig._suptitle else "",
        "titles": [ax.get_title() for ax in fig.axes if ax.get_visible()],
        "xlabels": [ax.get_xlabel() for ax in fig.axes if ax.get_visible()],
        "ylabels": [ax.get_ylabel() for ax in fig.axes if ax.get_visible()],
        "legend": [t.get_text() for lg in legends for t in lg.get_texts()],
        "legend_titles": [lg.get_title().get_text() for lg in legends],
    }


def _assert_nothing_covered(fig: Figure) -> None:
    """No legend overlaps a panel, and the heading overlaps neither."""
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()  # type: ignore[attr-defined]
    panels = [ax.get_window_extent(renderer) for ax in fig.axes if ax.get_visible()]
    boxes = [lg.get_window_extent(renderer) for lg in fig.legends]
    if fig._suptitle is not None:
        boxes.append(fig._suptitle.get_window_extent(renderer))
    for box in boxes:
        for panel in panels:
            assert not box.overlaps(panel), (box, panel)


def test_the_reinforcement_figure_names_its_run_the_hits_and_its_window(
    sweep: pd.DataFrame,
) -> None:
    fig = plots.reinforcement_curves(sweep, window=20, title="collision, preset robust")
    t = _texts(fig)
    assert t["heading"].startswith("Reinforcement and hits over time: collision, preset robust")
    assert "seeds 0-2" in t["heading"]
    assert "actual R (the teacher's)" in t["legend"]
    assert "internal R' (the predictor's)" in t["legend"]
    assert any(e.startswith("hits per 100 steps") for e in t["legend"])
    assert "25-75% of seeds" in t["legend"]
    # the window and the statistics are the legend's title, outside the panels
    assert t["legend_titles"] == [
        "R, R': trailing mean of 20 steps, median of 3 seeds; hits: mean of 3 seeds"
    ]
    _assert_nothing_covered(fig)
    assert "R per step\n(mean of last 20)" in t["ylabels"] and "hits per\n100 steps" in t["ylabels"]
    assert set(t["xlabels"]) >= {"control step"}
    assert not [text for ax in fig.axes for text in ax.texts]  # no notes inside a panel


def test_the_reinforcement_figure_shows_hits_a_median_r_hides() -> None:
    # two seeds never hit, one hits on every fifth step: the median R is flat, the hits are not
    runs = []
    for seed in range(3):
        df = _run(seed)
        df["hit"] = (np.arange(len(df)) % 5 == 0) if seed == 2 else False
        df["reward"] = np.where(df["hit"], -1.0, 0.8)
        runs.append(df)
    fig = plots.reinforcement_curves(pd.concat(runs, ignore_index=True), window=50)
    top, hits = fig.axes
    r_median = top.get_lines()[0].get_ydata()
    assert np.allclose(r_median[60:], 0.8)
    per_100 = hits.get_lines()[0].get_ydata()
    assert per_100[-1] == pytest.approx(20 / 3)  # 20 hits in the last 100, mean of 3 seeds


def test_sweep_panels_are_titled_in_words() -> None:
    data = pd.concat(
        [
            _run(0, variant="teacher.policy=policy1"),
            _run(1, variant="teacher.policy=policy3b"),
            _run(2, variant="network.alpha=0.2,car.speed=0.3"),
        ]
    )
    for fig in (plots.reinforcement_curves(data), plots.action_frequencies(data)):
        titles = _texts(fig)["titles"]
        assert "teacher: policy 1" in titles and "teacher: policy 3B" in titles
        assert "learning rate \u03b1 of W = 0.2; speed (m/s) = 0.3" in titles
        assert not any("=policy" in t for t in titles)


def test_variant_titles() -> None:
    from rrl.plots._common import variant_title

    assert variant_title("teacher.policy=exploration") == "teacher: exploration"
    assert variant_title("arena.name=lab") == "arena: lab"
    assert variant_title("base") == "as configured"
    assert variant_title("`paper` preset") == "`paper` preset"  # the study's own labels


def test_the_actions_figure_spells_out_the_six_actions(sweep: pd.DataFrame) -> None:
    fig = plots.action_frequencies(sweep, window=50, title="collision, preset robust")
    t = _texts(fig)
    expected = [f"{n}: {d}" for n, d in zip(rrl.ACTIONS, rrl.ACTION_DESCRIPTIONS, strict=True)]
    assert sorted(t["legend"]) == sorted(expected)
    assert "LF: left forward" in t["legend"] and "RR: right reverse" in t["legend"]
    assert t["heading"].startswith("Actions chosen over time: collision, preset robust")
    assert "seeds 0-2" in t["heading"]
    assert t["legend_titles"] == ["action (trailing 50 steps, mean of 3 seeds)"]
    assert t["xlabels"] == ["control step"] and t["ylabels"] == ["share of the last 50 steps"]
    _assert_nothing_covered(fig)


def test_the_paths_figure_keys_every_mark(sweep: pd.DataFrame) -> None:
    pillar = {"kind": "box", "center": [1.0, 3.0], "half_extents": [0.2, 0.2], "layer": "both"}
    fig = plots.paths(sweep, [*ARENA, pillar], BOUNDS, seed=1, title="collision, preset robust")
    t = _texts(fig)
    for entry in (
        "path",
        "start of the steps",
        "end of the steps",
        "a reverse move (LR, SR, RR)",
        "hit (bumper touching)",
    ):
        assert entry in t["legend"], entry
    assert any(e.startswith("wall or full-height obstacle") for e in t["legend"])
    assert any(e.startswith("low obstacle") for e in t["legend"])
    assert any(e.startswith("overhang") for e in t["legend"])
    assert not any("wall / full height" in e for e in t["legend"])
    assert t["heading"] == (
        "The car's path before and after learning: collision, preset robust, seed 1"
    )
    assert t["xlabels"] == ["x (m)", "x (m)"] and t["ylabels"][0] == "y (m)"
    _assert_nothing_covered(fig)
    assert t["titles"][0] == "A: first 100 steps, steps 0-99 (" + t["titles"][0].split("(")[1]


def test_an_arena_of_walls_alone_says_wall(sweep: pd.DataFrame) -> None:
    fig = plots.paths(sweep, ARENA[:4], BOUNDS)
    legend = _texts(fig)["legend"]
    assert "wall" in legend and not any(e.startswith("wall or") for e in legend)


def test_reverse_moves_are_drawn_where_the_car_reversed() -> None:
    from rrl.plots._motion import _reverse_segments

    df = pd.DataFrame({"x": [0.0, 1.0, 2.0, 1.5], "y": 0.0, "action": [0, 1, 4, 3]})
    segments = _reverse_segments(df)
    assert [s[:, 0].tolist() for s in segments] == [[1.0, 2.0], [2.0, 1.5]]


def test_the_activity_figure_names_its_axes(tmp_path: Path) -> None:
    g = np.random.default_rng(0).random((50, 30))
    fig = plots.activity_raster(g, title="collision, preset robust, seed 0")
    t = _texts(fig)
    assert t["heading"] == "Feature activity over time: collision, preset robust, seed 0"
    assert t["xlabels"][0] == "control step"
    assert t["ylabels"][0] == "feature detector (its place in the 1-D field)"
    assert "activity G" in t["ylabels"]  # the colour bar


def test_save_all_titles_every_figure_with_the_run(sweep: pd.DataFrame, tmp_path: Path) -> None:
    from matplotlib.figure import Figure as Fig

    drawn: list[Fig] = []
    original = Fig.savefig

    def keep(self: Fig, *args: Any, **kwargs: Any) -> None:
        drawn.append(self)
        original(self, *args, **kwargs)

    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(Fig, "savefig", keep)
        cfg = rrl.load_config("collision", seed=4)
        plots.save_all(
            sweep,
            None,
            ARENA,
            BOUNDS,
            tmp_path,
            g_history=np.zeros((10, 5)),
            title=plots.run_title(cfg),
        )
    assert plots.run_title(cfg) == "collision, preset robust, seed 4, arena room"
    assert len(drawn) == 4
    for fig in drawn:
        assert "collision, preset robust, seed 4, arena room" in _texts(fig)["heading"]


def test_study_figures_speak_in_words(tmp_path: Path) -> None:
    from rrl.plots import study_figures

    rows = [
        {
            "group": "sensitivity",
            "experiment": "collision",
            "axis": axis,
            "value": v,
            "preset": p,
            "seed": s,
            "final_hit": 0.01 * s,
        }
        for axis in ("network.mu", "car.speed")
        for v in (0.1, 0.2)
        for p in ("paper", "fast-predictor")
        for s in range(3)
    ]
    fig = study_figures.sensitivity(
        pd.DataFrame(rows), "collision", "final_hit", tmp_path / "s.png"
    )
    t = _texts(fig)
    assert "predictor rate \u03bc" in t["xlabels"] and "speed (m/s)" in t["xlabels"]
    assert "network.mu" not in " ".join(t["titles"] + t["xlabels"])
    assert t["legend"] == ["`paper`", "`fast-predictor`"]
    assert "IQM of 3 seeds" in t["legend_titles"][0]
    assert t["heading"].startswith("Sensitivity, collision: hit rate over the last 200 steps")
    table = pd.DataFrame(
        [
            {
                "experiment": "collision",
                "method": m,
                "seed": s,
                "final_hit": 0.1,
                "final_reward": 0.5,
            }
            for m in ("rrl, paper", "random policy")
            for s in range(3)
        ]
    )
    fig = study_figures.methods(table, "collision", tmp_path / "m.png")
    t = _texts(fig)
    assert t["xlabels"] == ["share of steps with a hit", "reward per step"]
    assert "IQM over 3 seeds" in t["heading"] and "95% bootstrap interval" in t["heading"]


def test_the_animation_names_its_run_and_keys_the_car(
    sweep: pd.DataFrame, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    from matplotlib.figure import Figure as Fig

    made: list[Fig] = []
    original = Fig.text

    def text(self: Fig, *args: Any, **kwargs: Any) -> Any:
        made.append(self)
        return original(self, *args, **kwargs)

    monkeypatch.setattr(Fig, "text", text)
    plots.animate(sweep, ARENA, BOUNDS, tmp_path / "a.gif", every=100, title="collision", seed=1)
    words = [t.get_text() for t in made[0].texts]
    assert words[0] == "The car learning: collision, seed 1"
    assert words[1].startswith("yellow: the car") and "red: a hit" in words[1]
    title = made[0].axes[0].get_title()
    assert any(f"({d})" in title for d in rrl.ACTION_DESCRIPTIONS)  # the action spelled out


def test_panels_of_different_seed_counts_say_so_in_the_legend() -> None:
    # One panel of 2 seeds beside one of 3: "median of 3 seeds" would misstate the first.
    data = pd.concat(
        [_run(s, variant="teacher.policy=policy1") for s in range(2)]
        + [_run(s, variant="teacher.policy=policy3b") for s in range(3)],
        ignore_index=True,
    )
    t = _texts(plots.reinforcement_curves(data, window=20))
    assert t["legend_titles"] == [
        "R, R': trailing mean of 20 steps, median of 2-3 seeds (per panel); "
        "hits: mean of 2-3 seeds (per panel)"
    ]
    fig = plots.action_frequencies(data, window=20)
    seen = _texts(fig)["legend_titles"] + [t.get_text() for t in fig.texts]
    assert any("mean of 2-3 seeds (per panel)" in s for s in seen), seen
