"""Closed-loop runs: metrics, determinism, save/load, Python teachers, learning."""

from __future__ import annotations

import hashlib
import json
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

import rrl
from rrl import run_folder
from rrl.runs import COLUMNS, load


def test_run_metrics_have_one_row_per_step_and_the_documented_columns() -> None:
    r = rrl.run("collision", seed=1, steps=300)
    m = r.metrics
    assert list(m.columns) == list(COLUMNS) and len(m) == 300
    assert set(m["action"].unique()) <= set(range(6))
    assert set(m["reward"].unique()) <= {-1.0, 0.8}  # policy 3B
    assert (m["reward"] == -1.0).equals(m["hit"])
    assert (m["hit"] == (m["bumper_front"] | m["bumper_rear"])).all()
    assert m["r_internal"].iloc[0] == 0.0  # nothing learned on the first step
    assert isinstance(r.network, rrl.Network) and r.config.seed == 1


def test_same_seed_same_run_and_different_seed_differs() -> None:
    a = rrl.run("collision", seed=4, steps=200).metrics
    b = rrl.run("collision", seed=4, steps=200).metrics
    c = rrl.run("collision", seed=5, steps=200).metrics
    assert a.equals(b)
    assert not a.equals(c)


def test_save_load_round_trip(tmp_path: Path) -> None:
    r = rrl.run("collision", seed=2, steps=150, record_g=True)
    assert r.g is not None and r.g.shape == (150, r.config.network.n_features)
    r.save(tmp_path / "run")
    back = load(tmp_path / "run")
    assert back.config == r.config
    assert back.metrics.equals(r.metrics)
    for k, v in r.network.state().items():
        np.testing.assert_array_equal(back.network.state()[k], v, err_msg=k)
    assert back.g is not None and np.array_equal(back.g, r.g)
    with pytest.raises(rrl.RrlError, match="not a run directory"):
        load(tmp_path)


def policy3b(action: int, reading: rrl.Reading) -> float:
    return -1.0 if reading.hit else 0.8


def test_a_python_teacher_gives_the_same_run_as_the_rust_one() -> None:
    rust = rrl.run("collision", seed=3, steps=120).metrics
    py = rrl.run("collision", seed=3, steps=120, teacher=policy3b).metrics
    assert rust.equals(py)


def test_episodes_reset_the_car_and_the_traces() -> None:
    m = rrl.run("collision", seed=0, steps=100, episode_steps=40).metrics
    assert list(m["episode"].unique()) == [0, 1, 2]
    assert (m.loc[m["step"].isin([0, 40, 80]), "r_internal"] == 0).all()


def test_staged_teacher_switches_when_the_hit_rate_is_low() -> None:
    m = rrl.run("staged", seed=1, steps=600).metrics
    stages = m["stage"].to_numpy()
    assert stages[0] == 0 and (stages == 1).any(), "the schedule never switched"
    t = int(np.argmax(stages == 1))
    assert t >= 100 and m["hit"].iloc[t - 100 : t].mean() < 0.05
    assert (stages[t:] == 1).all()
    assert set(m["reward"].iloc[t:].unique()) <= {-1.0, 0.3, 0.1, -0.8}  # exploration
    assert set(m["reward"].iloc[:t].unique()) <= {-1.0, 0.8}  # policy 3B


def test_a_python_teacher_cannot_replace_a_staged_schedule() -> None:
    with pytest.raises(rrl.InvalidConfig, match="stages"):
        rrl.run("staged", steps=10, teacher=policy3b)


def test_a_loaded_run_continues_like_the_original(tmp_path: Path) -> None:
    r = rrl.run("collision", seed=6, steps=100)
    r.save(tmp_path / "run")
    back = load(tmp_path / "run")
    x = np.linspace(0, 1, 22, dtype=np.float32)
    assert [r.network.step(x, 0.8) for _ in range(20)] == [
        back.network.step(x, 0.8) for _ in range(20)
    ]


