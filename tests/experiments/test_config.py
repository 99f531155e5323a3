"""rrl.NetworkConfig: defaults equal the Rust core's, validation, round trips."""

from __future__ import annotations

import dataclasses

import pytest

import rrl
from rrl import _rrl


def test_python_defaults_equal_the_rust_paper_config() -> None:
    rust = _rrl.paper_config()
    py = rrl.NetworkConfig().to_dict()
    assert set(py) == set(rust) == set(rrl.PARAMETER_NAMES)
    for k, v in rust.items():
        assert py[k] == pytest.approx(v, rel=1e-7), k
    assert rrl.NetworkConfig.paper().to_dict() == rust


def test_every_field_is_documented() -> None:
    import inspect

    source = inspect.getsource(rrl.config.NetworkConfig)
    for f in dataclasses.fields(rrl.NetworkConfig):
        after = source.split(f"    {f.name}:", 1)[1].split("\n", 2)[1]
        assert after.strip().startswith('"""'), f"{f.name} has no docstring"


def test_validate_and_network() -> None:
    cfg = rrl.NetworkConfig(n_features=40, alpha=0.2)
    assert cfg.validate() is cfg
    net = cfg.network(seed=3)
    assert net.n_features == 40 and net.config["alpha"] == pytest.approx(0.2)
    with pytest.raises(rrl.InvalidConfig, match="`upsilon`"):
        cfg.replace(upsilon=-1.0).validate()
