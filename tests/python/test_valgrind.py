"""Memcheck of both C ABIs: examples/fmi_memcheck.rs drives the exported fmi2 and fmi3
functions as a C importer would (built-in configurations, arrays, strings, FMU states
serialized and restored, refused calls, reset, free) and valgrind must find no invalid access,
no use of uninitialised memory and no definite or indirect leak. The example itself exits
non-zero when a call answers other than the standard says, so a run that stopped early
cannot pass as clean."""

from __future__ import annotations

import os
import shutil
import subprocess
from pathlib import Path

import pytest

from conftest import REPO_ROOT

VALGRIND = [
    "valgrind",
    "--error-exitcode=99",
    "--leak-check=full",
    "--errors-for-leak-kinds=definite,indirect",
]


@pytest.fixture(scope="module")
def memcheck_binary() -> Path:
    """The example, built in release mode (a no-op once cargo has it)."""
    subprocess.run(
        ["cargo", "build", "--release", "--example", "fmi_memcheck"],
        cwd=REPO_ROOT,
        check=True,
        capture_output=True,
        timeout=1800,
    )
    target = Path(os.environ.get("CARGO_TARGET_DIR", REPO_ROOT / "target"))
    binary = target / "release" / "examples" / "fmi_memcheck"
    assert binary.is_file(), binary
    return binary


def test_both_layers_are_clean_under_memcheck(memcheck_binary):
    if shutil.which("valgrind") is None:
        pytest.fail("valgrind is missing: bash scripts/setup.sh installs it", pytrace=False)
    proc = subprocess.run(
        [*VALGRIND, str(memcheck_binary)],
        capture_output=True,
        text=True,
        timeout=300,
    )
    report = proc.stderr[-6000:]
    assert proc.returncode == 0, f"exit {proc.returncode}:\n{report}"
    assert "fmi_memcheck: 3 models, both layers, done" in proc.stdout, proc.stdout
    assert "ERROR SUMMARY: 0 errors" in proc.stderr, report
    assert "definitely lost: 0 bytes" in proc.stderr or "All heap blocks were freed" in proc.stderr
