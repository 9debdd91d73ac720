"""The shipped FMUs as a user on another machine gets them: three stripped binaries that export
exactly the FMI 2.0 co-simulation functions (linux64 needing glibc 2.17 at most, a win64 DLL,
a universal x86_64 + arm64 darwin64 dylib using only system libraries), documentation and
metadata inside, and byte-identical archives when packaged twice."""

from __future__ import annotations

import datetime
import html.parser
import os
import re
import subprocess
import tomllib
import zipfile
from pathlib import Path

import pytest
from fmpy import read_model_description

from conftest import ALL_FMUS, FMU_DIR, REPO_ROOT, fmu_path

#: The FMI 2.0 standard's common and co-simulation functions (fmi2Functions.h).
FMI2_CS_FUNCTIONS = {
    "fmi2GetTypesPlatform",
    "fmi2GetVersion",
    "fmi2SetDebugLogging",
    "fmi2Instantiate",
    "fmi2FreeInstance",
    "fmi2SetupExperiment",
    "fmi2EnterInitializationMode",
    "fmi2ExitInitializationMode",
    "fmi2Terminate",
    "fmi2Reset",
    "fmi2GetReal",
    "fmi2GetInteger",
    "fmi2GetBoolean",
    "fmi2GetString",
    "fmi2SetReal",
    "fmi2SetInteger",
    "fmi2SetBoolean",
    "fmi2SetString",
    "fmi2GetFMUstate",
    "fmi2SetFMUstate",
    "fmi2FreeFMUstate",
    "fmi2SerializedFMUstateSize",
    "fmi2SerializeFMUstate",
    "fmi2DeSerializeFMUstate",
    "fmi2GetDirectionalDerivative",
    "fmi2SetRealInputDerivatives",
    "fmi2GetRealOutputDerivatives",
    "fmi2DoStep",
    "fmi2CancelStep",
    "fmi2GetStatus",
    "fmi2GetRealStatus",
    "fmi2GetIntegerStatus",
    "fmi2GetBooleanStatus",
    "fmi2GetStringStatus",
}
PLATFORMS = {"linux64": "so", "win64": "dll", "darwin64": "dylib"}
SYSTEM_LIBRARY = re.compile(r"^(/usr/lib/|/System/Library/)")


def run(*cmd: str) -> str:
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, f"{cmd}: {proc.stderr}"
    return proc.stdout


@pytest.fixture(scope="module", params=ALL_FMUS)
def binaries(request, tmp_path_factory) -> dict[str, Path]:
    """The three binaries of one FMU, extracted: platform -> path."""
    name = request.param
    out = tmp_path_factory.mktemp(name)
    with zipfile.ZipFile(fmu_path(name)) as zf:
        listed = {n for n in zf.namelist() if n.startswith("binaries/")}
        wanted = {f"binaries/{p}/{name}.{ext}" for p, ext in PLATFORMS.items()}
        assert listed == wanted, f"{name}: binaries {sorted(listed)}"
        zf.extractall(out, members=sorted(wanted))
    return {p: out / "binaries" / p / f"{name}.{ext}" for p, ext in PLATFORMS.items()}


def test_linux64_needs_glibc_2_17_is_stripped_and_exports_fmi2_only(binaries):
    lib = str(binaries["linux64"])
    versions = set(re.findall(r"GLIBC_([0-9.]+)", run("objdump", "-T", lib)))
    assert versions, "links against glibc"
    newest = max(tuple(int(x) for x in v.split(".")) for v in versions)
    assert newest <= (2, 17), f"needs GLIBC_{'.'.join(map(str, newest))}"
    sections = run("readelf", "-S", "-W", lib)
    assert ".symtab" not in sections and ".debug_" not in sections, "not stripped"
    exported = set(run("nm", "-D", "--defined-only", "--format=just-symbols", lib).split())
    assert exported == FMI2_CS_FUNCTIONS


