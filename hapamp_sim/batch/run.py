"""run_batch: a sweep's cases into one batch folder (prepare --out, lock, resume, run, record, results).

The batch folder's layout and rules are in the package docstring (hapamp_sim.batch) and hapamp_sim.batch.folder.
"""
from __future__ import annotations

import itertools
import json
import shutil
import sys
from pathlib import Path
from typing import Any, Dict, List, Optional, Union

from .. import interrupts
from ..loop import ENGINES
from ..config.sweep import Case, Sweep, iter_cases, load_sweep
from ..exits import one_line
from ..config.sweep import FIGURES_CHOICES
from .case import DEFAULT_FIGURES, CaseTask, failed_doc, package_version, record, resumed_record, run_case
from .executors import MAX_WORKERS, Runner, dask_client, run_dask, run_local, default_workers
from .figure import sweep_figure
from .folder import (CASES, FAILED, MARKER, STAGING, BatchUsageError, Lock, clear_staging, marker_text,
                     prepare_out, read_marker, remove_batch)
from .progress import Progress
from .results import BatchResult, Table
from ..results.runfolder import is_complete
from ..results.runfolder import write_atomic

#: A sweep with more cases warns (one line on stderr) that it is large; its cases are expanded lazily.
CASE_WARN = 10_000
#: Distinct cases resolved before a batch starts (the start line counts complete / to run exactly when
#: the sweep has no more); the rest are resolved as workers take them.
PRESCAN = 64


def _import_figure_stack() -> None:
    """Import what sweep.png needs (matplotlib, ~0.3-0.5 s) on a daemon thread: the parent only waits on its
    workers meanwhile, so the figure at the end costs its drawing only."""
    import importlib
    import threading

    def load():
        try:
            importlib.import_module("matplotlib.figure")
            importlib.import_module("matplotlib.backends.backend_agg")
        except Exception:  # noqa: BLE001 - sweep_figure imports them again and reports what is wrong
            pass
    threading.Thread(target=load, name="hapamp-import-matplotlib", daemon=True).start()


