"""`hapamp batch`: run a sweep file's cases in parallel, resumable and fault-isolated.

    hapamp batch SWEEP.yaml --out DIR [--workers N] [--scheduler ADDRESS] [--engine E] [--dry-run] [--replace]
    python -m hapamp_sim.batch ...        (the same command)

The sweep file format and what counts as an error of the file (exit 2, nothing
written) or as a case that is invalid after expansion (a failed case) are in
`hapamp_sim.config.sweep`.

Where the cases run:

- by default a local process pool (`concurrent.futures.ProcessPoolExecutor`,
  spawn start method) with one worker per available core (`--workers N`);
  no server needed. A worker that dies (segfault, os._exit, out of memory)
  breaks the pool: the cases that were in flight are rerun one at a time in a
  fresh single-worker pool, the one that kills it again is recorded as
  crashed, and the batch goes on with a new pool;
- with `--scheduler tcp://HOST:PORT` (or a Dask scheduler JSON file) on an
  existing Dask distributed cluster (the `[dask]` extra; dask-jobqueue
  clusters for SLURM/PBS work the same). DIR must then be on a file system
  the workers see at the same path, and the workers need hapamp-sim (same
  version) installed. A worker process runs one case at a time, so start
  workers with `--nthreads 1` and one process per core. A case that kills its
  worker is retried by Dask on other workers
  (`distributed.scheduler.allowed-failures`) and then recorded as crashed.

DIR layout::

    DIR/.hapamp-batch          marks a batch folder and names its sweep (a rerun of that sweep resumes it)
    DIR/sweep.yaml             the sweep file as given (last run)
    DIR/cases/<id>/            one complete run folder per finished case (see hapamp_sim.results.report),
                               plus batch_case.json (host, pid, wall time of the case)
    DIR/failed/<id>.json       one record per failed case: kind, error, traceback; retried on rerun
    DIR/results.csv            one row per case (also results.json)
    DIR/sweep.png              each summary metric against each swept key
    DIR/.staging/              cases being written (a case is built here and renamed into cases/)

A case is complete when DIR/cases/<id>/summary.json exists, and the folder only
appears there by a rename of a complete folder, so a killed batch never leaves a
case that looks complete; a rerun skips complete cases, retries failed ones and
clears .staging. A batch folder belongs to one sweep (its name, in the marker):
another sweep into it is refused (exit 2) unless --replace, which deletes what
the earlier batch wrote there and nothing else. Exit status: 0 all cases ok, 1
any case failed (or is invalid after expansion), 2 a bad sweep file or bad
arguments (or --out), 130 interrupted by Ctrl-C, 143 by SIGTERM (the results so
far are written first; see hapamp_sim.interrupts).

This module is light to import (no MuJoCo, numpy or matplotlib at import time);
the workers import the physics.
"""
from __future__ import annotations

import argparse
import csv
import io
import itertools
import json
import math
import os
import shutil
import signal
import socket
import sys
import threading
import time
import traceback
import warnings
from collections import deque
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Dict, Iterable, List, Optional, Sequence, Union

from .. import interrupts
from ..errors import HapampError, ScenarioError, SimulationDiverged, SimulationError
from ..config.scenario import Scenario
from ..config.sweep import ID_LENGTH, Case, Sweep, iter_cases, load_sweep

__all__ = ["run_batch", "BatchResult", "CaseTask", "run_case", "BatchUsageError", "add_arguments", "cli_main",
           "main", "sweep_figure", "METRICS", "RESULT_COLUMNS"]

MARKER = ".hapamp-batch"
LOCK = ".hapamp-batch.lock"
CASES = "cases"
FAILED = "failed"
STAGING = ".staging"
CASE_META = "batch_case.json"

#: The fixed leading columns of results.csv; the swept keys and the flattened summary follow.
RESULT_COLUMNS = ("case", "status", "error_kind", "error", "wall_time_s", "resumed", "origin", "folder", "host")

# The metrics drawn in sweep.png (a row of panels each, their targets dashed) are those registered with a
# batch rank in hapamp_sim.results.metrics (light: no numpy); METRICS lists them when asked.


def __getattr__(name: str):
    if name == "METRICS":  # (summary key, axis label) of each sweep.png row, read from the registry now
        from ..results.metrics import batch_panels
        return tuple((m.key, m.axis_label) for m in batch_panels())
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


_RESULTS_EVERY_S = 5.0  # rewrite results.csv/json at most this often while the batch runs
#: How long --scheduler waits for the scheduler to answer before giving up (exit 2).
CONNECT_TIMEOUT_S = 20.0
#: A sweep with more cases warns (one line on stderr) that it is large; its cases are expanded lazily.
CASE_WARN = 10_000
#: Distinct cases resolved before a batch starts (the start line counts complete / to run exactly when
#: the sweep has no more); the rest are resolved as workers take them.
PRESCAN = 64
#: Cases submitted to a Dask cluster ahead of the results, per worker thread (at least this many).
DASK_WINDOW = 4


class BatchUsageError(HapampError):
    """Bad arguments to `hapamp batch` (an --out that is not a batch folder, an unreachable scheduler): exit 2."""


# =========================================================================== the worker side
@dataclass(frozen=True)
class CaseTask:
    """What a worker needs to run one case (picklable, small)."""

    case_id: str
    scenario: Scenario
    out_dir: str  # absolute DIR
    engine: str = "auto"


# One case at a time per process: a Dask worker with several threads would otherwise draw figures
# (matplotlib) from several threads at once.
_RUN_LOCK = threading.Lock()


def _one_line(text: Any) -> str:
    return " ".join(str(text).split())


def _error_kind(exc: BaseException) -> str:
    if isinstance(exc, SimulationDiverged):
        return "diverged"
    if isinstance(exc, SimulationError):
        return "simulation"
    if isinstance(exc, ScenarioError):
        return "invalid"
    return "error"


def _record(task_id: str, status: str, **kw) -> Dict[str, Any]:
    rec = {"case": task_id, "status": status, "error_kind": None, "error": None, "traceback": None,
           "wall_time_s": None, "host": socket.gethostname(), "pid": os.getpid(), "summary": None}
    rec.update(kw)
    return rec


def _package_version() -> str:
    from .. import __version__
    return __version__


