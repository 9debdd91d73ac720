"""Python side of corobot_safety: co-simulation master, SSP parsing, case studies, plots, campaign.

Modules:
- `geometry`: capsule distances and robot forward kinematics in numpy, independent of the Rust
  code (used by the tests as an oracle and by the plots);
- `ssp`: a small SSP 1.0 system-description reader and writer;
- `cosim`: the fmpy Gauss-Seidel co-simulation master;
- `cases`: the two case studies of the paper (A: planar arm + disk, B: M16iB + 10-capsule human);
- `enumerations`: the FMUs' named codes (status, criterion, scenario, ...) read from their
  model descriptions;
- `scene`: robot and human capsules of a recorded run at one step;
- `plots`: matplotlib figures in the style of the paper's Figs. 10 and 13;
- `campaign`: the seeded random-scenario validation campaign (command line and tasks), with
  `campaign_runs` (one run, a pure function of its task), `sweep` (parameter grids),
  `cluster` (Dask: shipping the package and FMUs, running tasks), `progress`,
  `campaign_report` (Markdown and CSV) and `campaign_plots` (figures).
"""