def test_win64_is_a_stripped_dll_exporting_fmi2_only(binaries):
    dll = str(binaries["win64"])
    headers = run("llvm-objdump-14", "-h", dll)
    assert "file format coff-x86-64" in headers
    assert ".debug_" not in headers, "not stripped"
    table = run("llvm-objdump-14", "-p", dll).split("Export Table:")[1].split("\n\n")[0]
    exported = set(re.findall(r"^\s+\d+\s+0x[0-9a-f]+\s+(\S+)$", table, re.M))
    assert exported == FMI2_CS_FUNCTIONS


def test_darwin64_is_universal_stripped_and_needs_only_system_libraries(binaries):
    dylib = str(binaries["darwin64"])
    assert set(run("llvm-lipo-14", "-archs", dylib).split()) == {"x86_64", "arm64"}
    for arch in ("x86_64", "arm64"):
        header = run("llvm-objdump-14", "--macho", "--private-header", f"--arch={arch}", dylib)
        assert "DYLIB" in header and "TWOLEVEL" in header, header  # every import names its library
        exported = set(
            run(
                "llvm-nm-14", "-g", "--defined-only", "--just-symbol-name", f"--arch={arch}", dylib
            ).split()
        )
        assert exported == {"_" + f for f in FMI2_CS_FUNCTIONS}, arch
        undefined = set(
            run("llvm-nm-14", "-u", "--just-symbol-name", f"--arch={arch}", dylib).split()
        )
        every = run("llvm-nm-14", "--just-symbol-name", f"--arch={arch}", dylib).split()
        assert len(every) == len(exported) + len(undefined), "local symbols left: not stripped"
        used = run(
            "llvm-objdump-14", "--macho", "--dylibs-used", f"--arch={arch}", dylib
        ).splitlines()[1:]
        libraries = [line.split(" (compatibility")[0].strip() for line in used]
        own, *others = libraries
        assert own == "@rpath/libcorobot_safety.dylib", "install name names no build path"
        assert others and all(SYSTEM_LIBRARY.match(lib) for lib in others), libraries
        binds = run(
            "llvm-objdump-14",
            "--macho",
            "--bind",
            "--lazy-bind",
            "--weak-bind",
            f"--arch={arch}",
            dylib,
        )
        assert "flat-namespace" not in binds and "dynamic-lookup" not in binds, (
            "an import resolved at run time"
        )


# ---------------------------------------------------------------- documentation and metadata


class _Tables(html.parser.HTMLParser):
    """Rows of every table in an HTML page, as lists of cell texts."""

    def __init__(self):
        super().__init__()
        self.rows, self._row, self._cell = [], None, None
        self.headings = []
        self._heading = None

    def handle_starttag(self, tag, attrs):
        if tag == "tr":
            self._row = []
        elif tag in ("td", "th") and self._row is not None:
            self._cell = ""
        elif tag == "h2":
            self._heading = ""

    def handle_endtag(self, tag):
        if tag in ("td", "th") and self._cell is not None:
            self._row.append(self._cell.strip())
            self._cell = None
        elif tag == "tr" and self._row is not None:
            self.rows.append(self._row)
            self._row = None
        elif tag == "h2":
            self.headings.append(self._heading)
            self._heading = None

    def handle_data(self, data):
        if self._cell is not None:
            self._cell += data
        if self._heading is not None:
            self._heading += data


def _same_start(text: str, v) -> bool:
    if v.type == "Real":
        return float(text) == float(v.start)
    if v.type == "Boolean":
        return text == str(v.start).lower()
    return int(text) == int(v.start)  # Integer, Enumeration


