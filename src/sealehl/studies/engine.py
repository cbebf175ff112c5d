"""The point runner of sealehl's studies: each point a case, run on a Dask worker, its result
kept on disk so that a rerun computes only what is missing.

A :class:`Point` is a validated case, the labels it carries in a study (swept parameter ->
SI value) and a key: a hash of the case (its SI dump and the content of the input files it
names), of the function that computes it and of the sealehl version. :func:`run_points` runs
the points on a :class:`distributed.LocalCluster` of single-threaded worker processes (or on an
existing scheduler) and stores each result as ``folder/points/<key>.nc``; a point whose file
is there already is not run again, and a point that fails is recorded and does not stop the
others. The sweep (:mod:`sealehl.studies.sweep`) and the Stribeck curve build their points here.
"""

from __future__ import annotations

import contextlib
import hashlib
import logging
import os
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import xarray as xr

from .._version import __version__
from ..case import FILE_FIELDS, Case, case_to_toml
from ..errors import CaseError
from ..table_cache import code_fingerprint

#: The sub-folder of a study's folder that holds one NetCDF file per point.
POINTS_FOLDER = "points"

#: Thread limits of the worker processes: one core each, so that two workers on two cores do
#: not oversubscribe them (XLA's CPU client, BLAS and OpenMP pools would take every core).
WORKER_ENV = {
    "OMP_NUM_THREADS": "1", "MKL_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1",
    "NUMEXPR_NUM_THREADS": "1", "VECLIB_MAXIMUM_THREADS": "1",
    "XLA_FLAGS": "--xla_cpu_multi_thread_eigen=false intra_op_parallelism_threads=1",
}

#: How long to try to reach a scheduler given by its address.
SCHEDULER_TIMEOUT = "10s"

#: The statuses of an :class:`Outcome`.
STATUSES = ("completed", "failed", "error")


@dataclass(frozen=True)
class Point:
    """One run of a study: ``key`` (stable, file-safe: see :func:`point_key`), the validated
    ``case`` and its ``labels`` (swept parameter -> SI value, a float or a string)."""

    key: str
    case: Case
    labels: dict = field(default_factory=dict)


@dataclass(frozen=True)
class Outcome:
    """What became of a point: ``status`` "completed", "failed" (the simulation failed; its
    Dataset up to the failure is stored) or "error" (an exception outside the simulation, e.g.
    an input file that cannot be read, or a worker that died; nothing stored); ``path`` of the
    stored Dataset (None without one); ``message`` why it failed; ``reused`` when the stored
    result of an earlier run was taken instead of running the point."""

    key: str
    status: str
    path: Path | None
    message: str | None
    reused: bool


def compute_name(compute: Callable | None) -> str:
    """The importable name of a compute function (``"sealehl.simulation.simulate"``)."""
    if compute is None:
        return "sealehl.simulation.simulate"
    module = getattr(compute, "__module__", None)
    qualname = getattr(compute, "__qualname__", None)
    if not module or not qualname or "<" in qualname:
        raise CaseError(f"compute = {compute!r}: must be a module-level function (Case -> "
                        "xarray.Dataset) that Dask can send to its workers by name, e.g. "
                        "sealehl.simulate")
    return f"{module}.{qualname}"


def point_key(case: Case, compute: Callable | None = None) -> str:
    """A stable, file-safe name of a point: the first 20 hex digits of a SHA-256 of the case
    as SI TOML (names of input files absolute), the content of each input file it names, the
    compute function's name, the sealehl version and its source (every module: an edit of the
    code makes new keys, so a rerun never reuses a point the old code computed). The same case
    computed by the same code gets the same key in every process and every session."""
    h = hashlib.sha256()
    h.update(case_to_toml(case, files_from=Path.cwd()).encode())
    for section, key in FILE_FIELDS:
        name = getattr(getattr(case, section, None), key, None)
        if isinstance(name, str):
            try:
                h.update(Path(name).read_bytes())
            except OSError:  # (the run reports the missing file; the name alone is hashed)
                h.update(b"\x00missing")
    h.update(compute_name(compute).encode())
    h.update(__version__.encode())
    h.update(code_fingerprint(None).encode())
    return h.hexdigest()[:20]


def make_point(case: Case, labels: dict, compute: Callable | None = None) -> Point:
    """The :class:`Point` of ``case`` with its ``labels``, keyed for ``compute``."""
    if not isinstance(case, Case):
        raise CaseError(f"case = {case!r}: expected a validated sealehl Case "
                        "(sealehl.load_case(...))")
    return Point(point_key(case, compute), case, dict(labels))


def point_path(folder: str | Path, key: str) -> Path:
    """Where the Dataset of the point ``key`` is stored in a study's ``folder``."""
    return Path(folder) / POINTS_FOLDER / f"{key}.nc"


