"""Random FMI 2.0 call sequences against every shipped FMU (fuzz_child.py makes and checks them).

The sequences of one FMU run in batches in a child process, so a crash or a hang ends only the
child: it is reported with its seed and the call trace up to the failing call (from a rerun of
that seed that prints each call first), and a new child carries on with the next seed.

The controllers are fuzzed once more under each safety method other than the default `ssa`
(which the first test runs, with `method` among the values it sets), the method pinned.

Environment: FUZZ_SEQUENCES sequences per FMU (default 300), FUZZ_METHOD_SEQUENCES per
controller and pinned method (default 150), FUZZ_SEED the first seed (default 0), FUZZ_TIMEOUT
seconds one sequence may take (default 20). Reproduce one sequence with
`python tests/python/fuzz_child.py trace FMU_NAME SEED [METHOD]`.
"""

from __future__ import annotations

import json
import os
import selectors
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import pytest

from conftest import ALL_FMUS, fmu_path
from helpers import CONTROLLERS, METHODS

HERE = Path(__file__).resolve().parent
CHILD = HERE / "fuzz_child.py"
SEQUENCES = int(os.environ.get("FUZZ_SEQUENCES", "300"))
METHOD_SEQUENCES = int(os.environ.get("FUZZ_METHOD_SEQUENCES", "150"))
FIRST_SEED = int(os.environ.get("FUZZ_SEED", "0"))
TIMEOUT = float(os.environ.get("FUZZ_TIMEOUT", "20"))
#: Time to start a child: import fmpy, extract the FMU, load its library (s).
STARTUP_TIMEOUT = 60.0
#: Failures reported in full before the rest are only counted.
SHOWN = 5


class Child:
    """A child process running sequences, read line by line with deadlines."""

    def __init__(self, args):
        # stderr goes to a file: a full pipe nobody reads would stall the child.
        self.stderr = tempfile.TemporaryFile()
        self.proc = subprocess.Popen(
            [sys.executable, str(CHILD), *args], stdout=subprocess.PIPE, stderr=self.stderr
        )
        self.fd = self.proc.stdout.fileno()
        self.pending = b""
        self.selector = selectors.DefaultSelector()
        self.selector.register(self.fd, selectors.EVENT_READ)

    def line(self, timeout: float) -> str | None:
        """The next line; None at end of output (the child exited); TimeoutError on a hang.
        Reads the pipe unbuffered, so no line waits in a buffer the deadline cannot see."""
        deadline = time.monotonic() + timeout
        while b"\n" not in self.pending:
            if not self.selector.select(max(0.0, deadline - time.monotonic())):
                raise TimeoutError
            chunk = os.read(self.fd, 65536)
            if not chunk:
                return None
            self.pending += chunk
        text, self.pending = self.pending.split(b"\n", 1)
        return text.decode("utf-8", "replace")

    def stop(self) -> str:
        """Kill the child (if still running) and return the tail of its stderr."""
        if self.proc.poll() is None:
            self.proc.kill()
        self.proc.wait()
        self.stderr.seek(0)
        err = self.stderr.read().decode("utf-8", "replace")
        self.proc.stdout.close()
        self.stderr.close()
        self.selector.close()
        return err[-2000:]


def replay(fmu: str, seed: int, pinned: list[str]) -> list[str]:
    """The calls of one sequence up to a crash or hang, from a rerun that prints each call first."""
    child = Child(["trace", fmu, str(seed), *pinned])
    lines = []
    deadline = time.monotonic() + STARTUP_TIMEOUT + TIMEOUT
    try:
        while (line := child.line(max(0.0, deadline - time.monotonic()))) is not None:
            lines.append(line)
    except TimeoutError:
        lines.append("... (no answer: hangs in the call above)")
    child.stop()
    return lines[-40:]


def fuzz(fmu: str, first: int, count: int, method: str | None = None) -> tuple[list[dict], int]:
    """Run seeds first .. first + count - 1 (with `method` pinned unless None); the failures and
    the number of sequences run."""
    failures, seed, end, ran = [], first, first + count, 0
    pinned = [method] if method else []
    while seed < end:
        child = Child(["run", fmu, str(seed), str(end - seed), *pinned])
        try:
            assert child.line(STARTUP_TIMEOUT) == "ready", f"child did not start: {child.stop()}"
            while (line := child.line(TIMEOUT)) is not None:
                word, number, *rest = line.split(" ", 2)
                if word == "start":
                    continue
                ran += 1
                seed = int(number) + 1
                if word == "fail":
                    failures.append(
                        {"seed": int(number), "kind": "violation", **json.loads(rest[0])}
                    )
            if seed >= end:
                child.stop()
                break
            failure = {
                "seed": seed,
                "kind": f"crash (exit {child.proc.wait()})",
                "stderr": child.stop(),
            }
        except TimeoutError:
            failure = {
                "seed": seed,
                "kind": f"hang (no answer within {TIMEOUT} s)",
                "stderr": child.stop(),
            }
        failure["trace"] = replay(fmu, seed, pinned)
        failures.append(failure)
        ran += 1
        seed += 1
    return failures, ran


def describe(fmu: str, failures: list[dict], method: str | None = None) -> str:
    pinned = f" {method}" if method else ""
    parts = [
        f"{len(failures)} failing sequences of {fmu}{pinned}; reproduce one with "
        f"`python tests/python/fuzz_child.py trace {fmu} SEED{pinned}`"
    ]
    for f in failures[:SHOWN]:
        parts.append(f"--- seed {f['seed']}: {f['kind']}: {f.get('violation', '')}")
        parts.extend(f"    {line}" for line in f["trace"][-25:])
        if f.get("stderr"):
            parts.append(f"    stderr: {f['stderr']}")
    return "\n".join(parts)


@pytest.mark.parametrize("fmu", ALL_FMUS)
def test_random_call_sequences_break_no_rule(fmu):
    fmu_path(fmu)
    failures, ran = fuzz(fmu, FIRST_SEED, SEQUENCES)
    assert ran == SEQUENCES
    assert not failures, describe(fmu, failures)


@pytest.mark.parametrize("method", [m for m in METHODS if m != "ssa"])
@pytest.mark.parametrize("fmu", CONTROLLERS)
def test_random_call_sequences_break_no_rule_under_each_method(fmu, method):
    fmu_path(fmu)
    failures, ran = fuzz(fmu, FIRST_SEED, METHOD_SEQUENCES, method)
    assert ran == METHOD_SEQUENCES
    assert not failures, describe(fmu, failures, method)