def random_policy_hit_rate(seeds: range, steps: int = 1000) -> float:
    """Mean hit rate of uniformly random actions in `room` (about 0.14)."""
    rates = []
    for seed in seeds:
        world = rrl.World("room", seed=seed)
        rng = np.random.default_rng(seed)
        rates.append(np.mean([world.step(int(rng.integers(6))).hit for _ in range(steps)]))
    return float(np.mean(rates))


def learned_hit_rates(seeds: range, preset: str = "paper") -> list[float]:
    """Hit rate over the last 200 of 1000 steps of policy 3B in `room`, per seed."""
    return [
        float(
            rrl.run("collision", seed=s, steps=1000, preset=preset).metrics["hit"].tail(200).mean()
        )
        for s in seeds
    ]


def test_learning_beats_a_random_policy_on_at_least_8_of_10_seeds() -> None:
    # The statistical learning test: 1000 steps of policy 3B in `room` with the paper's
    # parameters; the hit rate over the last 200 steps must be well below a random
    # policy's (half of it or less) in 8 of 10 seeds. 8 pass since glancing contacts
    # slide (7 before: a car wedged across a corner stayed there; DEVIATIONS.md).
    random_rate = random_policy_hit_rate(range(10))
    learned = learned_hit_rates(range(10))
    assert sum(h <= 0.5 * random_rate for h in learned) >= 8, (random_rate, learned)


def test_learning_beats_a_random_policy_on_most_of_40_seeds() -> None:
    # The same criterion over 40 seeds: 33 of 40 runs end with a hit rate at most half
    # a random policy's (runs are deterministic, so this is a fixed measurement).
    random_rate = random_policy_hit_rate(range(10))
    learned = learned_hit_rates(range(40))
    assert 0.10 < random_rate < 0.2, random_rate
    assert sum(h <= 0.5 * random_rate for h in learned) >= 30, (random_rate, learned)


def test_with_the_robust_preset_learning_beats_a_random_policy_on_8_of_10_seeds() -> None:
    # The default preset: 10 of seeds 0-9 pass, and 40 of seeds 0-39.
    random_rate = random_policy_hit_rate(range(10))
    learned = learned_hit_rates(range(10), preset="robust")
    assert sum(h <= 0.5 * random_rate for h in learned) >= 8, (random_rate, learned)


def test_with_the_fast_predictor_preset_learning_beats_a_random_policy_on_8_of_10_seeds() -> None:
    # The test with the shipped `fast-predictor` preset (the paper's parameters,
    # mu = 0.05; rrl.PRESETS says why): 10 of seeds 0-9 pass, and 40 of seeds 0-39.
    random_rate = random_policy_hit_rate(range(10))
    learned = learned_hit_rates(range(10), preset="fast-predictor")
    assert sum(h <= 0.5 * random_rate for h in learned) >= 8, (random_rate, learned)


def _files(folder: Path) -> set[str]:
    return {p.name for p in folder.iterdir()}


def test_a_run_folder_is_written_whole_with_a_manifest_of_every_file(tmp_path: Path) -> None:
    r = rrl.run("collision", seed=1, steps=60)
    out = r.save(tmp_path / "run")
    manifest = json.loads((out / "manifest.json").read_text())
    assert manifest["config_sha256"] == run_folder.config_hash(r.config.to_dict())
    for name in ("config.json", "metrics.parquet", "network.rrl", "network.npz", "summary.json"):
        data = (out / name).read_bytes()
        entry = manifest["files"][name]
        assert entry["bytes"] == len(data)
        assert entry["sha256"] == hashlib.sha256(data).hexdigest()
    assert _files(tmp_path) == {"run"}, "a temporary folder was left beside the run"


