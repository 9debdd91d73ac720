#!/usr/bin/env bash
# Every test: Rust (cargo test, all targets) and Python (pytest tests/python against the
# packaged FMUs, which are built and packaged first). Runnable from any cwd.
set -euo pipefail

repo_root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$repo_root"
target_dir="${CARGO_TARGET_DIR:-$repo_root/target}"

echo "== setup"
bash scripts/setup.sh

echo "== ruff check and ruff format --check (scripts/, tests/python; config in ruff.toml)"
.venv/bin/ruff check scripts tests/python
.venv/bin/ruff format --check scripts tests/python

echo "== cargo fmt --check and cargo clippy (warnings are errors)"
cargo fmt --check
cargo clippy --all-targets -- -D warnings

echo "== cargo test"
cargo test

echo "== cargo build --release and package FMUs into target/fmu"
cargo build --release
cargo run --release --bin package_fmus -- --out target/fmu --lib "$target_dir/release/libcorobot_safety.so"

echo "== pytest tests/python"
.venv/bin/python -m pytest -q tests/python
