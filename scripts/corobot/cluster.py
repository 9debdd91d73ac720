"""The campaign's runs on a Dask cluster: an embedded `LocalCluster` of worker processes, or an
existing cluster given by its scheduler address (`dask scheduler` / `dask worker`).

Workers share no filesystem with the client. The client uploads the `corobot` package as a zip
(importable on every worker) and one archive of the FMUs the campaign needs; both are Dask
worker plugins, so a worker that joins or restarts later gets them too. Each worker unpacks the
archive once into its own temporary folder (`shipped_fmu_dir`). A run is a pure function of its
task: when a worker dies, the scheduler runs its tasks again elsewhere, and the results come
back in task order whatever worker ran them.
"""

from __future__ import annotations

import contextlib
import hashlib
import logging
import tempfile
import threading
import time
import uuid
import zipfile
from collections.abc import Callable
from pathlib import Path

from . import campaign_runs

PACKAGE_DIR = Path(__file__).resolve().parent

_SHIPPED: dict[str, Path] = {}
_SHIPPED_LOCK = threading.Lock()


def package_archive(folder: Path) -> Path:
    """A zip of the `corobot` package's Python files, written in `folder`."""
    path = folder / "corobot.zip"
    with zipfile.ZipFile(path, "w", zipfile.ZIP_DEFLATED) as zf:
        for source in sorted(PACKAGE_DIR.glob("*.py")):
            zf.write(source, f"corobot/{source.name}")
    return path


def fmu_archive(fmu_paths: list[Path], folder: Path) -> Path:
    """One zip of the FMUs (stored, they are zips already), named after a digest of their bytes
    so that campaigns with other FMUs on the same cluster never mix them up."""
    digest = hashlib.sha256()
    for path in sorted(fmu_paths):
        digest.update(path.name.encode() + b"\0" + path.read_bytes())
    path = folder / f"corobot_fmus_{digest.hexdigest()[:16]}.zip"
    with zipfile.ZipFile(path, "w", zipfile.ZIP_STORED) as zf:
        for fmu in sorted(fmu_paths):
            zf.write(fmu, fmu.name)
    return path


def shipped_fmu_dir(archive_name: str) -> Path:
    """On a worker: the folder of the shipped FMUs, unpacked from the uploaded archive the
    first time a task of this worker asks for it."""
    from distributed import get_worker

    with _SHIPPED_LOCK:
        if archive_name not in _SHIPPED:
            worker_dir = Path(get_worker().local_directory)
            target = Path(tempfile.mkdtemp(prefix="corobot_fmus_", dir=worker_dir))
            with zipfile.ZipFile(worker_dir / archive_name) as zf:
                zf.extractall(target)
            _SHIPPED[archive_name] = target
        return _SHIPPED[archive_name]


def run_shipped(task: campaign_runs.Task, archive_name: str) -> dict:
    """On a worker: one run with the shipped FMUs."""
    return campaign_runs.run_task(task, shipped_fmu_dir(archive_name))


@contextlib.contextmanager
def connect(scheduler: str | None, jobs: int):
    """A Dask client of the cluster at `scheduler`, else of an embedded LocalCluster of `jobs`
    single-threaded worker processes on 127.0.0.1; closed (with the embedded cluster) on exit."""
    from distributed import Client, LocalCluster

    if scheduler is not None:
        with Client(scheduler, timeout="30s") as client:
            yield client
        return
    with (
        LocalCluster(
            n_workers=jobs,
            threads_per_worker=1,
            processes=True,
            host="127.0.0.1",
            dashboard_address=None,
            silence_logs=logging.ERROR,
        ) as cluster,
        Client(cluster) as client,
    ):
        yield client


def ship(client, fmu_paths: list[Path]) -> Path:
    """Upload the `corobot` package and one archive of `fmu_paths` to the cluster (a worker that
    joins later gets them too); the FMU archive's path (gone when this returns; its name is what
    the workers know it by). An existing cluster's scheduler gets the package as well, to read
    the tasks. An embedded cluster's scheduler runs in this process and already has it: sent
    there, it would reload `corobot` from a zip deleted with the cluster, and a submodule first
    imported after a campaign could not be found."""
    from distributed.diagnostics.plugin import UploadFile

    embedded = client.cluster is not None
    with tempfile.TemporaryDirectory(prefix="corobot_ship_") as folder:
        package = package_archive(Path(folder))
        archive = fmu_archive(fmu_paths, Path(folder))
        for path, load in ((package, True), (archive, False)):
            if embedded:
                plugin = UploadFile(str(path), load=load)
                client.register_plugin(plugin, name=f"{path.name}-{uuid.uuid4().hex[:8]}")
            else:
                client.upload_file(str(path), load=load)
    return archive


def workers(client) -> set[str]:
    """Addresses of the workers the scheduler currently knows."""
    return set(client.scheduler_info().get("workers", {}))


def run_tasks(
    client,
    tasks: list[campaign_runs.Task],
    fmu_paths: list[Path],
    on_result: Callable[[int], None] | None = None,
) -> tuple[list[dict], int]:
    """Every task on the cluster; returns the results in task order and how many workers left
    the cluster meanwhile. `on_result(done)` is called after each result."""
    from distributed import as_completed

    archive = ship(client, fmu_paths)
    token = uuid.uuid4().hex[:8]
    keys = [f"corobot-run-{token}-{i}" for i in range(len(tasks))]
    futures = client.map(run_shipped, tasks, archive_name=archive.name, key=keys, pure=False)
    position = {f.key: i for i, f in enumerate(futures)}
    results: list[dict | None] = [None] * len(tasks)
    seen, lost = workers(client), set()
    last_look = time.monotonic()
    for done, future in enumerate(as_completed(futures), start=1):
        results[position[future.key]] = future.result()
        future.release()
        # Asking the scheduler costs a round trip: once a second, and at the end.
        if done == len(tasks) or time.monotonic() - last_look > 1.0:
            now, last_look = workers(client), time.monotonic()
            lost |= seen - now
            seen |= now
        if on_result is not None:
            on_result(done)
    return results, len(lost)
