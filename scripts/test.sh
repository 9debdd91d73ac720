#!/usr/bin/env bash
# Every test: Rust (cargo test, all targets), the code-shape check of src/ and Python (pytest
# tests/python against the packaged FMUs, which are built and packaged first). Runnable from
# any cwd.
# shellcheck source=scripts/prologue.sh
source "$(dirname "${BASH_SOURCE[0]}")/prologue.sh"

echo "== ruff check and ruff format --check (scripts/, tests/python; config in ruff.toml)"
.venv/bin/ruff check scripts tests/python
.venv/bin/ruff format --check scripts tests/python

echo "== code shape of src/ (file and function length, import cycles between files)"
.venv/bin/python scripts/check_code_shape.py

echo "== cargo fmt --check and cargo clippy (warnings are errors)"
cargo fmt --check
cargo clippy --all-targets -- -D warnings

echo "== cargo test"
cargo test

echo "== shipped binaries (linux64, win64, darwin64), target/fmu/*.fmu, target/fmu3/*.fmu, target/ssp/*.ssp"
bash scripts/build_binaries.sh

echo "== cargo build --release --lib --bins --example fmi_memcheck (the library, urdf_dump and package_fmus for the URDF tests, the memcheck driver)"
cargo build --release --lib --bins --example fmi_memcheck

echo "== pytest tests/python"
.venv/bin/python -m pytest -q tests/python