def run_batch(sweep: Union[str, Path, Sweep], out: Union[str, Path, None], workers: Optional[int] = None,
              scheduler: Optional[str] = None, engine: str = "auto", progress: str = "auto",
              dry_run: bool = False, runner: Runner = run_case, stream=None, replace: bool = False,
              overlays=(), figures: Optional[str] = None, plugins=()) -> BatchResult:
    """Run every case of a sweep file into `out`; see the module docstring.

    sweep: a sweep file path or a loaded Sweep. workers: local pool size (default: the
    available cores); scheduler: a Dask scheduler address (tcp://HOST:PORT) or scheduler
    JSON file instead of the local pool. progress: "auto" (a bar on a terminal, lines
    otherwise), "bar", "lines" or "none". dry_run: expand and report, run and write
    nothing. runner: the per-case function (picklable; default run_case). replace: an --out that
    holds an earlier batch (of any sweep) is started afresh: what that batch wrote is deleted, nothing
    else; without it the batch folder of a different sweep is refused. overlays: overlay
    files applied to the sweep's base (`--overlay`, sweep.load_sweep). figures: which cases draw their run
    figures, "none", "failed" or "all" (None: the sweep file's `figures`, else case.DEFAULT_FIGURES).
    plugins: plug-in files added to the base's (`--plugin`, sweep.load_sweep); each case carries their content.

    Raises ScenarioError for a bad sweep file and BatchUsageError for bad arguments, both
    before anything is written; KeyboardInterrupt after writing the results so far.
    """
    stream = stream or sys.stderr
    sw = sweep if isinstance(sweep, Sweep) else load_sweep(sweep, overlays, plugins)
    if workers is not None and not (isinstance(workers, int) and 1 <= workers <= MAX_WORKERS):
        raise BatchUsageError(f"--workers must be an integer from 1 to {MAX_WORKERS}, got {workers!r}")
    if scheduler is not None and workers is not None:
        raise BatchUsageError("--workers sets the local pool; with --scheduler the cluster's workers run the cases")
    if scheduler is not None and not scheduler.strip():
        raise BatchUsageError("--scheduler needs an address such as tcp://127.0.0.1:8786")
    if engine not in ENGINES:
        raise BatchUsageError(f"--engine must be auto, compiled or reference, got {engine!r}")
    if figures is not None and figures not in FIGURES_CHOICES:
        raise BatchUsageError(f"--figures must be none, failed or all, got {figures!r}")
    figures = figures or sw.figures or DEFAULT_FIGURES

    if sw.n_cases > CASE_WARN:
        print(f"warning: sweep {sw.name} has {sw.n_cases} cases (more than {CASE_WARN}); they are expanded "
              "one at a time as they run", file=stream, flush=True)
    cases = _Distinct(sw)
    notes: List[str] = []

    out_path = None
    if out is not None:  # the output guard (results/outguard.py): before anything is read from or written to out
        from ..results.outguard import check_output
        out_path = check_output(out, sweep_reads(sw, overlays), kind="folder")
    if dry_run:
        return _dry_run(sw, cases, out_path, notes, stream)
    if out_path is None:
        raise BatchUsageError("--out DIR is required")
    prepare_out(out_path, sw.name, replace)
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
    if scheduler and (not cases.done or any(c.valid and not is_complete(out_path / CASES / c.id)
                                            for c in ucases)):
        client = dask_client(scheduler)  # before anything is written: an unreachable scheduler writes nothing
    try:
        out_path.mkdir(parents=True, exist_ok=True)
        lock = Lock(out_path)
    except BaseException:
        if client is not None:
            client.close()
        raise
    try:
        with interrupts.handled():  # SIGTERM (a batch job's time limit) stops like Ctrl-C, results so far written
            if replace and read_marker(out_path) is not None:
                kept = remove_batch(out_path)
                if kept:
                    notes.append(f"--replace kept what the batch runner did not write: {', '.join(kept[:5])}"
                                 + (" ..." if len(kept) > 5 else ""))
            write_atomic(out_path / MARKER, marker_text(sw.name))
            write_atomic(out_path / "sweep.yaml", sw.text)
            for sub in (CASES, FAILED):
                (out_path / sub).mkdir(exist_ok=True)
            clear_staging(out_path)
            return _execute(sw, ucases, cases, out_path, workers, scheduler, client, (engine, figures), progress,
                            runner, notes, stream)
    finally:
        if client is not None:
            client.close()
        try:
            with interrupts.deferred():  # a second Ctrl-C does not cut the cleanup short
                shutil.rmtree(out_path / STAGING, ignore_errors=True)
        finally:
            lock.release()


def sweep_reads(sw: Sweep, overlays=()) -> List[tuple]:
    """What a batch reads, for the output guard: (what, path) of the sweep file, its base, the overlays, the
    base's plug-in files and every surface.file, perception.thresholds and replica.recording the base, set,
    grid or cases name (relative to the base file, as a case resolves them)."""
    from ..config.named_files import abs_file

    reads: List[tuple] = [("sweep file", sw.file), ("sweep's base scenario", str(sw.base))]
    reads += [("overlay", str(o)) for o in overlays or ()]
    plugins = (sw._base_items.get("plugins") or (None,))[0]
    for it in plugins if isinstance(plugins, (list, tuple)) else ():
        if isinstance(it, dict) and isinstance(it.get("file"), str):
            reads.append(("plug-in", it["file"]))
    entries = [{k: v for k, (v, _) in sw._base_items.items()}, dict(sw.set), *(dict(c) for c in sw.cases)]
    entries += [dict(ch) for _, choices in sw.grid for ch in choices]
    for e in entries:
        for key in ("surface.file", "perception.thresholds", "replica.recording", "operator.recording"):
            v = e.get(key)
            if isinstance(v, str) and v:
                try:
                    reads.append((key, abs_file(v, str(sw.base))))
                except (OSError, ValueError):
                    pass
    return reads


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
        elif out is not None and is_complete(out / CASES / c.id):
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


