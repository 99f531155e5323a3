"""Closed-loop runs: the paper's experiments, one call each.

``rrl.run("experiments/collision.toml", seed=0, steps=2000)`` resolves the config,
builds the world and the network, and runs sense → network step → act → teacher for
``steps`` control steps entirely in Rust (``rrl._rrl.run_loop``, no Python per step).
A teacher written as a Python callable takes the opt-in Python loop of :mod:`rrl.python_teacher`,
which reads the same way and is about ten times slower.

A run directory holds the resolved config (``config.json``), the metrics
(``metrics.parquet``), the trained network as a checkpoint (``network.rrl``: state and
generator, so a loaded run continues exactly) and as numpy arrays (``network.npz``),
``g.npy`` with ``record_g``, ``summary.json``, figures, and ``manifest.json``: the
config's hash and every file's size and checksum. It is written whole or not at all and
never replaces a different run unless asked (:mod:`rrl.run_folder`); :func:`load`
checks it against its manifest and its config before it brings the run back.

A config's ``teacher.python`` names code to import and run; nothing is imported unless
the caller allows it (``allow_python=True``, ``--allow-python``), so that a config file
from someone else runs no code of theirs.
"""

from __future__ import annotations

import io
import json
import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt
import pandas as pd

from . import _rrl, analysis, run_folder
from .errors import InvalidConfig, InvalidRun, RrlError
from .experiment import ExperimentConfig, load_config
from .python_teacher import PythonTeacher, import_teacher, python_loop

__all__ = ["Run", "load", "read_metrics", "run"]

SONAR_COLUMNS = ("sonar_left", "sonar_forward", "sonar_right", "sonar_up", "sonar_rear")
COLUMNS = (
    "step",
    "reward",
    "r_internal",
    "prediction",
    "action",
    "hit",
    "bumper_front",
    "bumper_rear",
    "x",
    "y",
    "heading",
    *SONAR_COLUMNS,
    "stage",
    "episode",
    "n_winners",
    "demonstrated",
)


def world_seed(seed: int) -> int:
    """The world's seed for a run seed: a different stream from the network's
    (which uses ``seed`` itself), so that sonar noise and start poses are not the
    network's noise."""
    return (seed * 0x9E3779B97F4A7C15 + 0x632BE59BD9B4E019) % (1 << 64)


@dataclass
class Run:
    """A finished run: its resolved config, per-step metrics and trained network."""

    config: ExperimentConfig
    metrics: pd.DataFrame
    network: _rrl.Network
    g: npt.NDArray[np.float32] | None = None
    """Feature activity per step (steps x n_features), when ``record_g`` was set."""
    wall_time: float = 0.0
    """Seconds the loop took."""

    def save(
        self,
        path: str | Path,
        *,
        overwrite: bool = False,
        extra: Callable[[Path], None] | None = None,
    ) -> Path:
        """Write the run directory, whole or not at all; returns its path. A folder
        that holds a different run (another config) is replaced only with
        ``overwrite=True``, and then entirely; one holding files that are not a run's
        never (:class:`rrl.RunExists`). ``extra(folder)`` may add what is drawn from
        the run (``figures/``) before the folder is put in place."""

        def fill(out: Path) -> None:
            (out / "config.json").write_text(self.config.to_json() + "\n")
            self.metrics.to_parquet(out / "metrics.parquet", index=False)
            self.network.save(out / "network.rrl")  # checkpoint: state and generator
            state: dict[str, Any] = self.network.state()
            np.savez_compressed(out / "network.npz", allow_pickle=False, **state)
            if self.g is not None:
                np.save(out / "g.npy", self.g, allow_pickle=False)
            (out / "summary.json").write_text(json.dumps(self.summary(), indent=2) + "\n")

        return run_folder.write(path, self.config.to_dict(), fill, overwrite=overwrite, extra=extra)

    def summary(self) -> dict[str, float]:
        """What ``summary.json`` holds: the loop's wall time and :func:`summarize`."""
        arena = _rrl.Arena.load(self.config.arena_spec())
        return {"wall_time": self.wall_time, **summarize(self.metrics, arena=arena)}

    def world(self) -> _rrl.World:
        """A fresh world of this run's arena and car (for drawing)."""
        return _rrl.World(
            self.config.arena_spec(),
            seed=world_seed(self.config.seed),
            **self.config.car.keywords(),
        )


