"""The campaign's comparison of safety methods (`--methods`): every method on the same seeds
end to end, the table and the Pareto figure, the methods telling apart on one seed, refused
method names; the case studies' rows per method; the stop-to-resume metric."""

import csv
import re

import numpy as np
import pytest

import run_case_studies
from conftest import FMU_DIR, fmu_path
from corobot import campaign, campaign_methods, enumerations, safety_metrics, sweep

METHODS = ["ssa", "ssa_paper", "cbf", "ssm", "pfm"]
SEEDS = ("0", "1")
PNG = b"\x89PNG\r\n\x1a\n"


def require_fmus(*case_keys):
    for key in case_keys:
        for path in campaign.case_fmus([key], FMU_DIR):
            fmu_path(path.stem)


def base_argv(out, *extra):
    argv = ["--cases", "A", "B", "--n", "2", "--seed", "0", "--duration", "20", "--jobs", "2"]
    return argv + ["--fmu-dir", str(FMU_DIR), "--out", str(out), "--no-progress", *extra]


@pytest.fixture(scope="module")
def methods_campaign(tmp_path_factory):
    """Both cases, seeds 0 and 1, 20 s (the walkers need that long to reach the arm), every
    method and the bypass: 24 runs."""
    require_fmus("A", "B")
    out = tmp_path_factory.mktemp("methods")
    assert campaign.main(base_argv(out, "--methods", ",".join(METHODS))) == 0
    with open(out / "campaign.csv", newline="") as f:
        return out, list(csv.DictReader(f))


def test_every_method_runs_on_the_same_seeds(methods_campaign):
    out, rows = methods_campaign
    assert len(rows) == 2 * len(SEEDS) * (len(METHODS) + 1)
    codes = enumerations.of_variable(FMU_DIR / "SafetyController_m16ib.fmu", "method")
    for key in ("A", "B"):
        ours = [r for r in rows if r["case"] == key]
        for method in METHODS:
            runs = [r for r in ours if r["method"] == method]
            assert sorted(r["seed"] for r in runs) == list(SEEDS), (key, method)
            assert all(r["mode"] == "safe" for r in runs)
            assert all(int(r["controller.method"]) == codes[method] for r in runs)
            assert all(r["human.seed"] == r["seed"] for r in runs)
        bypass = [r for r in ours if r["mode"] == "bypass"]
        assert sorted(r["seed"] for r in bypass) == list(SEEDS)
        assert all(r["method"] == "" for r in bypass)
    text = (out / "campaign_methods.md").read_text()
    assert "## Case A" in text and "## Case B" in text and "seeds 0..1" in text
    for label in [*METHODS, campaign_methods.BYPASS]:
        assert text.count(f"| {label} |") == 2, label
    for header in ("robot-caused steps", "joint-limit steps", "stop to resume", "goals reached"):
        assert header in text
    assert "RMS tracking error" in text and "safety step mean" in text
    # A methods campaign has its own report, not the one of a campaign of one method.
    assert not (out / "campaign.md").exists()


def test_the_pareto_figure_is_written(methods_campaign):
    out, _ = methods_campaign
    assert (out / "campaign_methods.png").read_bytes()[:8] == PNG
    assert not (out / "campaign_tradeoff.png").exists()


def test_the_methods_differ_on_the_same_seed(methods_campaign):
    """Each method is its own controller: on one seed no two give the same run."""
    _, rows = methods_campaign
    for key in ("A", "B"):
        for seed in SEEDS:
            runs = {r["method"]: r for r in rows if r["case"] == key and r["seed"] == seed}
            outcomes = {(float(runs[m]["min_d"]), float(runs[m]["share_active"])) for m in METHODS}
            assert len(outcomes) == len(METHODS), (key, seed, outcomes)


