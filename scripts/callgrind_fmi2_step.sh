#!/usr/bin/env bash
# Instructions per FMI step through the C ABI, counted by valgrind's callgrind (repeatable
# whatever the machine's load, unlike the wall clock of `cargo bench --bench fmi2_step`).
#
#   scripts/callgrind_fmi2_step.sh [SEQUENCE_FILTER] [STEPS]
#
# Runs the fmi2_step benchmark once (FMI2_STEP_REPEATS=1) on the sequences whose name contains
# SEQUENCE_FILTER (default "far (4 m"; a sequence name that contains another's filter
# runs too, e.g. "far (" also matches "2 humans, all far (20 capsules)"), STEPS samples each (default 800), under callgrind with
# collection switched on only inside fmi2SetReal, fmi2GetReal (which runs the lazy safety
# step) and fmi2DoStep, and prints the instructions per step of each. Sequences matched
# together are summed: pick one per run. The callgrind output stays in
# target/callgrind/<filter>.out for callgrind_annotate.
set -euo pipefail

repo_root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$repo_root"
filter="${1:-far (4 m}"
steps="${2:-800}"
target_dir="${CARGO_TARGET_DIR:-$repo_root/target}"

bench="$(cargo bench --bench fmi2_step --no-run --message-format=json 2>/dev/null |
    sed -n 's/.*"executable":"\([^"]*fmi2_step[^"]*\)".*/\1/p' | tail -n 1)"
mkdir -p "$target_dir/callgrind"
out="$target_dir/callgrind/${filter// /_}.out"
FMI2_STEP_REPEATS=1 FMI2_STEP_STEPS="$steps" valgrind --tool=callgrind \
    --callgrind-out-file="$out" --collect-atstart=no \
    --toggle-collect=fmi2SetReal --toggle-collect=fmi2GetReal --toggle-collect=fmi2DoStep \
    "$bench" --bench "$filter" >/dev/null 2>"$out.log"
callgrind_annotate --inclusive=yes --threshold=100 "$out" 2>/dev/null |
    awk -v steps="$steps" -v filter="$filter" '
        /:fmi2(SetReal|GetReal|DoStep)( |$)/ {
            gsub(",", "", $1);
            name = $0; sub(/.*:/, "", name); sub(/ .*/, "", name);
            # A function can be listed once per source file and object: keep the largest.
            if ($1 / steps > per[name]) per[name] = $1 / steps
        }
        END {
            printf "%s, %d steps: instructions per step\n", filter, steps;
            for (n in per) { printf "  %-12s %8.0f\n", n, per[n]; total += per[n] }
            printf "  %-12s %8.0f\n", "total", total
        }'