@pytest.mark.parametrize("name", ALL_FMUS)
def test_documentation_lists_every_variable_as_the_model_description_declares_it(name):
    md = read_model_description(str(fmu_path(name)))
    with zipfile.ZipFile(fmu_path(name)) as zf:
        page = zf.read("documentation/index.html").decode()
    parsed = _Tables()
    parsed.feed(page)
    for heading in ("What it does", "How to wire it", "Output semantics", "Faults", "Variables"):
        assert heading in parsed.headings, heading
    header, *rows = parsed.rows
    assert header[:6] == ["name", "causality", "variability", "type", "unit", "start"]
    by_name = {r[0]: r for r in rows}
    assert len(rows) == len(md.modelVariables) == len(by_name)
    for v in md.modelVariables:
        row = by_name[v.name]
        assert row[1] == v.causality and row[2] == v.variability, v.name
        unit = v.unit or (
            v.declaredType.unit
            if v.declaredType is not None and hasattr(v.declaredType, "unit")
            else None
        )
        assert row[4] == (unit or "-"), v.name
        if v.start is not None and v.type != "String":
            assert _same_start(row[5], v), (v.name, row[5], v.start)
        assert v.description and v.description in row[7], v.name


def _cargo_version() -> str:
    return tomllib.loads((REPO_ROOT / "Cargo.toml").read_text())["package"]["version"]


@pytest.mark.parametrize("name", ALL_FMUS)
def test_model_description_carries_author_version_license_and_generation_time(name):
    md = read_model_description(str(fmu_path(name)))
    assert md.author and md.description
    assert md.version == _cargo_version()
    assert md.license and md.copyright
    assert md.generationDateAndTime, "generationDateAndTime"
    stamp = datetime.datetime.fromisoformat(md.generationDateAndTime.replace("Z", "+00:00"))
    assert stamp.tzinfo is not None and stamp.utcoffset() == datetime.timedelta(0)


# ---------------------------------------------------------------- reproducibility


def _package(out: Path, libs: dict[str, Path], epoch: int) -> None:
    args = [a for p in PLATFORMS for a in (f"--lib-{p}", str(libs[p]))]
    env = dict(os.environ, SOURCE_DATE_EPOCH=str(epoch))
    proc = subprocess.run(
        ["cargo", "run", "--quiet", "--bin", "package_fmus", "--", "--out", str(out), *args],
        cwd=REPO_ROOT,
        env=env,
        capture_output=True,
        text=True,
        timeout=900,
    )
    assert proc.returncode == 0, proc.stderr


def test_packaging_twice_gives_byte_identical_fmus_and_the_shipped_ones(tmp_path):
    name = ALL_FMUS[0]
    with zipfile.ZipFile(fmu_path(name)) as zf:
        for p, ext in PLATFORMS.items():
            zf.extract(f"binaries/{p}/{name}.{ext}", tmp_path)
    libs = {p: tmp_path / "binaries" / p / f"{name}.{ext}" for p, ext in PLATFORMS.items()}
    md = read_model_description(str(fmu_path(name)))
    shipped_time = datetime.datetime.fromisoformat(md.generationDateAndTime.replace("Z", "+00:00"))
    epoch = int(shipped_time.timestamp())
    _package(tmp_path / "first", libs, epoch)
    _package(tmp_path / "second", libs, epoch)
    for fmu in ALL_FMUS:
        first = (tmp_path / "first" / f"{fmu}.fmu").read_bytes()
        assert first == (tmp_path / "second" / f"{fmu}.fmu").read_bytes(), fmu
    # The binaries of every FMU are the same three libraries, so repackaging them at the
    # shipped time reproduces every shipped FMU.
    for fmu in ALL_FMUS:
        assert (tmp_path / "first" / f"{fmu}.fmu").read_bytes() == (
            FMU_DIR / f"{fmu}.fmu"
        ).read_bytes(), fmu
    other = read_model_description(str(tmp_path / "first" / f"{name}.fmu"))
    assert other.generationDateAndTime == datetime.datetime.fromtimestamp(
        epoch, datetime.UTC
    ).strftime("%Y-%m-%dT%H:%M:%SZ")


def test_fmu_sizes_stay_reasonable():
    sizes = {name: fmu_path(name).stat().st_size for name in ALL_FMUS}
    print("FMU sizes (bytes):", sizes)
    assert all(2_000_000 < s < 12_000_000 for s in sizes.values()), sizes