def stored_outcome(folder: str | Path, key: str) -> Outcome | None:
    """The :class:`Outcome` of a point stored by an earlier run (``reused``), or None."""
    path = point_path(folder, key)
    if not path.is_file():
        return None
    try:
        with xr.open_dataset(path, engine="h5netcdf") as ds:
            attrs = dict(ds.attrs)
    except (OSError, ValueError):  # (unreadable: run it again; the rename keeps it whole)
        return None
    status = "failed" if attrs.get("status") == "failed" else "completed"
    return Outcome(key, status, path, attrs.get("failure") if status == "failed" else None,
                   True)


def remove_stale_temp_files(folder: str | Path) -> list[Path]:
    """Remove the temporary files of point writers that died (``points/.<key>.nc.<pid>.tmp``
    of a sweep killed while it wrote a point); return them."""
    removed = []
    for tmp in (Path(folder) / POINTS_FOLDER).glob(".*.nc.*.tmp"):
        pid = tmp.name.rsplit(".", 2)[-2]
        if pid.isdigit() and not _alive(int(pid)):
            tmp.unlink(missing_ok=True)
            removed.append(tmp)
    return removed


def _alive(pid: int) -> bool:
    if os.name != "posix":  # (os.kill(pid, 0) would end the process there): keep its file
        return True
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except OSError:  # (another user's process, or no way to tell: keep its file)
        return True
    return True


def _compute(case: Case, compute: Callable | None):
    """On a worker: ``compute(case)`` -> (status, message, Dataset or None); an exception is
    the status "error" with its message (the other points go on)."""
    try:
        if compute is None:
            from ..simulation import simulate as compute
        ds = compute(case)
        if not isinstance(ds, xr.Dataset):
            return "error", f"compute returned {type(ds).__name__}, not an xarray.Dataset", None
    except Exception as exc:  # noqa: BLE001 (recorded as the point's outcome)
        return "error", f"{type(exc).__name__}: {exc}", None
    if ds.attrs.get("status") == "failed":
        return "failed", str(ds.attrs.get("failure", "the simulation failed")), ds
    return "completed", None, ds


def _store(ds: xr.Dataset, path: Path) -> None:
    from ..io.netcdf import write_dataset  # (a temporary name, then a rename)

    path.parent.mkdir(parents=True, exist_ok=True)
    write_dataset(ds, path)


def default_workers(points: int) -> int:
    """Worker processes of a local cluster: one per usable core, no more than the points."""
    try:
        cores = len(os.sched_getaffinity(0))
    except AttributeError:  # (not on every platform)
        cores = os.cpu_count() or 1
    return max(1, min(cores, points))


@contextlib.contextmanager
def _client(scheduler: str | None, workers: int):
    """A Dask client: of an existing scheduler at ``scheduler``, or of a new local cluster of
    ``workers`` single-threaded worker processes (closed on leaving)."""
    from distributed import Client, LocalCluster

    if scheduler is not None:
        try:
            client = Client(scheduler, timeout=SCHEDULER_TIMEOUT)
        except (OSError, TimeoutError, ValueError) as exc:
            raise CaseError(f"scheduler {scheduler!r}: cannot connect ({exc}); give the address "
                            "of a running Dask scheduler, e.g. tcp://10.0.0.5:8786") from None
        with client:
            yield client
        return
    try:  # (the scheduler's web server on a free port: another cluster may hold Dask's 8787)
        cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                               host="127.0.0.1", dashboard_address=":0",
                               silence_logs=logging.ERROR, env=WORKER_ENV)
    except RuntimeError as exc:  # ("Nanny failed to start": the worker processes died)
        raise CaseError(
            f"the local Dask cluster of {workers} worker process(es) did not start ({exc}); a "
            "script that runs a study must call it under `if __name__ == \"__main__\":` (each "
            "worker process imports the script again)") from None
    with cluster, Client(cluster) as client:
        yield client


def check_workers(workers: int | None, scheduler: str | None) -> None:
    """CaseError for a worker count that is not a whole number of 1 or more, or one given with
    a scheduler (whose cluster has its own workers)."""
    if workers is None:
        return
    if isinstance(workers, bool) or not isinstance(workers, int) or workers < 1:
        raise CaseError(f"workers = {workers!r}: must be a whole number of 1 or more, e.g. 2")
    if scheduler is not None:
        raise CaseError(f"workers = {workers}: the workers of scheduler {scheduler!r} are its "
                        "own; give workers only for the local cluster")