def summarize(
    metrics: pd.DataFrame, last: int = 200, arena: analysis.FreeCells | None = None
) -> dict[str, float]:
    """Headline numbers: mean reward, hit rate overall and over the last ``last`` steps,
    and what the car did at the end (``rrl.analysis``): distance travelled and coverage
    of the floor (``arena``'s free cells) over the last 500 steps, the rocking index of
    the last 200, the longest run of hits in the last 500 and whether that made the run
    ``wedged`` (1.0) or not (0.0)."""
    tail = metrics.tail(last)
    out = {
        "steps": float(len(metrics)),
        "mean_reward": float(metrics["reward"].mean()),
        "final_reward": float(tail["reward"].mean()),
        "hit_rate": float(metrics["hit"].mean()),
        "final_hit_rate": float(tail["hit"].mean()),
        "distance": analysis.distance_travelled(metrics, last=500),
        "rocking": analysis.rocking_index(metrics),
        "hit_streak": float(analysis.longest_hit_streak(metrics)),
        "wedged": float(analysis.wedged(metrics)),
    }
    if arena is not None:
        out["coverage"] = analysis.coverage(metrics, arena)
    return out


def run(
    config: str | Path | Mapping[str, Any] | ExperimentConfig | None = None,
    *,
    seed: int | None = None,
    steps: int | None = None,
    teacher: PythonTeacher | None = None,
    allow_python: bool = False,
    **overrides: Any,
) -> Run:
    """Run one experiment. ``config``: a TOML path, a dict or a config (default: the
    paper's collision avoidance in ``room``). Keyword overrides win over the file:
    ``seed``, ``steps``, and ``section__field=value`` (``network__alpha=0.2``).
    ``teacher``: a Python callable ``f(action, reading) -> float`` (the slow path).
    ``allow_python``: import the config's ``teacher.python`` (refused otherwise: a
    config file must not run code its reader did not allow)."""
    cfg = load_config(config, seed=seed, steps=steps, **overrides)
    if teacher is not None and cfg.teacher.stages is not None:
        raise InvalidConfig("a Python teacher cannot be combined with teacher.stages")
    if teacher is None and cfg.teacher.python is not None and not allow_python:
        raise InvalidConfig(
            f"teacher.python = {cfg.teacher.python!r} imports and runs Python code; "
            "pass allow_python=True (--allow-python) if you trust this config"
        )
    world = _rrl.World(cfg.arena_spec(), seed=world_seed(cfg.seed), **cfg.car.keywords())
    net = _rrl.Network(seed=cfg.seed, **cfg.network_keywords())
    # Imported last, once everything else is checked and built.
    python_teacher = teacher or import_teacher(cfg.teacher.python)
    t0 = time.perf_counter()
    if cfg.demonstration is not None and cfg.demonstration.steps > 0:
        if python_teacher is not None:
            raise InvalidConfig("a demonstration cannot be combined with a Python teacher")
        log = _demonstrated(world, net, cfg)
    elif python_teacher is None:
        log = _rrl.run_loop(
            world, net, cfg.teacher.schedule(), cfg.steps, cfg.episode_steps, cfg.record_g
        )
    else:
        log = python_loop(world, net, python_teacher, cfg)
    wall = time.perf_counter() - t0
    g = log.pop("g", None)
    return Run(cfg, _frame(log), net, g if cfg.record_g else None, wall)


def demonstrator_seed(seed: int) -> int:
    """The seed of a demonstrator's own generator for a run seed (neither the
    network's nor the world's stream)."""
    return (world_seed(seed) ^ 0xD1B54A32D192ED03) % (1 << 64)


def _demonstrated(world: _rrl.World, net: _rrl.Network, cfg: ExperimentConfig) -> dict[str, Any]:
    """The run with ``[demonstration]``: a shipped demonstrator drives the first steps
    in the Rust loop; a recorded drive is replayed first (:func:`rrl.demonstration.replay`),
    then the Rust loop runs the remaining steps with the network driving."""
    from . import demonstration as demo_mod

    demo = cfg.demonstration
    assert demo is not None
    schedule = cfg.teacher.schedule()
    rules = demo_mod.demonstrator_spec(demo.source, cfg.base_dir)
    if rules is not None:
        spec = (rules, demo.steps, demo.reward, demonstrator_seed(cfg.seed))
        return _rrl.run_loop(world, net, schedule, cfg.steps, cfg.episode_steps, cfg.record_g, spec)
    if cfg.record_g:
        raise InvalidConfig("record_g is not kept for a replayed drive (demonstration.source)")
    drive = demo_mod.load_recording(demo.source, cfg.n_inputs, cfg.base_dir)
    first = demo_mod.replay(net, world.coding, schedule[0][0], drive, demo.steps, demo.reward)
    rest = cfg.steps - demo.steps
    if rest == 0:
        return first
    log = _rrl.run_loop(world, net, schedule, rest, cfg.episode_steps, False)
    out: dict[str, Any] = {}
    for k, v in log.items():
        if k == "g":
            continue
        head = np.asarray(first[k])
        tail = np.asarray(v) + 1 if k == "episode" else np.asarray(v)
        out[k] = np.concatenate([head.astype(tail.dtype), tail])
    return out


