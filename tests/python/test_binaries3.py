"""The shipped FMI 3.0 FMUs as a user gets them: binaries under the FMI 3.0 platform tuples
that export only FMI 3.0 functions (x86_64-linux needing glibc 2.17 at most, an x86_64-windows
DLL, the universal darwin dylib in both darwin folders), and byte-identical archives when
packaged twice."""

from __future__ import annotations

import datetime
import os
import re
import subprocess
import zipfile
from pathlib import Path

import pytest
from fmpy import read_model_description

from conftest import ALL_FMUS, FMU3_DIR, REPO_ROOT, fmu3_path

#: The FMI 3.0 common and co-simulation functions (fmi3Functions.h) every FMU exports.
FMI3_CS_FUNCTIONS = {
    f"fmi3{name}"
    for name in (
        "GetVersion SetDebugLogging InstantiateCoSimulation FreeInstance "
        "EnterInitializationMode ExitInitializationMode EnterEventMode Terminate Reset "
        "GetNumberOfVariableDependencies GetVariableDependencies GetFMUState SetFMUState "
        "FreeFMUState SerializedFMUStateSize SerializeFMUState DeserializeFMUState "
        "GetDirectionalDerivative GetAdjointDerivative EnterConfigurationMode "
        "ExitConfigurationMode GetIntervalDecimal GetIntervalFraction GetShiftDecimal "
        "GetShiftFraction SetIntervalDecimal SetIntervalFraction SetShiftDecimal "
        "SetShiftFraction EvaluateDiscreteStates UpdateDiscreteStates EnterStepMode "
        "GetOutputDerivatives DoStep"
    ).split()
} | {
    f"fmi3{verb}{ty}"
    for verb in ("Get", "Set")
    for ty in (
        "Float32 Float64 Int8 UInt8 Int16 UInt16 Int32 UInt32 Int64 UInt64 "
        "Boolean String Binary Clock"
    ).split()
}
#: FMI 3.0 platform tuple -> library extension; the darwin ones hold the same universal dylib.
PLATFORMS = {
    "x86_64-linux": "so",
    "x86_64-windows": "dll",
    "x86_64-darwin": "dylib",
    "aarch64-darwin": "dylib",
}


def run(*cmd: str) -> str:
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, f"{cmd}: {proc.stderr}"
    return proc.stdout


def check_exports(exported: set[str], where: str) -> None:
    """Only fmi3* functions, and at least the common and co-simulation ones."""
    assert exported, f"{where}: exports nothing"
    assert all(name.startswith("fmi3") for name in exported), sorted(exported)
    missing = FMI3_CS_FUNCTIONS - exported
    assert not missing, f"{where}: lacks {sorted(missing)}"


@pytest.fixture(scope="module", params=ALL_FMUS)
def binaries(request, tmp_path_factory) -> dict[str, Path]:
    """The four binaries of one FMI 3.0 FMU, extracted: platform tuple -> path."""
    name = request.param
    out = tmp_path_factory.mktemp(f"{name}_fmi3")
    with zipfile.ZipFile(fmu3_path(name)) as zf:
        listed = {n for n in zf.namelist() if n.startswith("binaries/")}
        wanted = {f"binaries/{p}/{name}.{ext}" for p, ext in PLATFORMS.items()}
        assert listed == wanted, f"{name}: binaries {sorted(listed)}"
        zf.extractall(out, members=sorted(wanted))
    return {p: out / "binaries" / p / f"{name}.{ext}" for p, ext in PLATFORMS.items()}


def test_linux_needs_glibc_2_17_is_stripped_and_exports_fmi3_only(binaries):
    lib = str(binaries["x86_64-linux"])
    versions = set(re.findall(r"GLIBC_([0-9.]+)", run("objdump", "-T", lib)))
    assert versions, "links against glibc"
    newest = max(tuple(int(x) for x in v.split(".")) for v in versions)
    assert newest <= (2, 17), f"needs GLIBC_{'.'.join(map(str, newest))}"
    sections = run("readelf", "-S", "-W", lib)
    assert ".symtab" not in sections and ".debug_" not in sections, "not stripped"
    exported = set(run("nm", "-D", "--defined-only", "--format=just-symbols", lib).split())
    check_exports(exported, "x86_64-linux")


def test_windows_is_a_stripped_dll_exporting_fmi3_only(binaries):
    dll = str(binaries["x86_64-windows"])
    headers = run("llvm-objdump-14", "-h", dll)
    assert "file format coff-x86-64" in headers
    assert ".debug_" not in headers, "not stripped"
    table = run("llvm-objdump-14", "-p", dll).split("Export Table:")[1].split("\n\n")[0]
    check_exports(set(re.findall(r"^\s+\d+\s+0x[0-9a-f]+\s+(\S+)$", table, re.M)), "windows")


def test_darwin_folders_hold_the_universal_dylib_exporting_fmi3_only(binaries):
    x86, arm = binaries["x86_64-darwin"], binaries["aarch64-darwin"]
    assert x86.read_bytes() == arm.read_bytes(), "one universal dylib for both"
    dylib = str(x86)
    assert set(run("llvm-lipo-14", "-archs", dylib).split()) == {"x86_64", "arm64"}
    for arch in ("x86_64", "arm64"):
        symbols = run(
            "llvm-nm-14", "-g", "--defined-only", "--just-symbol-name", f"--arch={arch}", dylib
        ).split()
        assert all(s.startswith("_") for s in symbols), symbols
        check_exports({s[1:] for s in symbols}, arch)


def _package(out: Path, libs: dict[str, Path], epoch: int) -> None:
    args = [
        "--lib-linux64",
        str(libs["x86_64-linux"]),
        "--lib-win64",
        str(libs["x86_64-windows"]),
        "--lib-darwin64",
        str(libs["x86_64-darwin"]),
    ]
    env = dict(os.environ, SOURCE_DATE_EPOCH=str(epoch))
    proc = subprocess.run(
        ["cargo", "run", "--quiet", "--bin", "package_fmus", "--", "--fmi3", "--out", str(out)]
        + args,
        cwd=REPO_ROOT,
        env=env,
        capture_output=True,
        text=True,
        timeout=900,
    )
    assert proc.returncode == 0, proc.stderr


def test_packaging_twice_gives_byte_identical_fmus_and_the_shipped_ones(tmp_path):
    name = ALL_FMUS[0]
    with zipfile.ZipFile(fmu3_path(name)) as zf:
        for p, ext in PLATFORMS.items():
            zf.extract(f"binaries/{p}/{name}.{ext}", tmp_path)
    libs = {p: tmp_path / "binaries" / p / f"{name}.{ext}" for p, ext in PLATFORMS.items()}
    md = read_model_description(str(fmu3_path(name)))
    stamp = datetime.datetime.fromisoformat(md.generationDateAndTime.replace("Z", "+00:00"))
    epoch = int(stamp.timestamp())
    _package(tmp_path / "first", libs, epoch)
    _package(tmp_path / "second", libs, epoch)
    for fmu in ALL_FMUS:
        first = (tmp_path / "first" / f"{fmu}.fmu").read_bytes()
        assert first == (tmp_path / "second" / f"{fmu}.fmu").read_bytes(), fmu
        assert first == (FMU3_DIR / f"{fmu}.fmu").read_bytes(), fmu
