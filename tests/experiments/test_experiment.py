"""Experiment configs: validated before anything runs; errors name the field."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest

import rrl
from rrl import _rrl
from rrl.experiment import (
    CarSpec,
    ExperimentConfig,
    NetworkSpec,
    load_config,
    parse_sets,
    shipped_experiments,
)


def test_shipped_experiments_load_and_defaults_are_the_papers() -> None:
    assert {"collision", "exploration", "policies", "staged"} <= set(shipped_experiments())
    for name in shipped_experiments():
        cfg = load_config(name)
        assert cfg.steps >= 1
    cfg = load_config("collision")
    paper = _rrl.paper_config()
    for k, v in NetworkSpec().model_dump().items():
        assert v == pytest.approx(paper[k], rel=1e-6), k
    rust_car = _rrl.validate_car_config()
    for k, v in CarSpec().model_dump().items():
        expected = rust_car["d_max"] if k == "sonar_d_max" else rust_car[k]
        assert (v if v is not None else rust_car["d_max"]) == pytest.approx(expected, rel=1e-6), k
    assert cfg.n_inputs == 22
    assert load_config("policies").grid == {
        "teacher.policy": ["policy1", "policy2", "policy3a", "policy3b"]
    }


def test_every_field_is_documented() -> None:
    import inspect

    for model in (ExperimentConfig, CarSpec, rrl.NetworkConfig):
        src = inspect.getsource(model)
        names = getattr(model, "model_fields", None) or model.__dataclass_fields__
        for name in names:
            if name in ("arena", "car", "network", "teacher"):
                continue
            after = src.split(f"    {name}:", 1)[1].split("\n", 2)[1]
            assert after.strip().startswith('"""'), f"{model.__name__}.{name}"


BAD = [
    ({"network": {"alpha": -1.0}}, "`alpha`"),
    ({"network": {"alhpa": 0.1}}, "network.alhpa"),
    ({"car": {"speed": -0.3}}, "speed"),
    ({"steps": 0}, "`steps`"),
    ({"teacher": {"policy": "policy9"}}, "policy9"),
    ({"teacher": {"policy": "policy1", "rules": []}}, "only one of"),
    ({"arena": {"name": "no-such-arena"}}, None),
    ({"bogus": 1}, "bogus"),
    ({"grid": {"network.alhpa": [1]}}, "network.alhpa"),
    ({"teacher": {"stages": [{"policy": "policy3b", "until": {"steps": 0}}]}}, None),
]


@pytest.mark.parametrize(("data", "match"), BAD)
def test_bad_configs_name_the_field(data: dict[str, object], match: str | None) -> None:
    with pytest.raises(rrl.RrlError) as info:
        cfg = load_config(data)
        rrl.run(cfg, steps=2)  # some errors (arena files, stages) surface at build time
    if match:
        assert match in str(info.value)


def test_overrides_from_the_command_line(tmp_path: Path) -> None:
    sets = parse_sets(["network.alpha=0.2", "arena.name=lab", "steps=50"])
    assert sets == {"network.alpha": 0.2, "arena.name": "lab", "steps": 50}
    cfg = load_config("collision", **{k.replace(".", "__"): v for k, v in sets.items()})
    assert (cfg.network.alpha, cfg.arena.name, cfg.steps) == (0.2, "lab", 50)
    with pytest.raises(rrl.InvalidConfig, match=r"section\.field=value"):
        parse_sets(["network.alpha"])


def test_config_file_errors(tmp_path: Path) -> None:
    bad = tmp_path / "bad.toml"
    bad.write_text("steps = [\n")
    with pytest.raises(rrl.InvalidConfig, match=r"bad\.toml"):
        load_config(bad)
    with pytest.raises(rrl.InvalidConfig, match="does not exist"):
        load_config(tmp_path / "missing.toml")


def test_relative_arena_paths_are_taken_from_the_config_folder(tmp_path: Path) -> None:
    (tmp_path / "box.toml").write_text(_rrl.Arena.builtin_source("room"))
    (tmp_path / "exp.toml").write_text('steps = 20\n[arena]\nname = "box.toml"\n')
    r = rrl.run(tmp_path / "exp.toml")
    assert len(r.metrics) == 20


def test_car_d_max_sets_the_sonar_range_too() -> None:
    world = rrl.World(**{"arena": "room", **load_config({"car": {"d_max": 5.0}}).car.keywords()})
    assert world.coding.d_max == pytest.approx(5.0)
    assert all(s["d_max"] == pytest.approx(5.0) for s in world.config["sonars"])


def test_override_values_are_parsed_once() -> None:
    cfg = load_config("collision", **parse_sets(['teacher.policy="1"']))  # type: ignore[arg-type]
    assert cfg.teacher.policy == "1"
    cfg = load_config("collision", teacher__policy="3a")
    assert cfg.teacher.schedule()[0][0].rules() == rrl.Teacher.load("policy3a").rules()


def test_bounds_on_seeds_steps_and_recorded_activity() -> None:
    for data in (
        {"seed": 2**64},
        {"steps": 10**9},
        {"arena": {"random_seed": -1}},
        {"steps": 10**7, "record_g": True},
    ):
        with pytest.raises(rrl.InvalidConfig):
            load_config(data)