def _execute(sw: Sweep, ucases: List[Case], rest: "_Distinct", out: Path, workers, scheduler, client, task_opts,
             progress_mode, runner, notes, stream) -> BatchResult:
    """Run the cases: ucases (resolved already), then the rest of the sweep as the workers take them."""
    table = Table(sw, ucases, out)
    by_id = {c.id: c for c in ucases}  # cases not finished yet
    keys = sw.swept_keys
    failed_dir = out / FAILED

    todo: List[CaseTask] = []
    unreadable: List[tuple] = []  # (case, failed record): in cases/ but its summary.json cannot be read
    for c in ucases:
        folder = out / CASES / c.id
        rec = resumed_record(folder) if c.valid and is_complete(folder) else None
        if rec is not None and rec["status"] != "ok":
            unreadable.append((c, rec))
        elif rec is not None:
            table.set(c.id, rec, resumed=True)
            stale = failed_dir / f"{c.id}.json"
            if stale.exists():
                stale.unlink()
        elif c.valid:
            todo.append(CaseTask(c.id, c.scenario, str(out), *task_opts))

    lazy = not rest.done
    n_resumed = table.counts()["resumed"]
    prog = Progress(sw.n_cases - n_resumed - rest.dupes if lazy
                    else len(todo) + sum(not c.valid for c in ucases) + len(unreadable), progress_mode, stream)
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
    version = package_version()
    warned = []

    def done(task_or_case, rec: Dict[str, Any]) -> None:
        with interrupts.deferred():  # a signal waits until this case is recorded (no half-done bookkeeping)
            _done(rec)

    def _done(rec: Dict[str, Any]) -> None:
        cid = rec["case"]
        case = by_id.pop(cid) if lazy else by_id[cid]
        if rec["status"] == "ok" and not is_complete(out / CASES / cid):
            rec = record(cid, "failed", error_kind="error", host=rec.get("host"), pid=rec.get("pid"),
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
            write_atomic(failed_dir / f"{cid}.json", json.dumps(failed_doc(case, rec, sw), indent=2, default=str)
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
            rec = resumed_record(folder) if c.valid and is_complete(folder) else None
            if rec is not None and rec["status"] != "ok":  # its summary.json cannot be read: a failed case
                prog.set_total(sw.n_cases - resumed - rest.dupes)
                done(c, rec)
            elif rec is not None:
                table.set(c.id, rec, resumed=True)
                by_id.pop(c.id)
                resumed += 1
                stale = failed_dir / f"{c.id}.json"
                if stale.exists():
                    stale.unlink()
            prog.set_total(sw.n_cases - resumed - rest.dupes)
            if c.valid and c.id in by_id:
                yield CaseTask(c.id, c.scenario, str(out), *task_opts)
            elif not c.valid:
                done(c, record(c.id, "failed", error_kind="invalid", error=c.error, host=None, pid=None))

    interrupted: Optional[BaseException] = None
    closing: list = []  # the pool's closing thread: its workers exit while the results are written
    try:
        for c in ucases:  # invalid after expansion: recorded first, no worker needed
            if not c.valid:
                done(c, record(c.id, "failed", error_kind="invalid", error=c.error, host=None, pid=None))
        for c, rec in unreadable:  # in cases/ with an unreadable summary.json: failed, one line, not rerun
            done(c, rec)
        if todo or lazy:
            _import_figure_stack()  # beside the workers: sweep.png's matplotlib is ready when they are done
            if scheduler:
                run_dask(tasks(), client if client is not None else dask_client(scheduler), scheduler, runner,
                          done, prog.note)
            else:
                run_local(tasks(), workers or default_workers(), runner, done, closing=closing)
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
                print(f"warning: sweep.png not written: {type(e).__name__}: {one_line(e)}", file=stream)
            if interrupted is not None:
                how = f" ({interrupted.name})" if isinstance(interrupted, interrupts.Interrupted) else ""
                left = f"at most {counts['pending']} not run (duplicates not yet known)" if table.unexpanded else \
                    f"{counts['pending']} not run"
                print(f"interrupted{how}: {counts['ok']} ok, {counts['failed']} failed, {left}; "
                      f"rerun the same command to resume", file=stream)
                interrupted.reported = True
            for closer in closing:  # the pool's workers have exited when run_batch returns
                closer.join()
    return BatchResult(out, table.as_rows(), counts, keys, figure=figure, notes=notes)
