"""The package's import boundaries, which its layout promises.

The library (``rrl`` and every module outside ``rrl.study`` and ``rrl.baselines``)
never imports the reproduction study or the baselines: they are built on it, not the
other way. The one door from the library into the study is the CLI's ``reproduce``
command (``rrl.cli.commands.cmd_reproduce``), which imports it when it runs. The
baselines may use the library but not the study. A name imported from another package
is public there (no leading underscore), so that no package leans on another's
internals.
"""

from __future__ import annotations

import ast
import json
import subprocess
import sys
from pathlib import Path

import pytest

import rrl

PACKAGE = Path(rrl.__file__).parent
STUDY, BASELINES = "rrl.study", "rrl.baselines"


def module_name(path: Path) -> str:
    parts = path.relative_to(PACKAGE.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


MODULES = {module_name(p): p for p in sorted(PACKAGE.rglob("*.py"))}


def in_group(name: str, group: str) -> bool:
    return name == group or name.startswith(group + ".")


LIBRARY = sorted(
    n
    for n in MODULES
    if not in_group(n, STUDY) and not in_group(n, BASELINES) and not n.endswith(".__main__")
)


def package_of(name: str) -> str:
    """The package a module belongs to: itself for a package's ``__init__``."""
    path = MODULES[name]
    return name if path.name == "__init__.py" else name.rpartition(".")[0]


def imports(name: str) -> list[tuple[str, str, str | None]]:
    """``(module imported, name imported or "", enclosing function or None)`` of every
    import of an ``rrl`` module in ``name``'s source, relative imports resolved."""
    tree = ast.parse(MODULES[name].read_text(encoding="utf-8"))
    base = package_of(name)
    found: list[tuple[str, str, str | None]] = []

    def visit(node: ast.AST, func: str | None) -> None:
        for child in ast.iter_child_nodes(node):
            here = child.name if isinstance(child, ast.FunctionDef) else func
            if isinstance(child, ast.ImportFrom):
                if child.level:
                    anchor = base.split(".")[: len(base.split(".")) - child.level + 1]
                    mod = ".".join([*anchor, *([child.module] if child.module else [])])
                else:
                    mod = child.module or ""
                for alias in child.names:
                    found.append((mod, alias.name, func))
            elif isinstance(child, ast.Import):
                found.extend((a.name, "", func) for a in child.names)
            visit(child, here)

    visit(tree, None)
    return [(m, n, f) for m, n, f in found if in_group(m, "rrl")]


def target(mod: str, name: str) -> str:
    """The module an import reaches: ``from rrl import study`` reaches ``rrl.study``."""
    return f"{mod}.{name}" if f"{mod}.{name}" in MODULES else mod


def test_the_module_walk_sees_every_subpackage() -> None:
    packages = {n for n, p in MODULES.items() if p.name == "__init__.py"}
    assert {"rrl.experiment", "rrl.sweep", "rrl.envs", "rrl.analysis", "rrl.plots"} <= packages
    assert {STUDY, BASELINES} <= packages
    assert {"rrl.cli", "rrl.cli.commands"} <= set(LIBRARY)
    assert "rrl.study.claims" not in LIBRARY and "rrl.__main__" not in LIBRARY


def test_importing_the_library_loads_neither_the_study_nor_the_baselines() -> None:
    code = (
        "import importlib, json, sys\n"
        f"for name in {LIBRARY!r}:\n"
        "    importlib.import_module(name)\n"
        "print(json.dumps(sorted(sys.modules)))\n"
    )
    done = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True, timeout=120
    )
    loaded = json.loads(done.stdout)
    assert "rrl.sweep.pool" in loaded and "rrl.envs.vector" in loaded  # the walk ran
    assert [m for m in loaded if in_group(m, STUDY)] == []
    assert [m for m in loaded if in_group(m, BASELINES)] == []


@pytest.mark.parametrize("name", LIBRARY)
def test_a_library_module_names_the_study_only_in_the_reproduce_command(name: str) -> None:
    for mod, imported, func in imports(name):
        reached = target(mod, imported)
        if in_group(reached, STUDY):
            assert (name, func) == ("rrl.cli.commands", "cmd_reproduce"), (
                f"{name} imports {reached}"
            )
        assert not in_group(reached, BASELINES), f"{name} imports {reached}"


@pytest.mark.parametrize("name", sorted(n for n in MODULES if in_group(n, BASELINES)))
def test_the_baselines_do_not_import_the_study(name: str) -> None:
    assert not [m for m, n, _ in imports(name) if in_group(target(m, n), STUDY)]


@pytest.mark.parametrize("name", sorted(MODULES))
def test_no_private_name_crosses_a_package_line(name: str) -> None:
    own = package_of(name)
    for mod, imported, _ in imports(name):
        private = imported.startswith("_") and not imported.endswith("__")
        if not private or (mod, imported) == ("rrl", "_rrl"):
            continue  # public (dunders too), or the extension module, whose names are the API
        reached = target(mod, imported)
        source = package_of(reached) if reached in MODULES else reached
        assert source == own, f"{name} takes private {imported} from {mod}"


def test_the_old_module_paths_users_have_still_work() -> None:
    from rrl.env import CarEnv, make_car_env
    from rrl.vector import CarVectorEnv

    assert CarEnv is rrl.CarEnv and CarVectorEnv is rrl.CarVectorEnv
    assert isinstance(make_car_env(arena="lab"), rrl.CarEnv)
    import gymnasium as gym

    spec = gym.spec(rrl.ENV_ID)
    assert (spec.entry_point, spec.vector_entry_point) == (
        "rrl.envs:make_car_env",
        "rrl.envs:CarVectorEnv",
    )
    from rrl.analysis import lasting_competence, measures
    from rrl.baselines import q_learning
    from rrl.experiment import ExperimentConfig, load_config
    from rrl.sweep import sweep

    assert sweep is rrl.sweep and load_config is rrl.load_config
    assert ExperimentConfig is rrl.ExperimentConfig
    assert callable(q_learning) and callable(measures) and callable(lasting_competence)
