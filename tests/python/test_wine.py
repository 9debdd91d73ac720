"""The win64 DLL of each safety controller, run under Wine by a small C importer
(tests/wine/fmu_driver.c cross-compiled with zig), gives the same outputs as the linux64
library driven natively by the same program on the same calls: input sequences recorded from
both case studies (the human both far and near, so pass-through and modified steps), then FMU
state get/set and serialization, many instances, and calls with bad arguments.

Wine 8 lacks ProcessPrng in bcryptprimitives.dll; a test-only shim DLL next to the driver
provides it (tests/wine/bcryptprimitives_shim.c)."""

from __future__ import annotations

import os
import subprocess
import sys
import zipfile
from pathlib import Path

import numpy as np
import pytest
from fmpy import read_model_description

from conftest import REPO_ROOT, fmu_path
from corobot import cases, ssp, ssp_archive
from corobot.cosim import CoSimulation

WINE = Path("/usr/lib/wine/wine64")
DRIVER_SOURCE = REPO_ROOT / "tests" / "wine" / "fmu_driver.c"
SHIM_SOURCE = REPO_ROOT / "tests" / "wine" / "bcryptprimitives_shim.c"
#: Recorded length of each case (s): case A's disk reaches the arm within 20 s, case B's
#: ellipse walk passes near and far in one lap.
DURATION = {"A": 20.0, "B": 16.0}
#: Relative: the two platforms' libm round sin/cos/sqrt differently in the last bit, which a
#: 20 s closed loop grows to about 2e-12, and the bisection of the no-approach rows' braking
#: reference (its QP solves at the loosening it settles on) to about 2.5e-11 in case B with
#: two humans.
TOLERANCE = 1e-10


def zig_cc(*args: str) -> None:
    subprocess.run(
        [sys.executable, "-m", "ziglang", "cc", *args], check=True, capture_output=True, timeout=600
    )


@pytest.fixture(scope="module")
def drivers(tmp_path_factory):
    """(Windows driver directory with the shim DLL, Linux driver path)."""
    if not WINE.is_file():
        pytest.fail(f"{WINE} is missing: scripts/setup.sh installs Debian's wine64", pytrace=False)
    out = tmp_path_factory.mktemp("drivers")
    win = out / "win"
    win.mkdir()
    zig_cc(
        "-target",
        "x86_64-windows-gnu",
        "-O2",
        "-o",
        str(win / "fmu_driver.exe"),
        str(DRIVER_SOURCE),
    )
    zig_cc(
        "-target",
        "x86_64-windows-gnu",
        "-O2",
        "-shared",
        "-o",
        str(win / "bcryptprimitives.dll"),
        str(SHIM_SOURCE),
        "-ladvapi32",
    )
    linux = out / "fmu_driver"
    zig_cc("-target", "x86_64-linux-gnu", "-O2", "-o", str(linux), str(DRIVER_SOURCE), "-ldl")
    return win, linux


@pytest.fixture(scope="module")
def wine_env():
    """A Wine prefix of its own (created on first use), quiet, preferring the shim DLL."""
    prefix = REPO_ROOT / "target" / "wine-prefix"
    # Wine creates its prefix but not the prefix's parent.
    prefix.parent.mkdir(parents=True, exist_ok=True)
    env = dict(
        os.environ,
        WINEPREFIX=str(prefix),
        WINEDEBUG="-all",
        WINEDLLOVERRIDES="bcryptprimitives=n,b",
    )
    env.pop("DISPLAY", None)
    return env


def controller_calls(key: str, path: Path, fmu_dir: Path) -> tuple[object, np.ndarray, np.ndarray]:
    """Record case `key` with the project's master, write the controller's inputs of every step
    in the driver's format to `path`; returns (model description, d, status) of the run."""
    case = cases.CASES[key]
    system = ssp.parse_ssd(case.ssd)
    sim = CoSimulation(system, fmu_dir)
    try:
        result = sim.run(DURATION[key])
    finally:
        sim.free()
    md = read_model_description(str(fmu_path(f"SafetyController_{case.robot}")))
    variables = {v.name: v for v in md.modelVariables}
    feeds = [
        (c.end_connector, f"{c.start_element}.{c.start_connector}")
        for c in system.connections
        if c.end_element == cases.CONTROLLER
    ]
    real_out = [v for v in md.modelVariables if v.causality == "output" and v.type == "Real"]
    int_out = [
        v
        for v in md.modelVariables
        if v.causality == "output" and v.type in ("Integer", "Enumeration")
    ]
    h = float(result.time[1] - result.time[0])
    columns = np.column_stack([result.signals[src] for _, src in feeds])
    lines = [
        "reals_in "
        + " ".join([str(len(feeds))] + [str(variables[name].valueReference) for name, _ in feeds]),
        "reals_out " + " ".join([str(len(real_out))] + [str(v.valueReference) for v in real_out]),
        "ints_out " + " ".join([str(len(int_out))] + [str(v.valueReference) for v in int_out]),
        f"steps {len(result.time)}",
    ]
    lines += [
        " ".join([repr(float(t)), repr(h)] + [repr(float(x)) for x in row])
        for t, row in zip(result.time, columns, strict=False)
    ]
    path.write_text("\n".join(lines) + "\n")
    return md, result.role("SafetyController", "d"), result.role("SafetyController", "status")


