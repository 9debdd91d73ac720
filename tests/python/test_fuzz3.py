"""Random FMI 3.0 call sequences against every FMI 3.0 FMU (fuzz3_child.py makes them and holds
the oracle: the standard's co-simulation state machine as a table, the statuses, the logged
refusals, finite controller outputs and bit-for-bit restores).

The sequences of one FMU run in batches in a child process, as test_fuzz.py runs the FMI 2.0
ones and with its machinery: a crash or a hang ends only the child and is reported with the
FMU, the seed and the call trace up to the failing call (from a rerun of that seed that prints
each call first), and a new child carries on with the next seed.

Environment: FUZZ3_SEQUENCES sequences per FMU (default 300, about 30 s for all eight
FMUs), FUZZ3_SEED the first seed (default 0), FUZZ3_TIMEOUT seconds one sequence
may take (default 20). Reproduce one sequence with
`python tests/python/fuzz3_child.py trace FMU_NAME SEED` (COROBOT_FMU3_DIR as for the tests).
"""

from __future__ import annotations

import os
from pathlib import Path

import pytest

import test_fuzz
from conftest import ALL_FMUS, fmu3_path

CHILD = Path(__file__).resolve().parent / "fuzz3_child.py"
SEQUENCES = int(os.environ.get("FUZZ3_SEQUENCES", "300"))
FIRST_SEED = int(os.environ.get("FUZZ3_SEED", "0"))
TIMEOUT = float(os.environ.get("FUZZ3_TIMEOUT", "20"))


def describe(fmu: str, failures: list[dict]) -> str:
    parts = [
        f"{len(failures)} failing FMI 3.0 sequences of {fmu}; reproduce one with "
        f"`python tests/python/fuzz3_child.py trace {fmu} SEED`"
    ]
    for f in failures[: test_fuzz.SHOWN]:
        parts.append(f"--- seed {f['seed']}: {f['kind']}: {f.get('violation', '')}")
        parts.extend(f"    {line}" for line in f["trace"][-25:])
        if f.get("stderr"):
            parts.append(f"    stderr: {f['stderr']}")
    return "\n".join(parts)


@pytest.mark.parametrize("fmu", ALL_FMUS)
def test_random_fmi3_call_sequences_break_no_rule(fmu, monkeypatch):
    fmu3_path(fmu)
    # test_fuzz's child runner, pointed at the FMI 3.0 child (same command line and output).
    monkeypatch.setattr(test_fuzz, "CHILD", CHILD)
    monkeypatch.setattr(test_fuzz, "TIMEOUT", TIMEOUT)
    failures, ran = test_fuzz.fuzz(fmu, FIRST_SEED, SEQUENCES)
    assert ran == SEQUENCES
    assert not failures, describe(fmu, failures)