def test_without_methods_the_tasks_are_as_before():
    require_fmus("A")
    grid = sweep.grid([])
    plain = campaign.make_tasks(["A"], 2, 5, 1.0, grid, FMU_DIR)
    assert [(t.seed, t.bypass, t.method) for t in plain] == [
        (5, False, None),
        (5, True, None),
        (6, False, None),
        (6, True, None),
    ]
    assert all("method" not in t.parameters.get("controller", {}) for t in plain)
    codes = campaign_methods.method_codes(["cbf", "ssm"], ["A"], FMU_DIR)
    tasks = campaign.make_tasks(["A"], 2, 5, 1.0, grid, FMU_DIR, codes)
    assert [(t.seed, t.method) for t in tasks] == [
        (5, "cbf"), (5, "ssm"), (5, ""), (6, "cbf"), (6, "ssm"), (6, ""),
    ]  # fmt: skip
    for t in tasks:
        assert t.parameters.get("controller", {}).get("method") == codes.get(t.method)


def test_methods_with_a_sweep_run_every_method_at_every_configuration(tmp_path):
    require_fmus("A")
    argv = ["--cases", "A", "--n", "1", "--seed", "3", "--duration", "2", "--jobs", "2"]
    argv += ["--fmu-dir", str(FMU_DIR), "--out", str(tmp_path), "--no-progress"]
    argv += ["--methods", "cbf,pfm", "--sweep", "dmin=0.05,0.1"]
    assert campaign.main(argv) == 0
    with open(tmp_path / "campaign.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    seen = {(r["configuration"], r["method"], float(r["controller.dmin"])) for r in rows}
    assert seen == {(f"dmin={v}", m, float(v)) for v in ("0.05", "0.1") for m in ("cbf", "pfm", "")}
    text = (tmp_path / "campaign_methods.md").read_text()
    assert "| configuration | method |" in text and "| dmin=0.1 | pfm |" in text
    assert (tmp_path / "campaign_methods.png").read_bytes()[:8] == PNG


@pytest.mark.parametrize(
    ("extra", "message"),
    [
        (["--methods", "ssa,warp"], r"'warp' is not a method \(methods: ssa_paper, ssa, cbf"),
        (["--methods", "ssa,ssa"], "given twice"),
        (["--methods", "ssa,,cbf"], "non-empty names"),
        (["--methods", "ssa", "--sweep", "method=cbf"], "give one of them"),
    ],
)
def test_bad_methods_are_refused_before_any_run(tmp_path, capsys, extra, message):
    require_fmus("A", "B")
    with pytest.raises(SystemExit) as exit_info:
        campaign.main(base_argv(tmp_path, *extra))
    assert exit_info.value.code == 2
    assert re.search(message, capsys.readouterr().err)
    assert not any(tmp_path.iterdir()), "nothing is written"


def test_case_studies_have_a_row_per_method(tmp_path):
    require_fmus("B")
    argv = ["--cases", "B", "--duration", "3", "--methods", "ssa,ssm,pfm"]
    assert run_case_studies.main([*argv, "--fmu-dir", str(FMU_DIR), "--out", str(tmp_path)]) == 0
    text = (tmp_path / "summary.md").read_text()
    methods_part = text.split("## Methods compared")[1]
    lines = [line for line in methods_part.splitlines() if line.startswith("| B |")]
    assert [line.split("|")[2].strip() for line in lines] == ["ssa", "ssm", "pfm"]
    assert (tmp_path / "case_b_methods.png").read_bytes()[:8] == PNG


def test_stop_resume_times():
    # 0 pass-through, 1 modified, 2 relaxed, 3 braking: a stop left through 2 lasts until 1.
    status = np.array([0, 3, 3, 0, 1, 3, 2, 2, 1, 0, 3, 3])
    times = safety_metrics.stop_resume_times(status, 0.5, (3, 4), (0, 1))
    assert times == [1.0, 1.5, 1.0]
    assert safety_metrics.stop_resume_times(np.zeros(5), 0.1, (3, 4), (0, 1)) == []
