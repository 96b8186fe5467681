"""Batch studies (``railsim batch``): many resolved cases, run on a process pool or a Dask cluster.

A study (:class:`railsim.config.study.StudyConfig`) expands into runs; each run is resolved
into a :class:`railsim.case.Case` before anything runs (a bad path or value stops the study
there, naming the run and the override), then executed by a worker that receives only the case
and the folder to write to. Each run gives one row of the results table: the swept values, the
curving quantities of :mod:`railsim.results.metrics`, the stop reason, the wall time.

Results folder (``-o DIR``)::

    DIR/results.parquet    one row per run (CSV too with --csv); metadata: the study file,
                           the package versions
    DIR/runs/<id>.mcap     each run's file (study field ``mcap: true``)

The table is rewritten (atomically) after every finished run, so Ctrl-C or a crash leaves a
consistent table; ``--resume`` skips the runs whose resolved case (:meth:`Case.key`) already has a
row, except rows that were interrupted or failed outside the simulation (``status`` ``interrupted``
or ``error``). Results depend only on the case, never on the scheduler or the number of workers.
"""

from __future__ import annotations

import itertools
import json
import math
import os
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable

import yaml

from railsim.case import Case, resolve_case
from railsim.config.base import load_model
from railsim.config.study import StudyConfig
from railsim.errors import RailsimInputError

TABLE = "results.parquet"
#: statuses of rows that --resume runs again
RERUN = ("interrupted", "error")


@dataclass
class RunSpec:
    """One run of a study: its swept values, the overrides and the resolved case."""

    index: int
    params: dict[str, Any]
    factor: str
    overrides: list[str]
    case: Case
    key: str = ""
    seed: int = 0
    run_id: str = ""
    extra: dict = field(default_factory=dict)


def _fmt(value: Any) -> str:
    """A value as an override's right-hand side (YAML flow style)."""
    if isinstance(value, str):
        return value
    return yaml.safe_dump(value, default_flow_style=True).strip().removesuffix("...").strip()


def expand(study: StudyConfig) -> list[tuple[dict, str]]:
    """The design's points: a list of ({path: value}, factor) with factor the path varied
    (one_at_a_time; ``base`` for the base point) or the design's name."""
    f = study.factors
    if study.design == "grid":
        pts = [(dict(zip(f, combo)), "grid") for combo in itertools.product(*f.values())]
    elif study.design == "zip":
        pts = [(dict(zip(f, combo)), "zip") for combo in zip(*f.values())]
    else:
        base = {k: study.base.get(k, v[0]) for k, v in f.items()}
        pts = [(dict(base), "base")]
        for k, values in f.items():
            for v in values:
                if v == base[k]:
                    continue  # the base run itself
                p = dict(base)
                p[k] = v
                pts.append((p, k))
    if study.cross:
        crossed = []
        for combo in itertools.product(*study.cross.values()):
            c = dict(zip(study.cross, combo))
            crossed.extend(({**c, **p}, fac) for p, fac in pts)
        pts = crossed
    return pts


def plan(study_path, study: StudyConfig | None = None) -> tuple[StudyConfig, list[RunSpec]]:
    """Read a study and resolve every run; nothing runs if any run cannot be resolved."""
    study_path = Path(study_path).resolve()
    study = study or load_model(study_path, StudyConfig)
    scen = (study_path.parent / study.scenario).resolve()
    if not scen.is_file():
        raise RailsimInputError(f"base scenario {scen} not found", file=str(study_path), field="scenario")
    fixed = [f"{k}={_fmt(v)}" for k, v in study.set.items()]
    specs = []
    for i, (params, factor) in enumerate(expand(study)):
        sets = fixed + [f"{k}={_fmt(v)}" for k, v in params.items()]
        try:
            case = resolve_case(scen, sets)
        except RailsimInputError as exc:
            where = ", ".join(f"{k} = {v!r}" for k, v in params.items())
            raise RailsimInputError(f"run {i} ({where}): {exc}", file=str(study_path)) from None
        key = case.key()
        specs.append(RunSpec(index=i, params=params, factor=factor, overrides=sets, case=case, key=key,
                             seed=(int(key[:8], 16) ^ study.seed) & 0x7FFFFFFF, run_id=f"r{i:04d}-{key[:8]}"))
    return study, specs


