# Sourced by run.sh and test.sh: strict mode, the repository root as cwd, the cargo target
# directory in $target_dir, and the environment set up (scripts/setup.sh).
set -euo pipefail

repo_root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$repo_root"
target_dir="${CARGO_TARGET_DIR:-$repo_root/target}"

echo "== setup"
bash scripts/setup.sh
