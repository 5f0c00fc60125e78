"""Mutation testing of the kernel modules with cosmic-ray (docs/mutation.md).

    python mutation/run.py [MODULE ...] [--jobs N] [--survivors] [--without TEST ...] [--report]

Each MODULE (default: every kernel module of [tool.hapamp-mutation.tests]) is mutated in its own copy of the tree,
mutants/<module>/ (so runs of different modules can go in parallel and the working tree is
never touched; cosmic-ray mutates files in place), with that module's targeted tests from
[tool.hapamp-mutation.tests] in pyproject.toml, on the reference path (NUMBA_DISABLE_JIT=1).

--max-minutes M: time box per module; mutants not reached are recorded as "not run" (and a
later --survivors run leaves them so).

--survivors: re-run only the mutants that survived the previous run of a module (tests
refreshed from the working tree), keeping the killed ones; valid while the module's source is
unchanged (otherwise the module is re-initialised from scratch). Adding tests can only kill more.

--without TEST: leave TEST out of the module's test list (the "before" counts: the new exact
tests left out). --report: print the counts of the sessions already in mutants/.

Prints, and writes to mutants/summary.txt, total / killed / timeout / survived per module; the
survivors' diffs go to mutants/<module>/survivors.txt.
"""
from __future__ import annotations

import argparse
import hashlib
import json
import os
import shutil
import sqlite3
import subprocess
import sys
import time
import tomllib
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
OUT = REPO / "mutants"
BIN = str(Path(sys.executable).parent) + os.sep  # cosmic-ray of this interpreter
CONF = tomllib.loads((REPO / "pyproject.toml").read_text())["tool"]["hapamp-mutation"]
#: The kernel modules mutated: those with targeted tests in pyproject.toml (one list, not two).
MODULES = tuple(CONF["tests"])


def copy_tree(dst: Path) -> None:
    """The package (with models/ where the installed package has it), tests and scenarios."""
    ignore = shutil.ignore_patterns("__pycache__", "*.pyc")
    for name in ("hapamp_sim", "tests", "scenarios"):
        if (dst / name).exists():
            shutil.rmtree(dst / name)
        shutil.copytree(REPO / name, dst / name, ignore=ignore)
    shutil.copytree(REPO / "models", dst / "hapamp_sim" / "models", ignore=ignore)
    shutil.copy(REPO / "pyproject.toml", dst / "pyproject.toml")


def env() -> dict:
    e = dict(os.environ, NUMBA_DISABLE_JIT="1", PYTHONPATH=".", MPLBACKEND="Agg")
    e.pop("PYTEST_ADDOPTS", None)
    return e


WITHOUT: list = []  # test paths left out (--without), e.g. to measure the "before" counts


def module_file(module: str) -> str:
    """The module's path relative to the repository (hapamp_sim/<package>/<module>.py)."""
    found = sorted((REPO / "hapamp_sim").rglob(f"{module}.py"))
    if len(found) != 1:
        raise RuntimeError(f"{module}: {len(found)} files named {module}.py under hapamp_sim/")
    return found[0].relative_to(REPO).as_posix()


def test_command(module: str) -> str:
    args = " ".join(t for t in CONF["tests"][module] if t not in WITHOUT)
    return f"{sys.executable} -m pytest -n 0 -x -q -p no:cacheprovider -m 'not slow' {args}"


def write_config(work: Path, module: str, timeout: float) -> Path:
    cfg = work / "cosmic-ray.toml"
    ops = ",\n".join(json.dumps(e) for e in CONF["exclude-operators"])
    cfg.write_text(
        "[cosmic-ray]\n"
        f'module-path = "{module_file(module)}"\n'
        f"timeout = {timeout:.0f}\n"
        "excluded-modules = []\n"
        f"test-command = {json.dumps(test_command(module))}\n\n"
        '[cosmic-ray.distributor]\nname = "local"\n\n'
        f"[cosmic-ray.filters.operators-filter]\nexclude-operators = [\n{ops}\n]\n")
    return cfg


def sh(cmd, work: Path, log) -> None:
    r = subprocess.run(cmd, cwd=work, env=env(), stdout=log, stderr=subprocess.STDOUT)
    if r.returncode != 0:
        raise RuntimeError(f"{cmd} failed in {work} (see {log.name})")


def counts(db: Path) -> dict:
    """total / killed / timeout / survived / incompetent over the mutants actually run."""
    c = {"total": 0, "killed": 0, "timeout": 0, "survived": 0, "incompetent": 0, "not run": 0}
    with sqlite3.connect(db) as con:
        for worker, test, output in con.execute("select lower(worker_outcome), lower(test_outcome), output "
                                                "from work_results"):
            if worker == "skipped":
                c["not run"] += (output or "").startswith(NOT_RUN)
                continue
            c["total"] += 1
            if worker == "normal" and test == "survived":
                c["survived"] += 1
            elif output == "timeout":
                c["timeout"] += 1
            elif test == "incompetent" or worker == "exception":
                c["incompetent"] += 1
            else:
                c["killed"] += 1
        pending = con.execute("select count(*) from mutation_specs s left join work_results r "
                              "on s.job_id = r.job_id where r.job_id is null").fetchone()[0]
    c["pending"] = pending
    return c


NOT_RUN = "not run"