def execute(spec: RunSpec, out_dir: str, keep_mcap: bool, settle: float) -> dict:
    """Run one case in this process and return its row (what a worker does).

    Never raises for a failing run: an exception becomes ``status = error`` with its message.
    """
    for var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
        os.environ.setdefault(var, "1")
    from railsim.simulate import run_case

    runs = Path(out_dir) / "runs"
    runs.mkdir(parents=True, exist_ok=True)
    mcap = runs / (f"{spec.run_id}.mcap" if keep_mcap else f".{spec.run_id}.tmp.mcap")
    row = _row_head(spec)
    t0 = time.perf_counter()
    try:
        summary = run_case(spec.case, mcap)
        row.update(status=summary["stop_reason"], message=summary["stop_message"] or "",
                   simulated_time_s=summary["simulated_time"], distance_m=summary["distance"],
                   real_time_factor=summary["real_time_factor"])
        row.update(_metrics(spec.case, mcap, settle))
    except Exception as exc:  # noqa: BLE001 - recorded in the row; the study goes on
        row.update(status="error", message=f"{type(exc).__name__}: {exc}")
    finally:
        if not keep_mcap:
            mcap.unlink(missing_ok=True)
    row["wall_time_s"] = time.perf_counter() - t0
    row["mcap"] = str(mcap.relative_to(out_dir)) if keep_mcap and mcap.exists() else ""
    return row


def expected_simulated_time(case: Case) -> float:
    """The simulated time a case will run for if nothing stops it early [s].

    Its duration, or its distance at its speed, cut at the end of its track
    (:func:`railsim.simulate.run_span`, as :func:`railsim.simulate.run_case` stops it). The
    study sends the longest runs to the workers first: a run's wall time grows with its
    simulated time (a 10 km/h run of the seed-001 track simulates 35 s, a 60 km/h run 6 s), and
    longest-first keeps one worker from being left with a long run while the others are done.
    """
    from railsim.simulate import run_span

    _, _, _, T, T_track = run_span(case)
    return min(T, T_track)


def _row_head(spec: RunSpec) -> dict:
    row = {"run": spec.index, "run_id": spec.run_id, "case_key": spec.key, "factor": spec.factor,
           "seed": spec.seed}
    for k, v in spec.params.items():
        row[k] = v if isinstance(v, (int, float, str, bool)) else json.dumps(v)
    return row


def _metrics(case: Case, mcap: Path, settle: float) -> dict:
    from railsim.profiles.profile import load_profile
    from railsim.results.metrics import flange_angle, run_metrics
    from railsim.results.reader import read_run
    from railsim.track.alignment import Alignment

    run = read_run(mcap)
    al = Alignment.from_config(case.track)
    angles = {}
    cache = {}
    for w in case.vehicle.wheelsets:
        if w.wheel_profile not in cache:
            cache[w.wheel_profile] = flange_angle(load_profile(w.wheel_profile, "wheel"))
        angles[w.name] = cache[w.wheel_profile]
    return run_metrics(run, al, case.scenario.contact.friction, angles, settle)


# --------------------------------------------------------------------------------- the table
def read_table(path) -> list[dict]:
    """Rows of a results table (Parquet)."""
    import pyarrow.parquet as pq

    return pq.read_table(path).to_pylist()


