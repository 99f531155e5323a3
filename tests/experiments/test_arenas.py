"""rrl.arenas: seeded arena families, their free cells, and their use in envs and runs."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env
from hypothesis import given, settings
from hypothesis import strategies as st

import rrl
from rrl import cli
from rrl.experiment import load_config

FAMILIES = rrl.arenas.FAMILIES


def test_families_are_listed_and_exported() -> None:
    assert FAMILIES == ("furnished", "maze", "hall", "forest", "polygon")
    assert rrl.Arena.families() == list(FAMILIES)
    assert "arenas" in rrl.__all__


def test_seed_split_is_disjoint() -> None:
    assert len(rrl.arenas.TUNE_SEEDS) == len(rrl.arenas.REPORT_SEEDS) == 100
    assert not set(rrl.arenas.TUNE_SEEDS) & set(rrl.arenas.REPORT_SEEDS)


@pytest.mark.parametrize("name", FAMILIES)
def test_same_name_and_seed_give_the_same_arena(name: str) -> None:
    a = rrl.arenas.family(name, seed=3)
    assert a == rrl.arenas.family(name, 3) == rrl.Arena.family(name, 3)
    assert a.obstacles() == rrl.arenas.family(name, 3).obstacles()
    assert a != rrl.arenas.family(name, 4)
    assert a.name == f"{name}-3"
    assert a.description.startswith(f"{name} family, seed 3: ")
    assert "pose" in a.starts()[0]


@pytest.mark.parametrize("name", FAMILIES)
def test_free_cells_of_a_family_arena(name: str) -> None:
    a = rrl.arenas.family(name, 5)
    cells = a.free_cells(0.5)
    assert cells.dtype == np.float32 and cells.ndim == 2 and cells.shape[1] == 2
    assert len(cells) >= 8
    assert not any(a.point_blocked(float(x), float(y)) for x, y in cells)


def test_a_polygon_rooms_outside_cells_are_not_free() -> None:
    shapes = [rrl.arenas.family("polygon", s) for s in range(20)]
    for a in shapes:
        (_, _), (nx, ny) = a.cell_grid(0.5)
        assert len(a.free_cells(0.5)) < nx * ny, a.name


@settings(max_examples=60, deadline=None)
@given(name=st.sampled_from(FAMILIES), seed=st.integers(0, 2**64 - 1))
def test_any_seed_gives_an_arena_a_car_can_start_in(name: str, seed: int) -> None:
    a = rrl.arenas.family(name, seed)
    world = rrl.World(a, seed=0)
    for action in (1, 0, 2, 4, 3, 5) * 3:
        world.step(action)
    (x0, y0), (x1, y1) = a.bounds
    x, y, _ = world.pose
    assert x0 < x < x1 and y0 < y < y1
    assert len(a.free_cells()) >= 8


@pytest.mark.parametrize(
    ("call", "exc", "match"),
    [
        (lambda: rrl.arenas.family("attic", 1), rrl.InvalidArena, "attic.*furnished, maze"),
        (lambda: rrl.arenas.family("maze", -1), OverflowError, None),
        (lambda: rrl.arenas.family("maze", 2**64), OverflowError, None),
    ],
)
def test_bad_family_calls_are_named(call: Any, exc: type[Exception], match: str | None) -> None:
    with pytest.raises(exc, match=match):
        call()


# ---- envs ----------------------------------------------------------------------------


def rollout(env: gym.Env[Any, Any], seed: int, n: int = 150) -> list[Any]:
    obs, info = env.reset(seed=seed)
    env.action_space.seed(seed)
    return [(obs, info)] + [env.step(env.action_space.sample()) for _ in range(n)]


@pytest.mark.parametrize("name", FAMILIES)
def test_gym_make_takes_a_family_arena(name: str) -> None:
    arena = rrl.arenas.family(name, seed=3)
    env = gym.make(rrl.ENV_ID, arena=arena)
    assert env.unwrapped.arena == arena  # type: ignore[attr-defined]
    check_env(env.unwrapped)


@pytest.mark.parametrize("name", FAMILIES)
def test_same_seed_same_rollout_on_a_family_arena(name: str) -> None:
    a = rollout(gym.make(rrl.ENV_ID, arena=rrl.arenas.family(name, 7)), seed=11)
    b = rollout(gym.make(rrl.ENV_ID, arena=rrl.arenas.family(name, 7)), seed=11)
    assert gym.utils.env_checker.data_equivalence(a, b, exact=True)


# ---- experiment files ----------------------------------------------------------------


def test_an_experiment_takes_a_family_and_seed() -> None:
    cfg = load_config({"arena": {"family": "maze", "seed": 3}, "steps": 5})
    assert cfg.arena_spec() == rrl.arenas.family("maze", 3)
    assert len(rrl.run(cfg).metrics) == 5


@pytest.mark.parametrize(
    ("arena", "match"),
    [
        ({"family": "maze"}, "needs `seed`"),
        ({"seed": 3}, "set `family` too"),
        ({"family": "maze", "seed": 3, "random_seed": 1}, "not both"),
        ({"family": "attic", "seed": 3}, "unknown arena family `attic`; families: furnished"),
        ({"family": "maze", "seed": -1}, "arena.seed"),
    ],
)
def test_bad_family_configs_name_the_field(arena: dict[str, Any], match: str) -> None:
    with pytest.raises(rrl.InvalidConfig, match=match):
        load_config({"arena": arena})


def test_cli_run_on_a_family_through_overrides(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "maze"
    args = ["run", "collision", "--steps", "20", "--no-plots", "--out", str(out)]
    assert cli.main([*args, "--set", "arena.family=maze", "--set", "arena.seed=4"]) == 0
    assert "20 steps" in capsys.readouterr().out
    run = rrl.load(out)
    assert run.config.arena.family == "maze" and run.config.arena.seed == 4
    assert run.world().arena == rrl.arenas.family("maze", 4)


def test_the_modules_doctest_holds() -> None:
    import doctest

    assert doctest.testmod(rrl.arenas).failed == 0
