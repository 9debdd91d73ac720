#!/usr/bin/env bash
# Build everything and run the demonstrations: both case studies (with and without the safety
# controller, and with every safety method), a small validation campaign, a sweep and a
# comparison of the safety methods. Results go to out/. Runnable from any cwd.
# Environment: CAMPAIGN_N (default 200) scenarios per case, SWEEP_N (default 10) per case and
# configuration of the sweep, METHODS_N (default 10) per case and method of the comparison,
# JOBS (default 2) worker processes.
# shellcheck source=scripts/prologue.sh
source "$(dirname "${BASH_SOURCE[0]}")/prologue.sh"

echo "== shipped binaries (linux64, win64, darwin64), target/fmu/*.fmu, target/fmu3/*.fmu, target/ssp/*.ssp"
bash scripts/build_binaries.sh

echo "== case studies at 50, 10 and 1 ms, per method and from the FMI 3.0 FMUs (out/summary.md, .csv, .png)"
.venv/bin/python scripts/run_case_studies.py --fmu-dir target/fmu --fmu3-dir target/fmu3 --out out --dt 0.05 0.01 0.001

echo "== validation campaign on an embedded Dask cluster (out/campaign.md, .csv, .png)"
(cd scripts && ../.venv/bin/python -m corobot.campaign --cases A B --n "${CAMPAIGN_N:-200}" \
    --jobs "${JOBS:-2}" --seed 0 --duration 20 --fmu-dir ../target/fmu --out ../out)

echo "== parameter sweep, k_d x eta (out/sweep/campaign.md, .csv, .png)"
(cd scripts && ../.venv/bin/python -m corobot.campaign --cases A B --n "${SWEEP_N:-10}" \
    --jobs "${JOBS:-2}" --seed 0 --duration 20 --fmu-dir ../target/fmu --out ../out/sweep \
    --sweep k_d=0.5,1,2 --sweep eta=0.01,0.1)

echo "== safety methods compared on the same seeds (out/methods/campaign_methods.md, .csv, .png)"
(cd scripts && ../.venv/bin/python -m corobot.campaign --cases A B --n "${METHODS_N:-10}" \
    --jobs "${JOBS:-2}" --seed 0 --duration 20 --fmu-dir ../target/fmu --out ../out/methods \
    --methods ssa,ssa_paper,cbf,ssm,pfm)

echo "== done: see out/"
