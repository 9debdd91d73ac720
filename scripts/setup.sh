#!/usr/bin/env bash
# Idempotent setup of the build and test environment:
#  - libclang-dev (bindgen needs it for fmi-sys), installed with apt only when missing;
#  - .venv at the repository root with scripts/requirements.txt, reinstalled only when the
#    requirements file changed (a hash stamp lives inside .venv).
# Runnable from any working directory.
set -euo pipefail

repo_root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
requirements="$repo_root/scripts/requirements.txt"
venv="$repo_root/.venv"
stamp="$venv/.requirements.sha256"

if ! dpkg -s libclang-dev >/dev/null 2>&1; then
    echo "setup: installing libclang-dev (needed by bindgen)"
    apt-get update
    DEBIAN_FRONTEND=noninteractive apt-get install -y libclang-dev
else
    echo "setup: libclang-dev present"
fi

if [ ! -x "$venv/bin/python" ]; then
    echo "setup: creating $venv with $(python3 --version)"
    python3 -m venv "$venv"
fi

wanted="$(sha256sum "$requirements" | cut -d' ' -f1)"
have="$(cat "$stamp" 2>/dev/null || true)"
if [ "$wanted" != "$have" ]; then
    echo "setup: installing Python requirements into .venv"
    "$venv/bin/python" -m pip install --quiet -r "$requirements"
    echo "$wanted" > "$stamp"
else
    echo "setup: Python requirements up to date"
fi
