# Sourced by run.sh and test.sh: strict mode, the repository root as cwd, the cargo target
# directory in $target_dir, and the environment set up (scripts/setup.sh).
set -euo pipefail

repo_root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$repo_root"
target_dir="${CARGO_TARGET_DIR:-$repo_root/target}"
# A one-off build gains nothing from incremental caches, which took most of a gigabyte.
export CARGO_INCREMENTAL="${CARGO_INCREMENTAL:-0}"

echo "== setup"
bash scripts/setup.sh