def test_a_preset_sets_the_network_fields_it_owns_and_explicit_fields_win() -> None:
    fast = rrl.load_config("collision", preset="fast-predictor")
    assert fast.preset == "fast-predictor" and fast.network.mu == 0.05
    assert fast.network.alpha == rrl.load_config("collision").network.alpha
    assert rrl.load_config({"preset": "fast-predictor", "network": {"mu": 0.3}}).network.mu == 0.3
    mine = rrl.load_config("collision", preset="fast-predictor", network__mu=0.02)
    assert mine.network.mu == 0.02
    # switching a resolved config back to the paper's preset restores the paper's mu
    back = rrl.load_config(fast, preset="paper")
    assert back.preset == "paper" and back.network.mu == 0.01


def test_presets_agree_with_network_config_and_robust_is_the_default() -> None:
    robust = rrl.load_config("collision")
    assert robust.preset == "robust" == rrl.config.DEFAULT_PRESET
    assert robust.network.n_features == 500 and robust.network.direct_punishment == 0.3
    assert rrl.load_config({}).network == robust.network  # no file, no preset: the same
    # one word away: the paper's parameters, every field robust changes put back
    paper = rrl.load_config("collision", preset="paper")
    defaults = rrl.NetworkConfig.paper().to_dict()
    assert paper.network.model_dump() == pytest.approx(
        {k: v for k, v in defaults.items() if k not in ("n_inputs", "n_actions")}
    )
    assert rrl.load_config(robust, preset="paper").network == paper.network
    assert rrl.PRESETS["paper"].changes == {}
    assert rrl.NetworkConfig.preset("paper") == rrl.NetworkConfig.paper()
    for name, preset in rrl.PRESETS.items():
        cfg = rrl.NetworkConfig.preset(name)
        for key, value in preset.changes.items():
            assert getattr(cfg, key) == pytest.approx(value)
        cfg.validate()


@pytest.mark.parametrize(
    "make",
    [
        lambda: rrl.load_config("collision", preset="nope"),
        lambda: rrl.load_config({"preset": "nope"}),
        lambda: rrl.NetworkConfig.preset("nope"),
    ],
)
def test_an_unknown_preset_is_refused_by_name(make: Any) -> None:
    with pytest.raises(rrl.InvalidConfig, match="unknown preset `nope`; presets: paper, fast"):
        make()


@pytest.mark.parametrize(
    ("toml", "field"),
    [
        ("steps = true", "`steps`"),
        ("steps = 300.0", "`steps`"),
        ('seed = "3"', "`seed`"),
        ("record_g = 1", "`record_g`"),
        ("[network]\nalpha = true", "`network.alpha`"),
        ('[network]\nalpha = "0.1"', "`network.alpha`"),
        ("[network]\nneighborhood = 5.0", "`network.neighborhood`"),
        ("[network]\nalpha = 1e-50", "`alpha`: too small"),
        ("[car]\nspeed = false", "`car.speed`"),
        ('[teacher]\npython = "os; import this"', "`teacher.python`"),
    ],
)
def test_values_of_the_wrong_type_are_refused_not_coerced(
    tmp_path: Path, toml: str, field: str
) -> None:
    # `steps = true` ran one step, `alpha = true` became 1.0, `alpha = 1e-50` 0.
    exp = tmp_path / "exp.toml"
    exp.write_text(toml + "\n")
    with pytest.raises(rrl.InvalidConfig, match=field):
        load_config(exp)


def test_numpy_numbers_are_plain_values_in_configs_and_overrides() -> None:
    import numpy as np

    cfg = load_config({"steps": np.int64(30)}, network__alpha=np.float64(0.2), seed=np.uint8(3))
    assert (cfg.steps, cfg.network.alpha, cfg.seed) == (30, 0.2, 3)
    with pytest.raises(rrl.InvalidConfig, match="not a number"):
        load_config({"steps": object()})


def test_experiment_files_that_cannot_be_read_are_invalid_config(tmp_path: Path) -> None:
    (tmp_path / "binary.toml").write_bytes(b"steps = \xff\xfe\n")
    for path in (tmp_path, tmp_path / "binary.toml"):
        with pytest.raises(rrl.InvalidConfig, match=str(path.name)):
            load_config(path)


def test_an_override_key_is_checked_against_the_models_fields() -> None:
    from rrl.experiment import apply_overrides, check_key

    check_key("network.alpha")
    check_key("steps")
    with pytest.raises(rrl.InvalidConfig, match=r"`car` has: .*speed"):
        check_key("car.sped")
    with pytest.raises(rrl.InvalidConfig, match="unknown section `netwrok`"):
        apply_overrides({}, {"netwrok.alpha": 0.1})
    # preset first, so that a network field set with it wins over the preset's value
    out = apply_overrides({}, {"network.direct_punishment": 0.5, "preset": "paper"})
    assert out["preset"] == "paper" and out["network"]["direct_punishment"] == 0.5