def write_table(path: Path, rows: list[dict], study_text: str, csv: bool = False) -> None:
    """Write the rows (sorted by run) atomically, with the study and versions as metadata."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    from railsim.simulate import _versions

    rows = sorted(rows, key=lambda r: r["run"])
    cols: list[str] = []
    for r in rows:
        cols.extend(k for k in r if k not in cols)
    data = {c: [r.get(c) for r in rows] for c in cols}
    for c, vals in data.items():  # one type per column: numbers stay numbers, the rest text
        kinds = {type(v) for v in vals if v is not None}
        if kinds <= {int, float} and float in kinds:
            data[c] = [float("nan") if v is None else float(v) for v in vals]
        elif len(kinds) > 1:
            data[c] = [None if v is None else str(v) for v in vals]
    table = pa.table(data)
    table = table.replace_schema_metadata({"railsim.study": study_text,
                                           "railsim.versions": json.dumps(_versions())})
    tmp = path.with_name(path.name + ".part")
    pq.write_table(table, tmp)
    os.replace(tmp, path)
    if csv:
        import pyarrow.csv as pcsv

        tmpc = path.with_suffix(".csv.part")
        pcsv.write_csv(table, tmpc)
        os.replace(tmpc, path.with_suffix(".csv"))


# --------------------------------------------------------------------------------- schedulers
class _Pool:
    """A uniform face over a process pool and a Dask client: submit, as_completed, close."""

    def __init__(self, scheduler: str, workers: int):
        for var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
            os.environ.setdefault(var, "1")  # spawned workers read these when they import numpy
        self.kind = scheduler
        self.cluster = None
        if scheduler == "local":
            import multiprocessing
            from concurrent.futures import ProcessPoolExecutor

            self.ex = ProcessPoolExecutor(max_workers=workers, mp_context=multiprocessing.get_context("spawn"))
        else:
            try:
                from distributed import Client, LocalCluster
            except ImportError:
                raise RailsimInputError("--scheduler dask-local or an address needs dask.distributed: "
                                        "pip install 'railsim[cluster]'", field="--scheduler") from None
            if scheduler == "dask-local":
                self.cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                                            dashboard_address=None)
                self.ex = Client(self.cluster)
            else:
                try:
                    self.ex = Client(scheduler, timeout="20s")
                except OSError as exc:
                    raise RailsimInputError(f"cannot reach the Dask scheduler at {scheduler}: {exc}",
                                            field="--scheduler") from None

    def submit(self, fn, *args):
        if self.kind == "local":
            return self.ex.submit(fn, *args)
        return self.ex.submit(fn, *args, pure=False)

    def as_completed(self, futures):
        if self.kind == "local":
            from concurrent.futures import as_completed

            return as_completed(futures)
        from distributed import as_completed

        return as_completed(futures)

    def close(self, cancel: bool = False):
        if self.kind == "local":
            self.ex.shutdown(wait=not cancel, cancel_futures=cancel)
        else:
            self.ex.close()
            if self.cluster is not None:
                self.cluster.close()


def run_study(study_path, out_dir, workers: int = 1, scheduler: str = "local", resume: bool = False,
              csv: bool = False, progress: Callable[[int, int, dict | None], None] | None = None) -> dict:
    """Run a study; write its results table; return a summary.

    Parameters
    ----------
    study_path : str or Path
        Study YAML.
    out_dir : str or Path
        Results folder.
    workers : int
        Worker processes (process pool or local Dask cluster).
    scheduler : str
        ``local`` (process pool), ``dask-local`` (a ``distributed.LocalCluster``), or the address
        of a running Dask scheduler (``tcp://host:8786``).
    resume : bool
        Keep the rows of an existing table and run only the missing cases.
    progress : callable, optional
        ``progress(done, total, row)`` after each run (``row`` None at the start).

    Returns
    -------
    dict
        ``table`` (path), ``runs`` (in the study), ``ran``, ``skipped``, ``failed`` and ``status``
        counts.
    """
    study_path = Path(study_path)
    study, specs = plan(study_path)
    out_dir = Path(out_dir).resolve()
    out_dir.mkdir(parents=True, exist_ok=True)
    table = out_dir / TABLE
    rows: dict[str, dict] = {}
    if table.exists():
        if not resume:
            raise RailsimInputError(f"{table} exists: give --resume to continue that study, or another -o",
                                    field="-o")
        for r in read_table(table):
            if r.get("status") not in RERUN:
                rows[r["case_key"]] = r
    todo = [s for s in specs if s.key not in rows]
    keys = {s.key for s in specs}
    rows = {k: r for k, r in rows.items() if k in keys}
    for s in specs:  # the same case under another index (study edited): take this study's numbering
        if s.key in rows:
            rows[s.key].update(run=s.index, factor=s.factor)
    text = study_path.read_text()
    total = len(specs)
    done = total - len(todo)
    if progress:
        progress(done, total, None)
    failed = 0
    if todo:
        pool = _Pool(scheduler, workers)
        # longest runs first (the table is written in run order whatever the order of completion)
        todo = sorted(todo, key=lambda s: -expected_simulated_time(s.case))
        futs = [pool.submit(execute, s, str(out_dir), study.mcap, study.settle_m) for s in todo]
        interrupted = False
        try:
            for f in pool.as_completed(futs):
                row = f.result()
                rows[row["case_key"]] = row
                failed += row["status"] in ("error", "solver error", "diverged", "stalled", "suspension out of range")
                write_table(table, list(rows.values()), text, csv)
                done += 1
                if progress:
                    progress(done, total, row)
        except KeyboardInterrupt:
            interrupted = True
            raise
        finally:
            pool.close(cancel=interrupted)
    elif not table.exists():
        write_table(table, list(rows.values()), text, csv)
    status: dict[str, int] = {}
    for r in rows.values():
        status[r["status"]] = status.get(r["status"], 0) + 1
    return {"table": str(table), "runs": total, "ran": len(todo), "skipped": total - len(todo),
            "failed": failed, "status": status}


__all__ = ["RunSpec", "execute", "expand", "expected_simulated_time", "plan", "read_table", "run_study", "write_table"]