def extract(fmu: Path, into: Path) -> Path:
    with zipfile.ZipFile(fmu) as zf:
        zf.extractall(into)
    return into


@pytest.mark.parametrize("key", ssp_archive.SHIPPED_CASES)
def test_win64_dll_under_wine_matches_linux64(tmp_path, drivers, wine_env, fmu_dir, key):
    win_dir, linux_driver = drivers
    case = cases.CASES[key]
    inputs = tmp_path / "inputs.txt"
    md, d, status = controller_calls(key, inputs, fmu_dir)
    assert (status == 0).any() and (status != 0).any(), (
        "the recording must hold far (pass-through) and near (modified) steps"
    )
    unzipped = extract(fmu_path(f"SafetyController_{case.robot}"), tmp_path / "fmu")
    identifier = md.coSimulation.modelIdentifier
    resources = unzipped / "resources"

    linux_out = tmp_path / "linux.txt"
    native = subprocess.run(
        [
            str(linux_driver),
            str(unzipped / "binaries" / "linux64" / f"{identifier}.so"),
            resources.as_uri(),
            md.guid,
            str(inputs),
            str(linux_out),
        ],
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert native.returncode == 0, native.stdout + native.stderr

    wine_out = tmp_path / "wine.txt"
    dll = unzipped / "binaries" / "win64" / f"{identifier}.dll"
    wine = subprocess.run(
        [
            str(WINE),
            str(win_dir / "fmu_driver.exe"),
            f"Z:{dll}",
            f"file:///Z:{resources.as_posix()}",
            md.guid,
            f"Z:{inputs}",
            f"Z:{wine_out}",
        ],
        capture_output=True,
        text=True,
        timeout=900,
        env=wine_env,
        cwd=win_dir,
    )
    report = wine.stdout + wine.stderr[-4000:]
    assert wine.returncode == 0, report
    for check in ("sequence", "state", "instances", "bad_args"):
        assert f"{check}: ok" in wine.stdout, report

    ours, theirs = np.loadtxt(linux_out, ndmin=2), np.loadtxt(wine_out, ndmin=2)
    assert ours.shape == theirs.shape == (len(d), ours.shape[1])
    n_real = sum(1 for v in md.modelVariables if v.causality == "output" and v.type == "Real")
    assert np.all(np.isfinite(theirs))
    scale = np.maximum(1.0, np.abs(ours[:, :n_real]))
    worst = float(np.max(np.abs(theirs[:, :n_real] - ours[:, :n_real]) / scale))
    assert worst <= TOLERANCE, f"largest relative difference {worst:.3g}"
    int_names = [
        v.name
        for v in md.modelVariables
        if v.causality == "output" and v.type in ("Integer", "Enumeration")
    ]
    ints_ours, ints_theirs = ours[:, n_real:], theirs[:, n_real:]
    status = int_names.index("status")
    np.testing.assert_array_equal(ints_theirs[:, status], ints_ours[:, status])
    # Two capsules at the same d / dmin to the last bit of a libm call (UCRT against glibc)
    # may swap as the critical pair; d, phi and u agree to 1e-11 all the same (checked above).
    swapped = np.any(ints_theirs != ints_ours, axis=1)
    assert swapped.mean() <= 0.01, f"critical pair differs in {int(swapped.sum())} steps"
    d_column = [
        v.name for v in md.modelVariables if v.causality == "output" and v.type == "Real"
    ].index("d")
    np.testing.assert_allclose(
        ours[:, d_column], d, rtol=0, atol=1e-12
    )  # the driver replays the master's run