def run_points(points: Sequence[Point], folder: str | Path, *, compute: Callable | None = None,
               scheduler: str | None = None, workers: int | None = None,
               progress: bool = True) -> list[Outcome]:
    """Run every point on a Dask worker and return their :class:`Outcome` s, in order.

    ``compute`` is a picklable module-level callable Case -> xarray.Dataset (default
    :func:`sealehl.simulate`). The points run on a local cluster of ``workers`` single-threaded
    worker processes (default: one per core, no more than the points; :data:`WORKER_ENV`), or
    on the workers of the running Dask scheduler at ``scheduler`` (an address such as
    ``tcp://10.0.0.5:8786``; its workers need sealehl and the input files the cases name).
    Each result comes back to this process, which writes it to ``folder/points/<key>.nc``
    (a temporary name, then a rename: complete or absent). A point whose file exists already is
    not run again (``reused``); a failed simulation is stored too (its Dataset up to the
    failure) and reused as such; an error (an exception, a worker that died) stores nothing, so
    the next run tries the point again. Points with the same key run once. ``progress``: a
    rich progress bar over the points.
    """
    check_workers(workers, scheduler)
    name = compute_name(compute)  # (refuses a lambda before anything starts)
    folder = Path(folder)
    remove_stale_temp_files(folder)
    done: dict[str, Outcome] = {}
    todo: dict[str, Point] = {}
    for p in points:
        if p.key in done or p.key in todo:
            continue
        stored = stored_outcome(folder, p.key)
        if stored is not None:
            done[p.key] = stored
        else:
            todo[p.key] = p
    total, reused = len(done) + len(todo), list(done.values())
    if not todo:
        if progress:
            _Bar(total, reused).stop()
        return [done[p.key] for p in points]
    n = workers if workers is not None else default_workers(len(todo))
    with _client(scheduler, n) as client:  # (a scheduler that cannot be reached: CaseError)
        (folder / POINTS_FOLDER).mkdir(parents=True, exist_ok=True)
        bar = _Bar(total, reused) if progress else None
        try:
            _gather(client, todo, folder, compute, name, done, bar)
        finally:
            if bar is not None:
                bar.stop()
    return [done[p.key] for p in points]


def _gather(client, todo: dict[str, Point], folder: Path, compute, name: str,
            done: dict[str, Outcome], bar) -> None:
    """Submit the points, and store each result as it comes back."""
    from distributed import as_completed

    futures = {client.submit(_compute, p.case, compute, key=f"sealehl-{name}-{k}",
                             pure=False, retries=0): k for k, p in todo.items()}
    for future in as_completed(futures):
        key = futures[future]
        try:
            status, message, ds = future.result()
        except Exception as exc:  # noqa: BLE001 (a worker died, a result that cannot travel)
            status, message, ds = "error", f"{type(exc).__name__}: {exc}", None
        path = None
        if ds is not None:
            path = point_path(folder, key)
            try:
                _store(ds, path)
            except (OSError, ValueError) as exc:
                status, message, path = "error", f"cannot write {path}: {exc}", None
        future.release()
        done[key] = Outcome(key, status, path, message, False)
        if bar is not None:
            bar.advance(status)


class _Bar:
    """The progress bar over points: done of all, with the failed and reused counts."""

    def __init__(self, total: int, reused: list[Outcome]) -> None:
        from rich.progress import (
            BarColumn,
            MofNCompleteColumn,
            Progress,
            TextColumn,
            TimeElapsedColumn,
            TimeRemainingColumn,
        )

        self._bar = Progress(TextColumn("[bold]points"), BarColumn(), MofNCompleteColumn(),
                             TextColumn("failed {task.fields[failed]}"),
                             TextColumn("reused {task.fields[reused]}"), TimeElapsedColumn(),
                             TimeRemainingColumn(), transient=False)
        self._failed = sum(o.status != "completed" for o in reused)
        self._task = self._bar.add_task("points", total=total, completed=len(reused),
                                        failed=self._failed, reused=len(reused))
        self._bar.start()

    def advance(self, status: str) -> None:
        self._failed += status != "completed"
        self._bar.update(self._task, advance=1, failed=self._failed)

    def stop(self) -> None:
        self._bar.stop()


def outcomes_summary(outcomes: Iterable[Outcome]) -> str:
    """``"4 points: 3 completed, 1 failed; 2 reused from an earlier run"``."""
    outcomes = list(outcomes)
    counts = {s: sum(o.status == s for o in outcomes) for s in STATUSES}
    reused = sum(o.reused for o in outcomes)
    parts = [f"{counts['completed']} completed"]
    parts += [f"{counts[s]} {s}" for s in STATUSES[1:] if counts[s]]
    return f"{len(outcomes)} points: " + ", ".join(parts) + (
        f"; {reused} reused from an earlier run" if reused else "")