def _frame(log: dict[str, Any]) -> pd.DataFrame:
    n = len(log["action"])
    sonar = np.asarray(log.pop("sonar"), np.float32).reshape(n, 5)
    cols: dict[str, Any] = {"step": np.arange(n, dtype=np.int64)}
    # The teacher's R as float64 of its shortest decimal (0.8, not 0.800000011920929),
    # so that `metrics.reward == 0.8` means what it says; it is the same f32 value.
    cols["reward"] = np.asarray(log["reward"], np.float32).astype(str).astype(np.float64)
    for k in ("r_internal", "prediction"):
        cols[k] = np.asarray(log[k], np.float32)
    cols["action"] = np.asarray(log["action"], np.int64)
    for k in ("hit", "bumper_front", "bumper_rear"):
        cols[k] = np.asarray(log[k], bool)
    for k in ("x", "y", "heading"):
        cols[k] = np.asarray(log[k], np.float32)
    for i, name in enumerate(SONAR_COLUMNS):
        cols[name] = sonar[:, i]
    for k in ("stage", "episode", "n_winners"):
        cols[k] = np.asarray(log[k], np.int64)
    cols["demonstrated"] = np.asarray(log.get("demonstrated", np.zeros(n, bool)), bool)
    return pd.DataFrame(cols, columns=list(COLUMNS))


def load(path: str | Path) -> Run:
    """Bring a saved run back: config, metrics and the trained network, each checked
    against the manifest and the config (:class:`rrl.InvalidRun` names the folder and
    what is wrong). No code is imported (``teacher.python`` stays a name)."""
    v = run_folder.verify(path)
    cfg = _config_of(v)
    metrics = _metrics_of(v, cfg)
    try:
        net = _rrl.Network.from_bytes(v.files["network.rrl"])
    except RrlError as e:
        raise InvalidRun(f"{v.path}: network.rrl: {e}") from None
    expected = _rrl.validate_config(**cfg.network_keywords())
    if net.config != expected:
        diff = sorted(k for k in expected if net.config.get(k) != expected[k])
        raise InvalidRun(
            f"{v.path}: network.rrl is not the network of config.json (differs in "
            f"{', '.join(diff)})"
        )
    g = None
    if "g.npy" in v.files:
        try:
            g = np.load(io.BytesIO(v.files["g.npy"]), allow_pickle=False)
        except ValueError as e:
            raise InvalidRun(f"{v.path}: g.npy: {e}") from None
        shape = (cfg.steps, net.n_features)
        if g.shape != shape or g.dtype != np.float32:
            raise InvalidRun(f"{v.path}: g.npy is {g.dtype} {g.shape}, expected float32 {shape}")
    elif cfg.record_g:
        raise InvalidRun(f"{v.path}: the config records G but the run has no g.npy")
    return Run(cfg, metrics, net, g, float(v.summary.get("wall_time", 0.0)))


def read_metrics(path: str | Path) -> pd.DataFrame:
    """A saved run's metrics, checked as :func:`load` checks them (without reading its
    network): :class:`rrl.InvalidRun` for a folder that is not a whole run."""
    v = run_folder.verify(path)
    return _metrics_of(v, _config_of(v))


def _config_of(v: run_folder.Verified) -> ExperimentConfig:
    try:
        return load_config(v.config)
    except RrlError as e:
        raise InvalidRun(f"{v.path}: config.json: {e}") from None


def _metrics_of(v: run_folder.Verified, cfg: ExperimentConfig) -> pd.DataFrame:
    try:
        m = pd.read_parquet(io.BytesIO(v.files["metrics.parquet"]))
    except Exception as e:  # pyarrow raises its own types for a damaged file
        raise InvalidRun(f"{v.path}: metrics.parquet does not read: {e}") from None
    if "demonstrated" not in m.columns and list(m.columns) == list(COLUMNS[:-1]):
        m["demonstrated"] = False  # a run saved before demonstrations were logged
    if list(m.columns) != list(COLUMNS):
        extra = sorted(set(m.columns) - set(COLUMNS))
        missing = [c for c in COLUMNS if c not in m.columns]
        raise InvalidRun(
            f"{v.path}: metrics.parquet has other columns than a run's "
            f"(foreign: {extra or 'none'}; missing: {missing or 'none'})"
        )
    if len(m) != cfg.steps or not np.array_equal(m["step"].to_numpy(), np.arange(cfg.steps)):
        raise InvalidRun(
            f"{v.path}: metrics.parquet has {len(m)} rows, not the config's {cfg.steps} steps"
        )
    return m