def run_case(task: CaseTask) -> Dict[str, Any]:
    """Run one case and write DIR/cases/<id>/ atomically; never raises for a case that fails.

    Returns a record: case, status ("ok" | "failed"), error_kind, error (one line),
    traceback, wall_time_s, host, pid, hapamp_version and summary (the summary.json
    content) when ok. The run folder is written to DIR/.staging first and renamed
    into DIR/cases/ when complete.
    """
    t0 = time.perf_counter()
    started = time.time()
    out = Path(task.out_dir)
    final = out / CASES / task.case_id
    version = _package_version()
    if (final / "summary.json").is_file():
        return _record(task.case_id, "ok", already=True, hapamp_version=version,
                       summary=json.loads((final / "summary.json").read_text()))
    staged = out / STAGING / f"{task.case_id}.{socket.gethostname()}.{os.getpid()}.{threading.get_ident()}"
    try:
        from .. import api  # the physics: imported in the worker only
        with _RUN_LOCK:
            staged.parent.mkdir(parents=True, exist_ok=True)
            if staged.exists():
                shutil.rmtree(staged, ignore_errors=True)
            res, said = _run_noting_mujoco(api, task, staged)  # the same folder as `hapamp run`
        wall = time.perf_counter() - t0
        meta = {"case": task.case_id, "wall_time_s": wall, "host": socket.gethostname(), "pid": os.getpid(),
                "started": _iso(started), "finished": _iso(time.time()), "engine": res.summary.get("engine"),
                "hapamp_version": version, "warnings": said}
        (staged / CASE_META).write_text(json.dumps(meta, indent=2) + "\n")
        final.parent.mkdir(parents=True, exist_ok=True)
        try:
            os.rename(staged, final)
        except OSError:
            if not (final / "summary.json").is_file():  # not a concurrent duplicate: a real failure
                raise
            shutil.rmtree(staged, ignore_errors=True)
        from ..results.analysis import to_jsonable
        return _record(task.case_id, "ok", wall_time_s=wall, hapamp_version=version, warnings=said,
                       summary=to_jsonable(res.summary))
    except Exception as e:  # noqa: BLE001 - every failure of a case is recorded, the batch goes on
        shutil.rmtree(staged, ignore_errors=True)
        return _record(task.case_id, "failed", error_kind=_error_kind(e), error=_one_line(f"{type(e).__name__}: {e}"),
                       traceback=traceback.format_exc(), wall_time_s=time.perf_counter() - t0,
                       hapamp_version=version)


def _run_noting_mujoco(api, task: CaseTask, staged: Path):
    """api.run, with the MujocoWarning of a case that completed despite a MuJoCo warning kept (one line each)
    for batch_case.json and the parent's one-line note, instead of Python's `sys:1: MujocoWarning` in the
    worker's stderr; other warnings are shown as usual."""
    from ..loop.mjlog import MujocoWarning

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        res = api.run(task.scenario, out=staged, engine=task.engine)
    said = []
    for w in caught:
        if issubclass(w.category, MujocoWarning):
            said.append(_one_line(w.message))
        else:
            warnings.warn_explicit(w.message, w.category, w.filename, w.lineno)
    return res, said


def _iso(t: float) -> str:
    return time.strftime("%Y-%m-%dT%H:%M:%S%z", time.localtime(t))


def _worker_init(parent_pid: int) -> None:
    """Local pool workers: leave Ctrl-C to the parent, die with it, and load the physics up front."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    if sys.platform.startswith("linux"):
        try:  # PR_SET_PDEATHSIG: SIGTERM when the parent dies, even by SIGKILL
            import ctypes
            ctypes.CDLL(None, use_errno=True).prctl(1, signal.SIGTERM)
        except Exception:  # noqa: BLE001
            pass
    if os.getppid() != parent_pid:  # the parent died before prctl took effect
        os._exit(1)
    try:  # warm up; a failure here shows in the first case's own record instead
        from .. import api  # noqa: F401
        from ..loop import fastloop  # noqa: F401
        from ..results import report  # noqa: F401
    except Exception:  # noqa: BLE001
        pass


# =========================================================================== executors
DoneCallback = Callable[[CaseTask, Dict[str, Any]], None]
Runner = Callable[[CaseTask], Dict[str, Any]]


def default_workers() -> int:
    """Cores this process may use (the CPU affinity mask where the OS has one)."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:
        return max(1, os.cpu_count() or 1)


def _exit_code(procs) -> Optional[int]:
    """The exit code of the worker that died: the pool terminates its other workers with SIGTERM, so prefer
    any other non-zero code."""
    for p in procs:  # a broken pool terminates all its workers; the dead one may not be reaped yet
        try:
            p.join(timeout=2)
        except Exception:  # noqa: BLE001
            pass
    # The pool's manager thread reaps the same processes: when its waitpid wins, ours sees ECHILD and reads
    # None until that thread has stored the code, so wait (briefly) for every code to be stored.
    deadline = time.monotonic() + 2.0
    while any(p.exitcode is None for p in procs) and time.monotonic() < deadline:
        time.sleep(0.01)
    codes = [p.exitcode for p in procs if p.exitcode not in (None, 0)]
    codes.sort(key=lambda c: c == -signal.SIGTERM)
    return codes[0] if codes else None


def _crashed(task: CaseTask, exitcode: Optional[int] = None) -> Dict[str, Any]:
    how = ""
    if exitcode is not None:
        how = f" (exit code {exitcode}"
        if exitcode < 0:
            try:
                how += f", {signal.Signals(-exitcode).name}"
            except ValueError:
                pass
        how += ")"
    return _record(task.case_id, "failed", error_kind="crashed",
                   error=f"the worker process running this case died{how}; a rerun retries it")


def _infra_error(task: CaseTask, exc: BaseException) -> Dict[str, Any]:
    return _record(task.case_id, "failed", error_kind="error", error=_one_line(f"{type(exc).__name__}: {exc}"),
                   traceback="".join(traceback.format_exception(type(exc), exc, exc.__traceback__)))


class _LocalPool:
    """A ProcessPoolExecutor that can be torn down hard (Ctrl-C, a broken pool)."""

    def __init__(self, n: int):
        import multiprocessing
        from concurrent.futures import ProcessPoolExecutor
        self.n = n
        self.ex = ProcessPoolExecutor(max_workers=n, mp_context=multiprocessing.get_context("spawn"),
                                      initializer=_worker_init, initargs=(os.getpid(),))
        self.known: Dict[int, Any] = {}  # every worker process seen: the pool forgets them once broken

    def processes(self):
        procs = list((getattr(self.ex, "_processes", None) or {}).values())
        for p in procs:
            self.known.setdefault(p.pid, p)
        return list(self.known.values())

    def submit(self, fn, arg):
        fut = self.ex.submit(fn, arg)
        self.processes()
        return fut

    def close(self, hard: bool) -> None:
        procs = self.processes()
        if not hard:
            self.ex.shutdown(wait=True)
            return
        self.ex.shutdown(wait=False, cancel_futures=True)
        for p in procs:
            try:
                if p.is_alive():
                    p.terminate()
            except Exception:  # noqa: BLE001
                pass
        for p in procs:
            try:
                p.join(5)
                if p.is_alive():
                    p.kill()
                    p.join(5)
            except Exception:  # noqa: BLE001
                pass


