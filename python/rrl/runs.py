"""Closed-loop runs: the paper's experiments, one call each.

``rrl.run("experiments/collision.toml", seed=0, steps=2000)`` resolves the config,
builds the world and the network, and runs sense → network step → act → teacher for
``steps`` control steps entirely in Rust (``rrl._rrl.run_loop``, no Python per step).
A teacher written as a Python callable takes the opt-in Python loop below instead,
which reads the same way and is about ten times slower.

A run directory holds the resolved config (``config.json``), the metrics
(``metrics.parquet``), the trained network as a checkpoint (``network.rrl``: state and
generator, so a loaded run continues exactly) and as numpy arrays (``network.npz``),
figures, and ``summary.json``, written last; :func:`load` brings a run back.
"""

from __future__ import annotations

import importlib
import json
import os
import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt
import pandas as pd

from . import _rrl
from .errors import InvalidConfig, RrlError
from .experiment import ExperimentConfig, load_config

__all__ = ["Run", "load", "run"]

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
)

PythonTeacher = Callable[[int, _rrl.Reading], float]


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

    def save(self, path: str | Path) -> Path:
        """Write the run directory; returns its path."""
        out = Path(path)
        out.mkdir(parents=True, exist_ok=True)
        (out / "config.json").write_text(self.config.to_json() + "\n")
        self.metrics.to_parquet(out / "metrics.parquet", index=False)
        self.network.save(out / "network.rrl")  # checkpoint: state and generator
        state: dict[str, Any] = self.network.state()
        np.savez_compressed(out / "network.npz", allow_pickle=False, **state)  # for numpy
        if self.g is not None:
            np.save(out / "g.npy", self.g, allow_pickle=False)
        # summary.json marks a finished run (sweeps resume on it): written last, atomically.
        summary = {"wall_time": self.wall_time, **summarize(self.metrics)}
        tmp = out / ".summary.json.tmp"
        tmp.write_text(json.dumps(summary, indent=2) + "\n")
        os.replace(tmp, out / "summary.json")
        return out

    def world(self) -> _rrl.World:
        """A fresh world of this run's arena and car (for drawing)."""
        return _rrl.World(
            self.config.arena_spec(),
            seed=world_seed(self.config.seed),
            **self.config.car.keywords(),
        )


def summarize(metrics: pd.DataFrame, last: int = 200) -> dict[str, float]:
    """Headline numbers: mean reward, hit rate overall and over the last ``last`` steps."""
    tail = metrics.tail(last)
    return {
        "steps": float(len(metrics)),
        "mean_reward": float(metrics["reward"].mean()),
        "final_reward": float(tail["reward"].mean()),
        "hit_rate": float(metrics["hit"].mean()),
        "final_hit_rate": float(tail["hit"].mean()),
    }


def run(
    config: str | Path | Mapping[str, Any] | ExperimentConfig | None = None,
    *,
    seed: int | None = None,
    steps: int | None = None,
    teacher: PythonTeacher | None = None,
    **overrides: Any,
) -> Run:
    """Run one experiment. ``config``: a TOML path, a dict or a config (default: the
    paper's collision avoidance in ``room``). Keyword overrides win over the file:
    ``seed``, ``steps``, and ``section__field=value`` (``network__alpha=0.2``).
    ``teacher``: a Python callable ``f(action, reading) -> float`` (the slow path)."""
    cfg = load_config(config, seed=seed, steps=steps, **overrides)
    if teacher is not None and cfg.teacher.stages is not None:
        raise InvalidConfig("a Python teacher cannot be combined with teacher.stages")
    python_teacher = teacher or _import_teacher(cfg.teacher.python)
    world = _rrl.World(cfg.arena_spec(), seed=world_seed(cfg.seed), **cfg.car.keywords())
    net = _rrl.Network(seed=cfg.seed, **cfg.network_keywords())
    t0 = time.perf_counter()
    if python_teacher is None:
        log = _rrl.run_loop(
            world, net, cfg.teacher.schedule(), cfg.steps, cfg.episode_steps, cfg.record_g
        )
    else:
        log = _python_loop(world, net, python_teacher, cfg)
    wall = time.perf_counter() - t0
    g = log.pop("g", None)
    return Run(cfg, _frame(log), net, g if cfg.record_g else None, wall)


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
    return pd.DataFrame(cols, columns=list(COLUMNS))


def _import_teacher(spec: str | None) -> PythonTeacher | None:
    if spec is None:
        return None
    module, _, name = spec.partition(":")
    if not module or not name:
        raise InvalidConfig(f"teacher.python must be `module:function`, got {spec!r}")
    try:
        fn = getattr(importlib.import_module(module), name)
    except (ImportError, AttributeError) as e:
        raise InvalidConfig(f"teacher.python {spec!r} cannot be imported: {e}") from None
    if not callable(fn):
        raise InvalidConfig(f"teacher.python {spec!r} is not callable")
    return fn  # type: ignore[no-any-return]


def _python_loop(
    world: _rrl.World, net: _rrl.Network, teacher: PythonTeacher, cfg: ExperimentConfig
) -> dict[str, Any]:
    """The same closed loop as the Rust one, step by step in Python."""
    keys = ("reward", "r_internal", "prediction", "action", "hit", "bumper_front")
    log: dict[str, list[Any]] = {k: [] for k in (*keys, "bumper_rear", "x", "y", "heading")}
    log.update(sonar=[], stage=[], episode=[], n_winners=[])
    x = world.encode()
    reward: float | None = None
    episode = 0
    for t in range(cfg.steps):
        if cfg.episode_steps and t > 0 and t % cfg.episode_steps == 0:
            episode += 1
            world.reset()
            x = world.encode()
            net.reset_traces()
            reward = None
        action = net.step(x, reward)
        report = net.last_step()
        out = world.step(action)
        r = teacher(action, out.reading)
        if not isinstance(r, (int, float)) or not np.isfinite(r):
            raise RrlError(
                f"the Python teacher returned {r!r} at step {t}; expected a finite float"
            )
        reward = float(r)
        px, py, heading = out.pose
        for k, v in (
            ("reward", reward),
            ("r_internal", report["r_internal"]),
            ("prediction", report["prediction"]),
            ("action", action),
            ("hit", out.hit),
            ("bumper_front", out.bumper_front),
            ("bumper_rear", out.bumper_rear),
            ("x", px),
            ("y", py),
            ("heading", heading),
            ("stage", 0),
            ("episode", episode),
            ("n_winners", int(report["winners"].sum())),
        ):
            log[k].append(v)
        log["sonar"].extend(out.reading.sonar)
        x = world.encode()
    return log


def load(path: str | Path) -> Run:
    """Bring a saved run back: config, metrics and the trained network."""
    p = Path(path)
    if not (p / "config.json").exists():
        raise RrlError(f"{p} is not a run directory (no config.json)")
    cfg = load_config(json.loads((p / "config.json").read_text()))
    metrics = pd.read_parquet(p / "metrics.parquet")
    net = _rrl.Network.load(p / "network.rrl")
    g_path = p / "g.npy"
    g = np.load(g_path, allow_pickle=False) if g_path.exists() else None
    summary_path = p / "summary.json"
    wall = (
        json.loads(summary_path.read_text()).get("wall_time", 0.0) if summary_path.exists() else 0.0
    )
    return Run(cfg, metrics, net, g, float(wall))
