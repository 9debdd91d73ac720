"""The x86_64-windows DLL of each FMI 3.0 safety controller, run under Wine by a small C
importer (tests/wine/fmu3_driver.c cross-compiled with zig), gives the same statuses and
outputs as the x86_64-linux library driven natively by the same program on the same calls:
whole input arrays recorded from both case studies through the project's master (for
`humans` = 2, set in configuration mode, a second human shifted in x), with and without
event mode and the clock `sample`, then FMU state get/set and serialization, many
instances, and calls with bad arguments.

The Wine set-up (prefix, the bcryptprimitives shim of Wine 8, zig) is test_wine.py's."""

from __future__ import annotations

import subprocess
from pathlib import Path

import numpy as np
import pytest
from fmpy import read_model_description

import test_wine
from conftest import FMU3_DIR, REPO_ROOT, fmu3_path
from corobot import cases, ssp
from corobot.cosim import CoSimulation
from corobot.fmi3_instance import XYZ_MEMBERS, element_names, shape_of
from test_wine import DURATION, SHIM_SOURCE, TOLERANCE, WINE, extract, zig_cc

DRIVER_SOURCE = REPO_ROOT / "tests" / "wine" / "fmu3_driver.c"
#: -Werror so that a warning on either target fails the test rather than scrolling past.
CFLAGS = ("-O2", "-Wall", "-Wextra", "-Werror")
#: Offset (m) of the second human from the recorded one, in world x: close enough that each
#: of the two is the critical one in some steps.
SHIFT_X = 0.5
#: (case, humans): each case study alone, and case B's human doubled into one controller.
RUNS = [("A", 1), ("B", 1), ("B", 2)]
#: Outputs in the driver's order: (FMI 3.0 type, the driver's group).
OUTPUT_GROUPS = (
    ("Float64", "float64_out"),
    ("Enumeration", "int64_out"),
    ("Int32", "int32_out"),
    ("Boolean", "boolean_out"),
)
CHECKS = ("sequence", "events", "state", "instances", "bad_args")
FMI3_ERROR = 3
#: test_wine.py's Wine environment, visible to this module's fixtures under its name.
wine_env = test_wine.wine_env


@pytest.fixture(scope="module")
def drivers(tmp_path_factory):
    """(Windows driver directory with the shim DLL, Linux driver path)."""
    if not WINE.is_file():
        pytest.fail(f"{WINE} is missing: scripts/setup.sh installs Debian's wine64", pytrace=False)
    out = tmp_path_factory.mktemp("drivers3")
    win = out / "win"
    win.mkdir()
    exe = win / "fmu3_driver.exe"
    zig_cc("-target", "x86_64-windows-gnu", *CFLAGS, "-o", str(exe), str(DRIVER_SOURCE))
    shim = win / "bcryptprimitives.dll"
    zig_cc(
        "-target",
        "x86_64-windows-gnu",
        "-O2",
        "-shared",
        "-o",
        str(shim),
        str(SHIM_SOURCE),
        "-ladvapi32",
    )
    linux = out / "fmu3_driver"
    zig_cc("-target", "x86_64-linux-gnu", *CFLAGS, "-o", str(linux), str(DRIVER_SOURCE), "-ldl")
    return win, linux


def record_inputs(key: str, humans: int, path: Path):
    """Record case `key` with the project's master from the FMI 3.0 FMUs and write the
    controller's input arrays of every step in the driver's format to `path`; returns
    (model description, the run's d, status and critical_human)."""
    case = cases.CASES[key]
    system = ssp.parse_ssd(case.ssd)
    for component in system.components:
        fmu3_path(Path(component.source).stem)
    sim = CoSimulation(system, FMU3_DIR)
    try:
        result = sim.run(DURATION[key])
    finally:
        sim.free()
    md = read_model_description(str(fmu3_path(f"SafetyController_{case.robot}")))
    feeds = {
        c.end_connector: f"{c.start_element}.{c.start_connector}"
        for c in system.connections
        if c.end_element == cases.CONTROLLER
    }
    arrays = [v for v in md.modelVariables if v.causality == "input" and v.type == "Float64"]
    columns = []
    for v in arrays:
        one = np.column_stack(
            [result.signals[feeds[n]] for n in element_names(v.name, shape_of(v, 1))]
        )
        if humans == 2 and v.name.startswith("human_"):
            # Row-major [humans, c, 3]: the second human's values follow the first's.
            other = one.copy()
            if v.name[len("human_") :] in XYZ_MEMBERS[:2]:  # points move, velocities do not
                other[:, 0::3] += SHIFT_X
            one = np.hstack([one, other])
        columns.append(one)
    values = np.hstack(columns)
    by_name = {v.name: v for v in md.modelVariables}

    def group(tag, variables):
        count = sum(int(np.prod(shape_of(v, humans))) for v in variables)
        return f"{tag} {len(variables)} {count} " + " ".join(
            str(v.valueReference) for v in variables
        )

    outputs = [v for v in md.modelVariables if v.causality == "output"]
    h = float(result.time[1] - result.time[0])
    lines = [
        f"humans {by_name['humans'].valueReference} {humans}",
        f"clock {by_name['sample'].valueReference}",
        group("float64_in", arrays),
        *(group(tag, [v for v in outputs if v.type == kind]) for kind, tag in OUTPUT_GROUPS),
        f"steps {len(result.time)}",
    ]
    assert values.shape[1] == sum(int(np.prod(shape_of(v, humans))) for v in arrays)
    lines += [
        " ".join([repr(float(t)), repr(h)] + [repr(float(x)) for x in row])
        for t, row in zip(result.time, values, strict=True)
    ]
    path.write_text("\n".join(lines) + "\n")
    role = lambda name: result.role("SafetyController", name)  # noqa: E731
    return md, role("d"), role("status"), role("critical_human")