def _run_local(tasks: Iterable[CaseTask], workers: int, runner: Runner, done: DoneCallback) -> None:
    """Run tasks on a local process pool, at most `workers` in flight; isolate cases that kill a worker."""
    from concurrent.futures import FIRST_COMPLETED, wait
    from concurrent.futures.process import BrokenProcessPool

    source = iter(tasks)  # may be lazy: each case is resolved when the pool has room for it
    queue: deque = deque()

    def more() -> bool:
        if not queue:
            task = next(source, None)
            if task is not None:
                queue.append(task)
        return bool(queue)

    suspects: deque = deque()
    while more() or suspects:
        if suspects:  # one at a time, so the case that kills a worker is known for sure
            pool = _LocalPool(1)
            hard = True
            try:
                while suspects:
                    task = suspects[0]
                    fut = pool.submit(runner, task)
                    try:
                        rec = fut.result()
                    except BrokenProcessPool:
                        suspects.popleft()
                        done(task, _crashed(task, _exit_code(pool.processes())))
                        pool.close(hard=True)
                        pool = _LocalPool(1)
                        continue
                    except Exception as e:  # noqa: BLE001 - e.g. a task that does not pickle
                        rec = _infra_error(task, e)
                    suspects.popleft()
                    done(task, rec)
                hard = False
            finally:
                pool.close(hard=hard)
            continue

        queue.extend(itertools.islice(source, max(0, workers - len(queue))))  # no larger a pool than needed
        n = max(1, min(workers, len(queue)))
        pool = _LocalPool(n)
        inflight: Dict[Any, CaseTask] = {}
        broken = False
        hard = True
        try:
            while (inflight or more()) and not broken:
                while len(inflight) < n and more():
                    task = queue.popleft()
                    try:
                        inflight[pool.submit(runner, task)] = task
                    except BrokenProcessPool:
                        queue.appendleft(task)
                        broken = True
                        break
                if not inflight:
                    break
                finished, _ = wait(list(inflight), return_when=FIRST_COMPLETED)
                for fut in finished:
                    exc = fut.exception()
                    if isinstance(exc, BrokenProcessPool):
                        broken = True
                        continue
                    task = inflight.pop(fut)
                    done(task, fut.result() if exc is None else _infra_error(task, exc))
            if broken:
                wait(list(inflight), timeout=30)
                lost = []
                for fut, task in inflight.items():
                    if fut.done() and fut.exception() is None:
                        done(task, fut.result())
                    else:
                        lost.append(task)
                if len(lost) == 1:  # the only case in flight killed the worker
                    done(lost[0], _crashed(lost[0], _exit_code(pool.processes())))
                else:
                    suspects.extend(lost)
                inflight.clear()
            else:
                hard = False
        finally:
            pool.close(hard=hard)


def _dask_client(address: str):
    try:
        import distributed
    except ImportError:
        raise BatchUsageError("--scheduler needs Dask distributed: pip install 'hapamp-sim[dask]'") from None
    kw: Dict[str, Any] = {"timeout": f"{CONNECT_TIMEOUT_S}s", "set_as_default": False}
    if "://" not in address and address.endswith(".json"):
        if not Path(address).is_file():
            raise BatchUsageError(f"--scheduler {address}: no such scheduler file")
        kw["scheduler_file"] = address
        target = None
    else:
        target = address
    try:
        return distributed.Client(target, **kw) if target else distributed.Client(**kw)
    except (OSError, TimeoutError, ValueError) as e:
        raise BatchUsageError(f"--scheduler {address}: cannot connect: {_one_line(e)}") from None


def _run_dask(tasks: Iterable[CaseTask], client, address: str, runner: Runner, done: DoneCallback,
              note: Callable[[str], None]) -> None:
    """Run tasks on an existing Dask distributed cluster through a connected client (closed by the caller)."""
    import uuid

    import distributed

    futures: Dict[Any, CaseTask] = {}
    try:
        info = client.scheduler_info()
        workers = info.get("workers", {})
        threads = sorted({w.get("nthreads", 1) for w in workers.values()})
        note(f"dask: {len(workers)} worker(s) at {address}" + ("" if workers else
                                                             "; the cases wait for workers to join"))
        if any(t > 1 for t in threads):
            note("dask: workers run several threads, but a worker process runs one case at a time; for full "
                 "speed start the workers with --nthreads 1 --nworkers N (one process per core)")
        batch_tag = uuid.uuid4().hex[:8]
        # A bounded window of submitted cases, so a lazy sweep is resolved as the workers take it
        # (not all at once before the first result); DASK_WINDOW per worker thread keeps them busy.
        window = max(DASK_WINDOW, DASK_WINDOW * sum(w.get("nthreads", 1) for w in workers.values()))
        source = iter(tasks)
        pending = distributed.as_completed(loop=client.loop)

        def submit_next() -> bool:
            task = next(source, None)
            if task is None:
                return False
            fut = client.submit(runner, task, key=f"hapamp-case-{task.case_id}-{batch_tag}", pure=False)
            futures[fut] = task
            pending.add(fut)
            return True

        while len(futures) < window and submit_next():
            pass
        for fut in pending:
            task = futures.pop(fut)
            try:
                rec = fut.result()
            except distributed.KilledWorker as e:
                rec = _crashed(task)
                rec["error"] += f" ({_one_line(e)})"
            except Exception as e:  # noqa: BLE001 - a worker without hapamp_sim, a lost scheduler ...
                rec = _infra_error(task, e)
            done(task, rec)
            submit_next()
    except BaseException:
        try:
            client.cancel(list(futures), force=True)
        except Exception:  # noqa: BLE001
            pass
        raise


# =========================================================================== progress
class _Progress:
    """A tqdm bar on a terminal, plain lines otherwise (counts, failures, ETA), or nothing."""

    def __init__(self, total: int, mode: str, stream=None):
        self.stream = stream or sys.stderr
        if mode == "auto":
            mode = "bar" if _isatty(self.stream) and _have_tqdm() else "lines"
        if mode == "bar" and not _have_tqdm():
            mode = "lines"
        self.mode = mode
        self.total = total
        self.n = self.ok = self.failed = self.n_instant = 0
        self.t0 = time.monotonic()
        self.bar = None
        if mode == "bar" and total:
            from tqdm import tqdm
            self.bar = tqdm(total=total, unit="case", file=self.stream, dynamic_ncols=True, smoothing=0.1)

    def set_total(self, total: int) -> None:
        """A lazily expanded sweep learns of complete and duplicate cases as it goes."""
        if total != self.total:
            self.total = total
            if self.bar is not None:
                self.bar.total = total
                self.bar.refresh()

    def note(self, text: str) -> None:
        if self.mode == "none":
            return
        if self.bar is not None:
            self.bar.write(text, file=self.stream)
        else:
            print(text, file=self.stream, flush=True)

    def update(self, case: Case, rec: Dict[str, Any], label: str) -> None:
        self.n += 1
        if rec.get("error_kind") == "invalid":  # found at expansion, no time spent: not part of the rate
            self.n_instant += 1
        if rec["status"] == "ok":
            self.ok += 1
        else:
            self.failed += 1
        if self.mode == "none":
            return
        if self.bar is not None:
            if rec["status"] != "ok":
                self.bar.write(f"failed {case.id} {label}: {rec['error_kind']}: {rec['error']}", file=self.stream)
            self.bar.set_postfix_str(f"{self.ok} ok, {self.failed} failed", refresh=False)
            self.bar.update(1)
            return
        left = self.total - self.n
        elapsed = time.monotonic() - self.t0
        ran = self.n - self.n_instant
        eta = _hms(elapsed / ran * left) if ran else "?"
        wall = rec.get("wall_time_s")
        took = f"{wall:.1f} s" if isinstance(wall, (int, float)) else "-"
        width = len(str(self.total))
        line = (f"[{self.n:>{width}}/{self.total}] {rec['status']:<6s} {case.id}  {label}  {took}  | "
                f"{self.ok} ok, {self.failed} failed, {left} left, ETA {eta}")
        if rec["status"] != "ok":
            line += f"\n    {rec['error_kind']}: {rec['error']}"
        print(line, file=self.stream, flush=True)

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()
            self.bar = None