def mark_pending_not_run(db: Path) -> None:
    """Mutants never run (a time-boxed run stopped first): recorded as such, not re-run later."""
    with sqlite3.connect(db) as con:
        con.execute("insert into work_results (worker_outcome, output, test_outcome, diff, job_id) "
                    f"select 'SKIPPED', '{NOT_RUN} (time box)', NULL, NULL, s.job_id from mutation_specs s "
                    "left join work_results r on s.job_id = r.job_id where r.job_id is null")


def write_survivors(work: Path) -> None:
    with sqlite3.connect(work / "session.sqlite") as con:
        rows = con.execute(
            "select s.operator_name, s.occurrence, s.start_pos_row, r.diff from work_results r "
            "join mutation_specs s on s.job_id = r.job_id where lower(r.worker_outcome) = 'normal' "
            "and lower(r.test_outcome) = 'survived' order by s.start_pos_row, s.operator_name").fetchall()
    with open(work / "survivors.txt", "w") as f:
        for op, occ, row, diff in rows:
            f.write(f"### line {row}: {op} #{occ}\n{diff}\n")


def run_module(module: str, survivors_only: bool, max_minutes: float | None) -> dict:
    work = OUT / module
    work.mkdir(parents=True, exist_ok=True)
    db = work / "session.sqlite"
    src = REPO / module_file(module)
    digest = hashlib.sha256(src.read_bytes()).hexdigest()
    stamp = work / "source.sha256"
    resume = survivors_only and db.exists() and stamp.exists() and stamp.read_text() == digest
    t0 = time.time()
    copy_tree(work)
    with open(work / "run.log", "a") as log:
        # Unmutated tests must pass; their time sets the per-mutant timeout.
        t = time.time()
        r = subprocess.run(test_command(module), shell=True, cwd=work, env=env(), stdout=log,
                           stderr=subprocess.STDOUT)
        if r.returncode != 0:
            raise RuntimeError(f"{module}: the unmutated tests fail (see {work / 'run.log'})")
        timeout = max(30.0, 4.0 * (time.time() - t))
        cfg = write_config(work, module, timeout)
        if resume:
            mark_pending_not_run(db)
            with sqlite3.connect(db) as con:
                con.execute("delete from work_results where lower(worker_outcome) = 'normal' "
                            "and lower(test_outcome) = 'survived'")
        else:
            if db.exists():
                db.unlink()
            sh([BIN + "cosmic-ray", "init", cfg.name, db.name], work, log)
            sh([BIN + "cr-filter-operators", db.name, cfg.name], work, log)
            stamp.write_text(digest)
        try:
            subprocess.run([BIN + "cosmic-ray", "exec", cfg.name, db.name], cwd=work, env=env(), stdout=log,
                           stderr=subprocess.STDOUT, timeout=None if max_minutes is None else 60.0 * max_minutes,
                           check=True)
        except subprocess.TimeoutExpired:  # time box: the mutant in progress is left unrun
            mark_pending_not_run(db)
            copy_tree(work)  # it may have been stopped with a mutant applied
    # cosmic-ray restores each file after its mutant; check the copy is the source again.
    if (work / module_file(module)).read_bytes() != src.read_bytes():
        raise RuntimeError(f"{module}: the copy was left mutated")
    write_survivors(work)
    c = counts(db)
    c["minutes"] = round((time.time() - t0) / 60.0, 1)
    c["mode"] = "survivors re-run" if resume else "full"
    return c


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("modules", nargs="*", default=list(MODULES))
    ap.add_argument("--jobs", type=int, default=1, help="modules run in parallel (default 1)")
    ap.add_argument("--survivors", action="store_true", help="re-run only the previous survivors")
    ap.add_argument("--without", action="append", default=[], metavar="TEST",
                    help="leave this entry of the module's test list out (repeatable)")
    ap.add_argument("--max-minutes", type=float, default=None,
                    help="time box per module: mutants not reached are recorded as not run")
    ap.add_argument("--report", action="store_true", help="only print the counts of the existing sessions")
    a = ap.parse_args(argv)
    WITHOUT.extend(a.without)
    bad = [m for m in a.modules if m not in MODULES]
    if bad:
        ap.error(f"unknown module(s) {bad}; choose from {MODULES}")
    if a.report:
        results = {}
        for m in a.modules:
            if (OUT / m / "session.sqlite").exists():
                write_survivors(OUT / m)
                results[m] = dict(counts(OUT / m / "session.sqlite"), minutes=0.0, mode="report")
    else:
        with ThreadPoolExecutor(a.jobs) as pool:
            results = dict(zip(a.modules, pool.map(lambda m: run_module(m, a.survivors, a.max_minutes), a.modules)))
    lines = [f"{'module':12s} {'total':>6s} {'killed':>7s} {'timeout':>8s} {'survived':>9s} {'incomp.':>8s} "
             f"{'not run':>8s} {'pending':>8s} {'min':>5s}  mode"]
    for m, c in results.items():
        lines.append(f"{m:12s} {c['total']:6d} {c['killed']:7d} {c['timeout']:8d} {c['survived']:9d} "
                     f"{c['incompetent']:8d} {c['not run']:8d} {c['pending']:8d} {c['minutes']:5.1f}  {c['mode']}")
    text = "\n".join(lines)
    print(text)
    with open(OUT / "summary.txt", "a") as f:
        f.write(time.strftime("%Y-%m-%d %H:%M UTC\n", time.gmtime()) + text + "\n\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