def test_a_different_run_is_not_saved_over_another_unless_asked(tmp_path: Path) -> None:
    out = tmp_path / "run"
    first = rrl.run("collision", seed=1, steps=60, record_g=True)
    first.save(out, extra=lambda d: (d / "figures").mkdir())
    second = rrl.run("collision", seed=2, steps=60)
    with pytest.raises(rrl.RunExists, match=r"holds a different run.*overwrite"):
        second.save(out)
    assert load(out).config.seed == 1 and (out / "g.npy").exists()
    first.save(out)  # the same run again: replaced, nothing lost
    second.save(out, overwrite=True)
    back = load(out)
    assert back.config.seed == 2 and back.metrics.equals(second.metrics)
    # Every file of the old run went with it: its G and its figures.
    assert back.g is None and not (out / "g.npy").exists() and not (out / "figures").exists()


def test_a_run_saved_without_g_over_one_with_it_loads_no_g(tmp_path: Path) -> None:
    # g.npy of the earlier run stayed and was loaded as this run's.
    out = tmp_path / "run"
    rrl.run("collision", seed=3, steps=40, record_g=True).save(out)
    rrl.run("collision", seed=3, steps=40).save(out, overwrite=True)
    assert load(out).g is None and "g.npy" not in _files(out)


def test_files_that_are_not_a_runs_are_never_replaced(tmp_path: Path) -> None:
    (tmp_path / "notes.txt").write_text("mine")
    r = rrl.run("collision", seed=1, steps=30)
    for overwrite in (False, True):
        with pytest.raises(rrl.RunExists, match=r"not a run's.*notes\.txt"):
            r.save(tmp_path, overwrite=overwrite)
    assert (tmp_path / "notes.txt").read_text() == "mine"
    with pytest.raises(rrl.FileError, match="cannot write run folder"):
        r.save("/dev/null/run")


def _rewrite_manifest(folder: Path) -> None:
    """Make the manifest agree with the files again (a damage the checksums miss)."""
    m = json.loads((folder / "manifest.json").read_text())
    for name in m["files"]:
        data = (folder / name).read_bytes()
        m["files"][name] = {"bytes": len(data), "sha256": hashlib.sha256(data).hexdigest()}
    (folder / "manifest.json").write_text(json.dumps(m))


def _truncate(f: Path) -> None:
    f.write_bytes(f.read_bytes()[:100])


def _foreign_columns(folder: Path) -> None:
    m = pd.read_parquet(folder / "metrics.parquet")
    m["from_elsewhere"] = 1.0
    m.to_parquet(folder / "metrics.parquet")
    _rewrite_manifest(folder)


def _other_network(folder: Path) -> None:
    rrl.Network(n_inputs=22, n_features=100).save(folder / "network.rrl")
    _rewrite_manifest(folder)


def _fewer_rows(folder: Path) -> None:
    m = pd.read_parquet(folder / "metrics.parquet")
    m.head(10).to_parquet(folder / "metrics.parquet", index=False)
    _rewrite_manifest(folder)


DAMAGE = {
    "no summary.json": (lambda d: (d / "summary.json").unlink(), "summary.json is missing"),
    "no manifest": (lambda d: (d / "manifest.json").unlink(), "not a whole run"),
    "truncated metrics": (lambda d: _truncate(d / "metrics.parquet"), "metrics.parquet has"),
    "changed network": (
        lambda d: (d / "network.rrl").write_bytes(
            rrl.NetworkConfig.default().network(seed=9).to_bytes()
        ),
        "network.rrl changed",
    ),
    "edited config": (
        lambda d: (d / "config.json").write_text(
            (d / "config.json").read_text().replace('"seed": 4', '"seed": 5')
        ),
        "config.json changed",
    ),
    "bad manifest": (lambda d: (d / "manifest.json").write_text("{"), "manifest.json is not"),
    "foreign columns": (_foreign_columns, "other columns.*from_elsewhere"),
    "a network of another size": (_other_network, "not the network of config.json.*n_features"),
    "fewer rows": (_fewer_rows, "10 rows"),
    "a summary of other things": (
        lambda d: (
            (d / "summary.json").write_text('{"mean_reward": "high"}'),
            _rewrite_manifest(d),
        ),
        "summary.json holds values that are not numbers",
    ),
    "metrics that do not read": (
        lambda d: ((d / "metrics.parquet").write_bytes(b"PAR1 junk"), _rewrite_manifest(d)),
        "metrics.parquet does not read",
    ),
}