def _isatty(stream) -> bool:
    try:
        return bool(stream.isatty())
    except (AttributeError, ValueError):
        return False


def _have_tqdm() -> bool:
    try:
        import tqdm  # noqa: F401
        return True
    except ImportError:
        return False


def _hms(seconds: float) -> str:
    s = int(round(seconds))
    return f"{s // 3600}:{s % 3600 // 60:02d}:{s % 60:02d}"


# =========================================================================== results
def _write_atomic(path: Path, data: Union[str, bytes, Callable[[Path], None]]) -> None:
    from ..results.runfolder import write_atomic

    write_atomic(path, data)


def _csv_value(v: Any) -> Any:
    if v is None:
        return ""
    if isinstance(v, float):
        return repr(v) if math.isfinite(v) else ""
    if isinstance(v, bool):
        return "true" if v else "false"
    return v


@dataclass
class BatchResult:
    """What `run_batch` did: the folder, one row per case (the results.csv rows), counts, exit status."""

    out_dir: Optional[Path]
    rows: List[Dict[str, Any]]
    counts: Dict[str, int]
    swept_keys: List[str]
    figure: Optional[Path] = None
    notes: List[str] = field(default_factory=list)

    @property
    def exit_code(self) -> int:
        return 1 if self.counts.get("failed", 0) or self.counts.get("pending", 0) else 0


class _Table:
    """The rows of results.csv, one per distinct case id, in expansion order."""

    def __init__(self, sweep: Sweep, cases: List[Case], out: Path):
        self.sweep = sweep
        self.cases = cases
        self.out = out
        self.keys = sweep.swept_keys
        self.rows: Dict[str, Dict[str, Any]] = {}
        for c in cases:
            self.add(c)
        self._summary_cols: List[str] = []
        self._last_write = 0.0
        self.unexpanded = 0  # grid cases not expanded yet (an interrupted lazy sweep), duplicates included

    def add(self, c: Case) -> None:
        """A pending row for a case (expansion order: cases are added as they are expanded)."""
        row = {"case": c.id, "status": "pending", "error_kind": None, "error": None, "wall_time_s": None,
               "resumed": False, "origin": c.origin, "folder": None, "host": None}
        for k in self.keys:  # an invalid case: the value given, else the base file's (None if neither)
            row[k] = c.scenario[k] if c.scenario is not None else \
                c.overrides.get(k, self.sweep._base_items.get(k, (None, ""))[0])
        self.rows[c.id] = row

    def set(self, case_id: str, rec: Dict[str, Any], resumed: bool = False) -> None:
        from ..results.analysis import flatten
        row = self.rows[case_id]
        row.update(status=rec["status"], error_kind=rec.get("error_kind"), error=rec.get("error"),
                   wall_time_s=rec.get("wall_time_s"), resumed=resumed, host=rec.get("host"),
                   folder=f"{CASES}/{case_id}" if rec["status"] == "ok" else None)
        summary = rec.get("summary")
        if summary:
            flat = flatten(summary)
            for k, v in flat.items():
                col = k if k not in RESULT_COLUMNS and k not in self.keys else f"summary.{k}"
                if col not in self._summary_cols:
                    self._summary_cols.append(col)
                row[col] = v

    def columns(self) -> List[str]:
        return list(RESULT_COLUMNS) + self.keys + self._summary_cols

    def as_rows(self) -> List[Dict[str, Any]]:
        cols = self.columns()
        return [{c: row.get(c) for c in cols} for row in self.rows.values()]

    def counts(self) -> Dict[str, int]:
        rows = list(self.rows.values())
        return {"cases": len(rows), "ok": sum(r["status"] == "ok" for r in rows),
                "failed": sum(r["status"] == "failed" for r in rows),
                "pending": sum(r["status"] == "pending" for r in rows) + self.unexpanded,
                "resumed": sum(bool(r["resumed"]) for r in rows)}

    def write(self, force: bool = True) -> None:
        now = time.monotonic()
        if not force and now - self._last_write < _RESULTS_EVERY_S:
            return
        self._last_write = now
        from ..results.analysis import to_jsonable
        cols = self.columns()
        rows = self.as_rows()
        buf = io.StringIO()
        w = csv.DictWriter(buf, fieldnames=cols, lineterminator="\n")
        w.writeheader()
        for r in rows:
            w.writerow({k: _csv_value(v) for k, v in r.items()})
        _write_atomic(self.out / "results.csv", buf.getvalue())
        doc = {"sweep": {"file": self.sweep.file, "name": self.sweep.name, "description": self.sweep.description,
                         "base": str(self.sweep.base)},
               "swept_keys": self.keys, "counts": self.counts(), "columns": cols, "cases": rows}
        _write_atomic(self.out / "results.json",
                      json.dumps(to_jsonable(doc), indent=1, allow_nan=False) + "\n")


