#!/usr/bin/env bash
# The whole check, from a fresh machine: installs what it needs (announced first, one
# line per group), then lints, builds, tests Rust and Python. CI runs exactly this
# (.ci/run calls it).
set -euo pipefail
cd "$(dirname "$0")/.."

step() { printf '\n==> %s\n' "$*"; }

# What it installs, named once: announced here, installed below.
RUNTIME=("numpy>=1.24" "gymnasium>=1.0" "pandas>=2.0" "pyarrow>=14" "pydantic>=2.5" "matplotlib>=3.7" "tqdm>=4.60")
TOOLS=("pytest>=8" "hypothesis>=6" "ruff>=0.6" "mypy>=1.10" "types-tqdm" "maturin>=1.9,<2")
BACKENDS=("ray>=2.9")

echo "dev/test.sh installs into the Python environment of $(command -v python3) (a virtual environment keeps it out of yours):"
echo "  rrl's dependencies (pip): ${RUNTIME[*]}"
echo "  test, lint and build tools (pip): ${TOOLS[*]}"
echo "  Ray, for the tests of 'rrl sweep --backend ray' (pip): ${BACKENDS[*]}"
echo "  rrl, built from this folder, replacing any rrl installed (pip --force-reinstall --no-deps .)"
echo "  Rust: nothing installed; cargo builds into target/"

step "Python tools"
python3 -m pip install -q --disable-pip-version-check --root-user-action=ignore \
  "${RUNTIME[@]}" "${TOOLS[@]}"

step "Rust: format, lints"
cargo fmt --all -- --check
cargo clippy --workspace --all-targets -- -D warnings

step "Rust: tests"
cargo test --workspace
cargo test -p rrl-core --features serde,checkpoint,json --test serde --test checkpoint --test regressions

step "Rust: rrl-core without std (no_std + alloc)"
cargo build -p rrl-core --no-default-features
cargo build -p rrl-core --no-default-features --features checkpoint

step "Python: build and install the package"
python3 -m pip install -q --disable-pip-version-check --root-user-action=ignore --force-reinstall --no-deps .

step "Python: lints, types, stubs"
ruff check python tests benches dev
ruff format --check python tests benches dev
python3 -m mypy
python3 -m mypy.stubtest rrl._rrl

step "Python: optional backends the tests exercise (Ray, local)"
python3 -m pip install -q --disable-pip-version-check --root-user-action=ignore "${BACKENDS[@]}"

step "Python: tests"
python3 -m pytest