def output_columns(md, humans: int) -> list[str]:
    """Names of the OUTPUTS columns, in the driver's order, an array by element."""
    names = []
    for kind, _ in OUTPUT_GROUPS:
        for v in md.modelVariables:
            if v.causality == "output" and v.type == kind:
                shape = shape_of(v, humans)
                count = int(np.prod(shape)) if shape else 1
                names += [v.name] if count == 1 else [f"{v.name}[{i}]" for i in range(count)]
    return names


def run_driver(command, **kwargs) -> subprocess.CompletedProcess:
    return subprocess.run(command, capture_output=True, text=True, timeout=300, **kwargs)


@pytest.mark.parametrize(("key", "humans"), RUNS, ids=[f"{k}-humans{h}" for k, h in RUNS])
def test_fmi3_win64_dll_under_wine_matches_linux64(tmp_path, drivers, wine_env, key, humans):
    win_dir, linux_driver = drivers
    case = cases.CASES[key]
    inputs = tmp_path / "inputs.txt"
    md, d, status, critical_human = record_inputs(key, humans, inputs)
    assert (status == 0).any() and (status != 0).any(), (
        "the recording must hold far (pass-through) and near (modified) steps"
    )
    unzipped = extract(fmu3_path(f"SafetyController_{case.robot}"), tmp_path / "fmu")
    identifier = md.coSimulation.modelIdentifier
    resources = unzipped / "resources"

    linux_out = tmp_path / "linux.txt"
    native = run_driver(
        [
            str(linux_driver),
            str(unzipped / "binaries" / "x86_64-linux" / f"{identifier}.so"),
            f"{resources}/",
            md.guid,
            str(inputs),
            str(linux_out),
        ]
    )
    assert native.returncode == 0, native.stdout + native.stderr[-4000:]

    wine_out = tmp_path / "wine.txt"
    dll = unzipped / "binaries" / "x86_64-windows" / f"{identifier}.dll"
    windows = lambda p: "Z:" + str(p).replace("/", "\\")  # noqa: E731
    wine = run_driver(
        [
            str(WINE),
            str(win_dir / "fmu3_driver.exe"),
            windows(dll),
            windows(resources) + "\\",
            md.guid,
            windows(inputs),
            windows(wine_out),
        ],
        env=wine_env,
        cwd=win_dir,
    )
    report = wine.stdout + wine.stderr[-4000:]
    assert wine.returncode == 0, report
    for check in CHECKS:
        assert f"{check}: ok" in native.stdout and f"{check}: ok" in wine.stdout, report
    # Every status and size both saw, the refusals included, word for word.
    assert wine.stdout == native.stdout, (native.stdout, wine.stdout)
    refusals = next(ln for ln in wine.stdout.splitlines() if ln.startswith("bad_args statuses:"))
    assert set(refusals.split(":")[1].split()) == {str(FMI3_ERROR)}, refusals
    # The clock's interval is the sample time dt, which the case studies leave at its start.
    interval = next(ln for ln in wine.stdout.splitlines() if ln.startswith("interval:"))
    dt = next(v for v in md.modelVariables if v.name == "dt").start
    assert float(interval.split()[1]) == float(dt), interval

    columns = output_columns(md, humans)
    ours, theirs = np.loadtxt(linux_out, ndmin=2), np.loadtxt(wine_out, ndmin=2)
    assert ours.shape == theirs.shape == (len(d), len(columns))
    n_float = sum(1 for c in columns if not c.startswith(("status", "critical_", "active")))
    assert np.all(np.isfinite(theirs))
    scale = np.maximum(1.0, np.abs(ours[:, :n_float]))
    worst = float(np.max(np.abs(theirs[:, :n_float] - ours[:, :n_float]) / scale))
    assert worst <= TOLERANCE, f"largest relative difference {worst:.3g}"
    for name in ("status", "active"):
        i = columns.index(name)
        np.testing.assert_array_equal(theirs[:, i], ours[:, i], err_msg=name)
    # As in test_wine.py: two capsules at the same d / dmin to the last bit of a libm call may
    # swap as the critical pair; d, phi and u agree to 1e-11 all the same (checked above).
    pair = [columns.index("critical_robot"), columns.index("critical_human")]
    swapped = np.any(theirs[:, pair] != ours[:, pair], axis=1)
    assert swapped.mean() <= 0.01, f"critical pair differs in {int(swapped.sum())} steps"

    capsules = int(next(v for v in md.modelVariables if v.name == "human_a").dimensions[1].start)
    human = ours[:, columns.index("critical_human")]
    if humans == 1:
        # The driver replays the master's run.
        np.testing.assert_allclose(ours[:, columns.index("d")], d, rtol=0, atol=1e-12)
        np.testing.assert_array_equal(human, critical_human)
    else:
        assert (human <= capsules).any() and (human > capsules).any(), np.unique(human)