# =========================================================================== the sweep figure
def _is_number(v: Any) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def sweep_figure(rows: Sequence[Dict[str, Any]], swept_keys: Sequence[str], path, title: str = "") -> Optional[Path]:
    """Each summary metric with a batch rank (rows of panels) against each swept key (columns), written to path.

    The metrics, their order, axis labels and dashed targets are the registry's (hapamp_sim.results.metrics).

    A column's points that share the values of the other swept keys are joined by a line (one
    line per combination, legend when there are few). Failed cases are red crosses on the x
    axis. Numeric keys spanning a factor of 50 or more get a log axis; others (choices,
    booleans) are categorical. Returns None when there is no swept key.
    """
    if not swept_keys:
        return None
    swept_keys = _independent_keys(rows, swept_keys)
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    ok = [r for r in rows if r.get("status") == "ok"]
    bad = [r for r in rows if r.get("status") == "failed"]
    from ..results.metrics import batch_panels
    panels = batch_panels()
    targets = {m.key: m.target for m in panels}
    # a batch_nonzero metric (contact_lost_fraction) only where some case has it non-zero (0 when healthy)
    metrics = [(m.key, m.axis_label) for m in panels
               if any(_is_number(r.get(m.key)) and (not m.batch_nonzero or r.get(m.key)) for r in ok)]
    metrics = metrics or [(m.key, m.axis_label) for m in panels[:1]]
    nr, nc = len(metrics), len(swept_keys)
    fig = Figure(figsize=(3.6 * nc + 0.9, 2.0 * nr + 1.0), dpi=100)
    FigureCanvasAgg(fig)
    axes = fig.subplots(nr, nc, squeeze=False, sharex="col")
    for j, key in enumerate(swept_keys):
        values = [r.get(key) for r in rows]
        numeric = all(_is_number(v) for v in values if v is not None) and any(v is not None for v in values)
        if numeric:
            xs_all = [float(v) for v in values if v is not None]
            log = min(xs_all) > 0 and max(xs_all) / min(xs_all) >= 50
            cats = None
        else:
            cats = []
            for v in values:
                if str(v) not in cats:
                    cats.append(str(v))
            log = False

        def xpos(v):
            if v is None:
                return None
            return float(v) if cats is None else float(cats.index(str(v)))

        # Lines join the points that share the values of the other swept keys (those that vary).
        others = [k for k in swept_keys if k != key and len({str(_fmt(r.get(k))) for r in ok}) > 1]
        groups: Dict[tuple, List[Dict[str, Any]]] = {}
        for r in ok:
            groups.setdefault(tuple(str(_fmt(r.get(k))) for k in others), []).append(r)
        legend = 1 < len(groups) <= 6
        leaves = [k.rsplit(".", 1)[-1] for k in others]
        short = [leaf if leaves.count(leaf) == 1 else k for k, leaf in zip(others, leaves)]
        for i, (metric, label) in enumerate(metrics):
            ax = axes[i][j]
            for g, (gkey, grows) in enumerate(groups.items()):
                pts = sorted((xpos(r.get(key)), r.get(metric)) for r in grows
                             if xpos(r.get(key)) is not None and _is_number(r.get(metric))
                             and math.isfinite(r.get(metric)))
                if not pts:
                    continue
                name = ", ".join(f"{k}={v}" for k, v in zip(short, gkey)) if others else None
                ax.plot([p[0] for p in pts], [p[1] for p in pts], "o-", color=_COLORS[g % len(_COLORS)], ms=4, lw=1.2,
                        label=name if (legend and i == 0) else None)
                tkey = targets.get(metric)
                if tkey:
                    tp = sorted((xpos(r.get(key)), r.get(tkey)) for r in grows
                                if xpos(r.get(key)) is not None and _is_number(r.get(tkey))
                                and math.isfinite(r.get(tkey)))
                    if tp:
                        ax.plot([p[0] for p in tp], [p[1] for p in tp], "--", color=_COLORS[g % len(_COLORS)],
                                lw=0.8, alpha=0.6)
            fx = [xpos(r.get(key)) for r in bad if xpos(r.get(key)) is not None]
            if fx:
                ax.plot(fx, [0.0] * len(fx), "x", color="red", ms=7, mew=1.5, transform=ax.get_xaxis_transform(),
                        clip_on=False, label="failed" if i == 0 else None)
            if log:
                ax.set_xscale("log")
            elif cats is None:
                ax.ticklabel_format(axis="x", useOffset=False)
            ax.ticklabel_format(axis="y", useOffset=False)
            if cats is not None:
                ax.set_xticks(range(len(cats)))
                ax.set_xticklabels(cats, rotation=20 if max(len(c) for c in cats) > 6 else 0)
                ax.set_xlim(-0.5, len(cats) - 0.5)
            lo, hi = ax.get_ylim()
            floor = 0.01 * max(abs(lo), abs(hi))  # a flat metric reads flat, not as a trend in the 5th digit
            if not log and hi - lo < floor:
                mid = 0.5 * (lo + hi)
                ax.set_ylim(mid - floor / 2, mid + floor / 2)
            if j == 0:
                ax.set_ylabel(label, fontsize=8)
            if i == nr - 1:
                ax.set_xlabel(key)
            ax.tick_params(labelsize=7)
            ax.grid(True, alpha=0.3)
        handles, labels = axes[0][j].get_legend_handles_labels()
        if labels:
            axes[0][j].legend(fontsize=6, loc="best", framealpha=0.6)
    fig.suptitle((title or "sweep") + "   (dashed: target; red x: failed case)", fontsize=10)
    fig.subplots_adjust(left=0.09 if nc > 1 else 0.2, right=0.98, bottom=0.9 / (2.0 * nr + 1.0),
                        top=1 - 0.45 / (2.0 * nr + 1.0), wspace=0.3, hspace=0.15)
    path = Path(path)
    _write_atomic(path, lambda tmp: fig.savefig(tmp, format="png"))
    return path


def _independent_keys(rows: Sequence[Dict[str, Any]], keys: Sequence[str]) -> List[str]:
    """keys without those that move one-to-one with an earlier one (paired values: one column each pair)."""
    kept: List[str] = []
    for k in keys:
        vk = [str(_fmt(r.get(k))) for r in rows]
        for j in kept:
            vj = [str(_fmt(r.get(j))) for r in rows]
            pairs = set(zip(vj, vk))
            if len(pairs) == len(set(vj)) == len(set(vk)):
                break
        else:
            kept.append(k)
    return kept


_COLORS = ("C0", "C1", "C2", "C4", "C5", "C6", "C8", "C9", "C7")  # no red: red crosses are failed cases


def _fmt(v: Any) -> Any:
    return f"{v:.6g}" if isinstance(v, float) else v


# =========================================================================== the batch
def _prepare_out(out: Path, sweep_name: Optional[str] = None, replace: bool = False) -> None:
    """Refuse an --out that exists and is neither empty nor a batch folder of ours (its marker: JSON naming this
    package, or the format-1 marker of earlier versions), or that is the batch folder of a different sweep
    unless `replace` (exit 2, nothing touched). A folder holding only the lock file counts as empty (a batch
    stopped before it wrote anything)."""
    if out.exists() or out.is_symlink():
        if out.is_symlink() or not out.is_dir():
            raise BatchUsageError(f"{out}: --out exists and is not a folder")
        names = {p.name for p in out.iterdir()}
        if not names - {LOCK}:
            return
        if MARKER not in names:
            raise BatchUsageError(f"{out}: --out folder is not empty and is not a batch folder (no {MARKER}); "
                                  "choose another --out or empty it")
        doc = _read_marker(out)
        if doc is None:
            raise BatchUsageError(f"{out}: --out folder is not empty and its {MARKER} is not a hapamp-sim batch "
                                  "marker; choose another --out or empty it")
        if sweep_name is not None and not replace:
            other = _marker_sweep(out, doc)
            if other is None:
                raise BatchUsageError(f"{out}: --out is a batch folder whose sweep cannot be told (no name in its "
                                      f"{MARKER}, sweep.yaml or results.json); choose another --out, or add "
                                      "--replace to remove that batch's results")
            if other != sweep_name:
                raise BatchUsageError(f"{out}: --out is the batch folder of sweep {other!r}, not {sweep_name!r}; "
                                      "choose another --out, or add --replace to remove that batch's results")


def _marker_text(sweep_name: str) -> str:
    from ..results.runfolder import marker_text
    return marker_text(sweep=sweep_name)


def _read_marker(out: Path) -> Optional[Dict[str, Any]]:
    """The batch marker's content when it is one of ours: the run marker's rule (runfolder.read_marker), or the
    {"format": 1} marker earlier versions wrote; None for anything else (an empty file, a link, foreign JSON)."""
    from ..results.runfolder import PACKAGE, read_marker_doc
    doc = read_marker_doc(out / MARKER)
    if doc is None:
        return None
    if doc.get("package") == PACKAGE:
        return doc
    return doc if doc.get("format") == 1 and set(doc) <= {"format", "sweep"} else None