@pytest.mark.parametrize("damage", list(DAMAGE))
def test_damaged_run_folders_are_refused_naming_the_folder(tmp_path: Path, damage: str) -> None:
    # They raised FileNotFoundError, pyarrow's ArrowInvalid or JSONDecodeError, or
    # loaded: a folder without summary.json, metrics with foreign columns, a network
    # of another size than the config.
    out = rrl.run("collision", seed=4, steps=50).save(tmp_path / "run")
    mangle, match = DAMAGE[damage]
    mangle(out)
    with pytest.raises(rrl.InvalidRun, match=match) as e:
        load(out)
    assert str(out) in str(e.value)
    if damage != "a network of another size":  # read_metrics does not read the network
        with pytest.raises(rrl.InvalidRun):
            rrl.runs.read_metrics(out)


MARKER_TEACHER = """
import pathlib
pathlib.Path(__file__).with_name("imported").write_text("side effect")
def teach(action, reading):
    return -1.0 if reading.hit else 0.8
"""


def test_a_config_naming_python_code_imports_none_unless_allowed(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    # `[teacher] python = "mod:fn"` imported the module (its side effects ran) before
    # anything was checked.
    (tmp_path / "marked_teacher.py").write_text(MARKER_TEACHER)
    monkeypatch.syspath_prepend(str(tmp_path))
    config = tmp_path / "exp.toml"
    config.write_text('steps = 30\n[teacher]\npython = "marked_teacher:teach"\n')
    cfg = rrl.load_config(config)
    assert cfg.teacher.python == "marked_teacher:teach"
    with pytest.raises(rrl.InvalidConfig, match="allow_python"):
        rrl.run(config)
    with pytest.raises(rrl.InvalidConfig, match="allow_python"):
        rrl.sweep(config, seeds=1, out=tmp_path / "sw", progress=False)
    assert not (tmp_path / "imported").exists(), "the config's module was imported"
    r = rrl.run(config, allow_python=True)
    assert (tmp_path / "imported").exists() and len(r.metrics) == 30
    r.save(tmp_path / "run")
    (tmp_path / "imported").unlink()
    assert load(tmp_path / "run").config.teacher.python == "marked_teacher:teach"
    assert not (tmp_path / "imported").exists(), "loading a run imported its teacher"


@pytest.mark.parametrize("value", [np.float32(0.8), np.float64(0.8), 1, np.int64(0)])
def test_a_python_teacher_may_return_any_real_number(value: object) -> None:
    # np.float32(0.8) was refused ("expected a finite float").
    def teach(action: int, reading: rrl.Reading) -> object:
        return -1.0 if reading.hit else value

    m = rrl.run("collision", seed=3, steps=40, teacher=teach).metrics  # type: ignore[arg-type]
    assert set(m["reward"]) <= {-1.0, float(str(np.float32(value)))}  # type: ignore[arg-type]


@pytest.mark.parametrize(
    ("value", "match"),
    [(1e7, "at most 1e6"), (True, "a number"), ("0.8", "a number"), (float("nan"), "finite")],
)
def test_a_python_teacher_returning_what_the_network_refuses_is_named(
    value: object, match: str
) -> None:
    with pytest.raises(rrl.InvalidInput, match=f"step 0.*{match}"):
        rrl.run("collision", steps=20, teacher=lambda a, r: value)  # type: ignore[arg-type,return-value]


def test_saves_of_one_run_from_many_threads_at_once_all_succeed(tmp_path: Path) -> None:
    # Every save wrote `.summary.json.tmp`: concurrent writers lost each other's file.
    from concurrent.futures import ThreadPoolExecutor

    r = rrl.run("collision", seed=5, steps=30)
    out = tmp_path / "run"
    with ThreadPoolExecutor(4) as pool:
        for f in [pool.submit(r.save, out) for _ in range(40)]:
            f.result()
    assert load(out).metrics.equals(r.metrics)
    assert _files(tmp_path) == {"run"}
