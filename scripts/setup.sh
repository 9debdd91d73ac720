#!/usr/bin/env bash
# Idempotent setup of the build and test environment:
#  - libclang-dev (bindgen needs it for fmi-sys), installed with apt only when missing;
#  - the cross-build and its checks (scripts/build_binaries.sh): Debian's llvm (llvm-lipo-14,
#    llvm-nm-14, llvm-objdump-14) and wine64, the rustup targets, cargo-zigbuild (pinned);
#  - valgrind, for the memcheck of both C ABIs (tests/python/test_valgrind.py);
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

# Cross-build and binary checks: every step only when missing.
apt_missing=()
command -v llvm-lipo-14 >/dev/null 2>&1 || apt_missing+=(llvm)
[ -x /usr/lib/wine/wine64 ] || apt_missing+=(wine64)
command -v valgrind >/dev/null 2>&1 || apt_missing+=(valgrind)
if [ "${#apt_missing[@]}" -gt 0 ]; then
    echo "setup: installing ${apt_missing[*]} (cross-build checks, Wine test, memcheck test)"
    apt-get update
    DEBIAN_FRONTEND=noninteractive apt-get install -y "${apt_missing[@]}"
fi
cross_targets=(x86_64-pc-windows-gnu x86_64-apple-darwin aarch64-apple-darwin)
installed_targets="$(rustup target list --installed)"
for target in "${cross_targets[@]}"; do
    if ! grep -qx "$target" <<<"$installed_targets"; then
        echo "setup: rustup target add $target"
        rustup target add "$target"
    fi
done
zigbuild_version="0.25.0"
if ! cargo install --list | grep -qx "cargo-zigbuild v$zigbuild_version:"; then
    echo "setup: cargo install cargo-zigbuild $zigbuild_version"
    cargo install --locked cargo-zigbuild --version "$zigbuild_version"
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