def _marker_sweep(out: Path, doc: Optional[Dict[str, Any]] = None) -> Optional[str]:
    """The sweep a batch folder belongs to: its marker's name, else (a format-1 marker without one) the name in
    its results.json or sweep.yaml; None when none of them tells."""
    doc = _read_marker(out) if doc is None else doc
    name = doc.get("sweep") if isinstance(doc, dict) else None
    if isinstance(name, str):
        return name
    try:
        res = json.loads((out / "results.json").read_text(encoding="utf-8"))
        name = res["sweep"]["name"]
        if isinstance(name, str):
            return name
    except Exception:  # noqa: BLE001 - absent or not ours: try the next
        pass
    try:
        p = out / "sweep.yaml"
        if p.stat().st_size <= 1 << 20:
            import yaml
            name = yaml.safe_load(p.read_text(encoding="utf-8")).get("name")
            if isinstance(name, str):
                return name
    except Exception:  # noqa: BLE001
        pass
    return None


#: What the batch runner writes at the top of DIR (besides cases/, failed/ and the lock).
_BATCH_FILES = ("results.csv", "results.json", "sweep.png", "sweep.yaml")


def _is_case_id(name: str) -> bool:
    """A case id as sweep.case_id makes it: ID_LENGTH lower-case hex digits."""
    return len(name) == ID_LENGTH and all(c in "0123456789abcdef" for c in name)


def _is_case_folder(folder: Path) -> bool:
    """A DIR/cases/<id> folder as run_case leaves it: a run folder's files and batch_case.json, nothing else."""
    from ..results.runfolder import FIGURE_FILES, FIGURES, RUN_FILES

    if not _is_case_id(folder.name) or folder.is_symlink() or not folder.is_dir():
        return False
    names = {p.name for p in folder.iterdir()}
    if not names <= RUN_FILES | {FIGURES, CASE_META} or CASE_META not in names:  # not a `hapamp run --out` of the user's
        return False
    figures = folder / FIGURES
    return FIGURES not in names or (figures.is_dir() and not figures.is_symlink()
                                    and {p.name for p in figures.iterdir()} <= FIGURE_FILES)


def _remove_batch(out: Path) -> List[str]:
    """--replace: delete what an earlier batch wrote in `out` and only that; returns what was kept."""
    kept: List[str] = []
    shutil.rmtree(out / STAGING, ignore_errors=True)
    for name in _BATCH_FILES:
        p = out / name
        if p.is_file() or p.is_symlink():
            p.unlink()
    for sub, ours in ((CASES, _is_case_folder),
                      (FAILED, lambda p: p.suffix == ".json" and _is_case_id(p.stem) and p.is_file() and not p.is_symlink())):
        folder = out / sub
        if folder.is_symlink() or not folder.is_dir():
            continue
        for p in sorted(folder.iterdir()):
            if ours(p):
                shutil.rmtree(p) if p.is_dir() else p.unlink()
            else:
                kept.append(f"{sub}/{p.name}")
    return kept


class _Lock:
    """An exclusive lock on DIR for the duration of a batch (POSIX flock; released if the process dies)."""

    def __init__(self, out: Path):
        self.f = open(out / LOCK, "a+")
        try:
            import fcntl
        except ImportError:  # pragma: no cover - Windows: no lock
            return
        try:
            fcntl.flock(self.f.fileno(), fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            self.f.close()
            raise BatchUsageError(f"{out}: another hapamp batch is running on this folder") from None

    def release(self) -> None:
        self.f.close()


def _clear_staging(out: Path) -> None:
    staging = out / STAGING
    if staging.exists():
        shutil.rmtree(staging, ignore_errors=True)
    # write_run's own temporary folders, should a case ever be written next to cases/ directly
    for p in (out / CASES).glob(".*.tmp-*") if (out / CASES).is_dir() else ():
        shutil.rmtree(p, ignore_errors=True)


def _resumed_record(folder: Path) -> Dict[str, Any]:
    summary = json.loads((folder / "summary.json").read_text())
    meta: Dict[str, Any] = {}
    try:
        meta = json.loads((folder / CASE_META).read_text())
    except (OSError, ValueError):
        pass
    return _record(folder.name, "ok", wall_time_s=meta.get("wall_time_s"), host=meta.get("host"), summary=summary)


def _failed_doc(case: Case, rec: Dict[str, Any], sweep: Sweep) -> Dict[str, Any]:
    return {"case": case.id, "sweep": sweep.file, "origin": case.origin, "overrides": case.overrides,
            "error_kind": rec.get("error_kind"), "error": rec.get("error"), "traceback": rec.get("traceback"),
            "host": rec.get("host"), "pid": rec.get("pid"), "time": _iso(time.time())}


def run_batch(sweep: Union[str, Path, Sweep], out: Union[str, Path, None], workers: Optional[int] = None,
              scheduler: Optional[str] = None, engine: str = "auto", progress: str = "auto",
              dry_run: bool = False, runner: Runner = run_case, stream=None, replace: bool = False,
              overlays=()) -> BatchResult:
    """Run every case of a sweep file into `out`; see the module docstring.

    sweep: a sweep file path or a loaded Sweep. workers: local pool size (default: the
    available cores); scheduler: a Dask scheduler address (tcp://HOST:PORT) or scheduler
    JSON file instead of the local pool. progress: "auto" (a bar on a terminal, lines
    otherwise), "bar", "lines" or "none". dry_run: expand and report, run and write
    nothing. runner: the per-case function (picklable; default run_case). replace: an --out that
    holds an earlier batch (of any sweep) is started afresh: what that batch wrote is deleted, nothing
    else; without it the batch folder of a different sweep is refused. overlays: overlay
    files applied to the sweep's base (`--overlay`, sweep.load_sweep).

    Raises ScenarioError for a bad sweep file and BatchUsageError for bad arguments, both
    before anything is written; KeyboardInterrupt after writing the results so far.
    """
    stream = stream or sys.stderr
    sw = sweep if isinstance(sweep, Sweep) else load_sweep(sweep, overlays)
    if workers is not None and workers < 1:
        raise BatchUsageError(f"--workers must be >= 1, got {workers}")
    if scheduler is not None and workers is not None:
        raise BatchUsageError("--workers sets the local pool; with --scheduler the cluster's workers run the cases")
    if scheduler is not None and not scheduler.strip():
        raise BatchUsageError("--scheduler needs an address such as tcp://127.0.0.1:8786")
    if engine not in ("auto", "compiled", "reference"):
        raise BatchUsageError(f"--engine must be auto, compiled or reference, got {engine!r}")

    if sw.n_cases > CASE_WARN:
        print(f"warning: sweep {sw.name} has {sw.n_cases} cases (more than {CASE_WARN}); they are expanded "
              "one at a time as they run", file=stream, flush=True)
    cases = _Distinct(sw)
    notes: List[str] = []

    out_path = Path(out).absolute() if out is not None else None
    if dry_run:
        return _dry_run(sw, cases, out_path, notes, stream)
    if out_path is None:
        raise BatchUsageError("--out DIR is required")
    _prepare_out(out_path, sw.name, replace)
    # Everything the parent imports while cases finish, imported now, before anything is written, with signals
    # held (the CLI's handlers are already installed): a signal must never land inside an import (a
    # half-imported numpy cannot be imported again in this process); one that arrives meanwhile stops the
    # batch here, with nothing written.
    with interrupts.deferred():
        import concurrent.futures.process  # noqa: F401
        import multiprocessing  # noqa: F401

        from ..results import analysis  # noqa: F401  (numpy)
    # The first PRESCAN distinct cases are resolved now: a sweep that small is summed up exactly
    # before it starts (as many complete, as many to run); a larger one goes on lazily.
    ucases = list(itertools.islice(cases, PRESCAN + 1))
    if cases.done and cases.dupes:
        notes.append(cases.dupes_note())
    client = None
    if scheduler and (not cases.done or any(c.valid and not (out_path / CASES / c.id / "summary.json").is_file()
                                            for c in ucases)):
        client = _dask_client(scheduler)  # before anything is written: an unreachable scheduler writes nothing
    try:
        out_path.mkdir(parents=True, exist_ok=True)
        lock = _Lock(out_path)
    except BaseException:
        if client is not None:
            client.close()
        raise
    try:
        with interrupts.handled():  # SIGTERM (a batch job's time limit) stops like Ctrl-C, results so far written
            if replace and _read_marker(out_path) is not None:
                kept = _remove_batch(out_path)
                if kept:
                    notes.append(f"--replace kept what the batch runner did not write: {', '.join(kept[:5])}"
                                 + (" ..." if len(kept) > 5 else ""))
            _write_atomic(out_path / MARKER, _marker_text(sw.name))
            _write_atomic(out_path / "sweep.yaml", sw.text)
            for sub in (CASES, FAILED):
                (out_path / sub).mkdir(exist_ok=True)
            _clear_staging(out_path)
            return _execute(sw, ucases, cases, out_path, workers, scheduler, client, engine, progress, runner,
                            notes, stream)
    finally:
        if client is not None:
            client.close()
        try:
            with interrupts.deferred():  # a second Ctrl-C does not cut the cleanup short
                shutil.rmtree(out_path / STAGING, ignore_errors=True)
        finally:
            lock.release()


class _Distinct:
    """The sweep's cases in expansion order, each distinct case id once, resolved as they are taken."""

    def __init__(self, sw: Sweep):
        self._it = iter_cases(sw)
        self._seen: set = set()
        self.dupes = 0
        self.taken = 0  # cases expanded so far, duplicates included
        self.n_cases = sw.n_cases
        self.done = False  # every case has been taken

    def __iter__(self):
        return self

    def __next__(self) -> Case:
        for c in self._it:
            self.taken += 1
            key = int(c.id, 16)  # 48 bits: a small int per case, not a string, for a 10^6-case grid
            if key in self._seen:
                self.dupes += 1
                continue
            self._seen.add(key)
            return c
        self.done = True
        raise StopIteration

    def dupes_note(self) -> str:
        return f"{self.dupes} case(s) resolve to the same scenario as an earlier one and run once"


def _dry_run(sw: Sweep, cases: "_Distinct", out: Optional[Path], notes, stream) -> BatchResult:
    # A sweep of up to PRESCAN distinct cases is counted exactly (duplicates out); a larger one is
    # printed case by case as it resolves, its header giving the grid's shape.
    keys = sw.swept_keys
    rows = []
    first = list(itertools.islice(cases, PRESCAN + 1))
    count = f"{len(first)} case(s)" if cases.done else f"{sw.n_cases} case(s) (duplicates not yet known)"
    print(f"sweep {sw.name}: {count} from {sw.base}", file=sys.stdout, flush=True)
    for c in itertools.chain(first, cases):
        if not c.valid:
            status = "invalid"
        elif out is not None and (out / CASES / c.id / "summary.json").is_file():
            status = "done"
        else:
            status = "to run"
        r = {"case": c.id, "status": status, "origin": c.origin, "label": c.label(keys), "error": c.error}
        rows.append(r)
        print(f"  {r['case']}  {r['status']:<7s} {r['label']}", file=sys.stdout)
        if r["error"]:
            print(f"      {r['error']}", file=sys.stdout)
    if cases.dupes:
        notes.append(cases.dupes_note())
    for n in notes:
        print(f"note: {n}", file=sys.stdout)
    counts = {"cases": len(rows), "ok": 0, "failed": sum(r["status"] == "invalid" for r in rows), "pending": 0,
              "resumed": sum(r["status"] == "done" for r in rows)}
    return BatchResult(out, rows, counts, keys, notes=notes)


def _execute(sw: Sweep, ucases: List[Case], rest: "_Distinct", out: Path, workers, scheduler, client, engine,
             progress_mode, runner, notes, stream) -> BatchResult:
    """Run the cases: ucases (resolved already), then the rest of the sweep as the workers take them."""
    table = _Table(sw, ucases, out)
    by_id = {c.id: c for c in ucases}  # cases not finished yet
    keys = sw.swept_keys
    failed_dir = out / FAILED

    todo: List[CaseTask] = []
    for c in ucases:
        folder = out / CASES / c.id
        if c.valid and (folder / "summary.json").is_file():
            table.set(c.id, _resumed_record(folder), resumed=True)
            stale = failed_dir / f"{c.id}.json"
            if stale.exists():
                stale.unlink()
        elif c.valid:
            todo.append(CaseTask(c.id, c.scenario, str(out), engine))

    lazy = not rest.done
    n_resumed = table.counts()["resumed"]
    prog = _Progress(sw.n_cases - n_resumed - rest.dupes if lazy else len(todo) + sum(not c.valid for c in ucases),
                     progress_mode, stream)
    for n in notes:
        prog.note(f"note: {n}")
    if lazy:
        where = f"dask scheduler {scheduler}" if scheduler else f"{workers or default_workers()} local worker(s)"
        prog.note(f"batch {sw.name}: {sw.n_cases} case(s), {n_resumed} already complete of the first "
                  f"{len(ucases)}, the rest resolved as they run on {where}")
    else:
        where = f"dask scheduler {scheduler}" if scheduler else \
            f"{min(workers or default_workers(), max(1, len(todo)))} local worker(s)"
        prog.note(f"batch {sw.name}: {len(ucases)} case(s), {n_resumed} already complete, {len(todo)} to run on "
                  f"{where}")
    version = _package_version()
    warned = []

    def done(task_or_case, rec: Dict[str, Any]) -> None:
        with interrupts.deferred():  # a signal waits until this case is recorded (no half-done bookkeeping)
            _done(rec)

    def _done(rec: Dict[str, Any]) -> None:
        cid = rec["case"]
        case = by_id.pop(cid) if lazy else by_id[cid]
        if rec["status"] == "ok" and not (out / CASES / cid / "summary.json").is_file():
            rec = _record(cid, "failed", error_kind="error", host=rec.get("host"), pid=rec.get("pid"),
                          error=f"the worker on {rec.get('host')} reported success but {out / CASES / cid} is not "
                                "there; with --scheduler, --out must be on a file system shared with the workers")
        wv = rec.get("hapamp_version")
        if wv and wv != version and not warned:
            warned.append(wv)
            prog.note(f"warning: a worker runs hapamp-sim {wv}, this process {version}")
        for w in rec.get("warnings") or ():  # a case that completed despite a MuJoCo warning: one line each
            prog.note(f"warning: case {cid}: {w}")
        if rec["status"] == "ok":
            stale = failed_dir / f"{cid}.json"
            if stale.exists():
                stale.unlink()
        else:
            _write_atomic(failed_dir / f"{cid}.json", json.dumps(_failed_doc(case, rec, sw), indent=2, default=str)
                          + "\n")
        table.set(cid, rec)
        prog.update(case, rec, case.label())
        table.write(force=False)

    def tasks():
        """todo, then the cases not resolved yet, each as a worker takes it (invalid and complete ones
        are recorded on the way, no worker needed)."""
        yield from todo
        resumed = n_resumed
        for c in rest:
            table.add(c)
            by_id[c.id] = c
            folder = out / CASES / c.id
            if c.valid and (folder / "summary.json").is_file():
                table.set(c.id, _resumed_record(folder), resumed=True)
                by_id.pop(c.id)
                resumed += 1
                stale = failed_dir / f"{c.id}.json"
                if stale.exists():
                    stale.unlink()
            prog.set_total(sw.n_cases - resumed - rest.dupes)
            if c.valid and c.id in by_id:
                yield CaseTask(c.id, c.scenario, str(out), engine)
            elif not c.valid:
                done(c, _record(c.id, "failed", error_kind="invalid", error=c.error, host=None, pid=None))

    interrupted: Optional[BaseException] = None
    try:
        for c in ucases:  # invalid after expansion: recorded first, no worker needed
            if not c.valid:
                done(c, _record(c.id, "failed", error_kind="invalid", error=c.error, host=None, pid=None))
        if todo or lazy:
            if scheduler:
                _run_dask(tasks(), client if client is not None else _dask_client(scheduler), scheduler, runner,
                          done, prog.note)
            else:
                _run_local(tasks(), workers or default_workers(), runner, done)
        if lazy and rest.dupes:
            notes.append(rest.dupes_note())
            prog.note(f"note: {rest.dupes_note()}")
    except KeyboardInterrupt as e:  # Ctrl-C or SIGTERM (hapamp_sim.interrupts.Interrupted)
        interrupted = e
        raise
    finally:
        with interrupts.deferred():  # a second signal waits until the results so far are written
            prog.close()
            table.unexpanded = rest.n_cases - rest.taken  # not expanded yet (a lazy sweep cut short)
            table.write(force=True)
            counts = table.counts()
            figure = None
            try:
                figure = sweep_figure(table.as_rows(), keys, out / "sweep.png",
                                      title=f"{sw.name}: {counts['ok']} ok, {counts['failed']} failed"
                                            + (f", {'at most ' * bool(table.unexpanded)}{counts['pending']} not run"
                                               if counts["pending"] else ""))
            except Exception as e:  # noqa: BLE001 - a figure problem must not hide the results
                print(f"warning: sweep.png not written: {type(e).__name__}: {_one_line(e)}", file=stream)
            if interrupted is not None:
                how = f" ({interrupted.name})" if isinstance(interrupted, interrupts.Interrupted) else ""
                left = f"at most {counts['pending']} not run (duplicates not yet known)" if table.unexpanded else \
                    f"{counts['pending']} not run"
                print(f"interrupted{how}: {counts['ok']} ok, {counts['failed']} failed, {left}; "
                      f"rerun the same command to resume", file=stream)
                interrupted.reported = True
    return BatchResult(out, table.as_rows(), counts, keys, figure=figure, notes=notes)


# =========================================================================== command line
def add_arguments(p: argparse.ArgumentParser) -> argparse.ArgumentParser:
    """The arguments of `hapamp batch` (shared by hapamp_sim.cli and `python -m hapamp_sim.batch`)."""
    p.add_argument("sweep", metavar="SWEEP.yaml", help="sweep file (base, set, grid, cases; see scenarios/README.md)")
    p.add_argument("--out", metavar="DIR", help="batch folder: new, empty, or a previous batch folder (resumed); "
                                                "required unless --dry-run")
    p.add_argument("--workers", type=int, metavar="N",
                   help="local worker processes (default: one per available core)")
    p.add_argument("--scheduler", metavar="ADDRESS",
                   help="run on a Dask distributed cluster: tcp://HOST:PORT or a scheduler JSON file "
                        "(needs the [dask] extra; --out must be on a file system the workers share)")
    p.add_argument("--engine", choices=("auto", "compiled", "reference"), default="auto",
                   help="closed loop of every case (as for hapamp run)")
    p.add_argument("--progress", choices=("auto", "bar", "lines", "none"), default="auto",
                   help="progress display on stderr: a bar on a terminal, plain lines otherwise (auto)")
    p.add_argument("--replace", action="store_true",
                   help="--out holds an earlier batch (e.g. of another sweep): delete what that batch wrote "
                        "(cases/, failed/, results, sweep.yaml/png; nothing else) and start afresh")
    p.add_argument("--overlay", action="append", default=[], metavar="FILE.yaml",
                   help="model keys (e.g. from `hapamp identify`) applied to the base scenario after its file, "
                        "before set/grid/cases; may repeat")
    p.add_argument("--dry-run", action="store_true",
                   help="list the cases (id, to run / done / invalid) and exit; runs and writes nothing")
    return p


def cli_main(args: argparse.Namespace) -> int:
    """`hapamp batch` with parsed arguments; returns the exit status (errors propagate as exceptions)."""
    res = run_batch(args.sweep, args.out, workers=args.workers, scheduler=args.scheduler, engine=args.engine,
                    progress=args.progress, dry_run=args.dry_run, replace=getattr(args, "replace", False),
                    overlays=getattr(args, "overlay", ()))
    c = res.counts
    if args.dry_run:
        return 1 if c["failed"] else 0
    print(f"batch {res.out_dir}: {c['cases']} case(s), {c['ok']} ok ({c['resumed']} resumed), {c['failed']} failed")
    for r in res.rows:
        if r["status"] == "failed":
            print(f"  failed {r['case']} ({r['origin']}): {r['error_kind']}: {r['error']}")
    wrote = ["results.csv", "results.json"] + (["sweep.png"] if res.figure else [])
    print("wrote " + ", ".join(str(res.out_dir / w) for w in wrote))
    return res.exit_code


def main(argv: Optional[Sequence[str]] = None) -> int:
    """`python -m hapamp_sim.batch`: the same as `hapamp batch` (the CLI's parser and error handling)."""
    from ..cli import main as hapamp_main
    return hapamp_main(["batch", *(sys.argv[1:] if argv is None else argv)])

