"""Batch runs (hapamp_sim.config.sweep, hapamp_sim.batch): sweep files, expansion, bad files (exit 2), failing
and crashing cases isolated, resume, a kill mid-batch followed by a clean resume, and a sweep on a real
loopback Dask cluster (scheduler and worker processes).

Cases are short (4 s simulated, 1 s settle, 5 mm wavelength: about 1 s each once a worker is warm).
"""
from __future__ import annotations

import csv
import hashlib
import io
import json
import os
import shutil
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

from conftest import PAPER, REPO
from hapamp_sim import batch
from hapamp_sim.batch import executors
from hapamp_sim.config.sweep import case_id, expand, load_sweep

BASE = PAPER / "sbc_surface1.yaml"
SHORT = "set: {duration: 4.0, analysis.settle_time: 1.0, surface.wavelength: 5.0e-3}\n"


def write_sweep(folder: Path, body: str, name: str = "sweep.yaml", base: str = None) -> Path:
    folder.mkdir(parents=True, exist_ok=True)
    p = folder / name
    p.write_text(f"base: {base or BASE}\n" + body)
    return p


def read_csv(path: Path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def complete_cases(out: Path):
    """Names of the case folders; asserts none of them is half-written."""
    names = []
    for d in sorted((out / "cases").iterdir()):
        assert not d.name.startswith("."), f"temporary folder left in cases/: {d.name}"
        assert (d / "summary.json").is_file(), f"{d} looks like a case but has no summary.json"
        assert (d / "scenario.yaml").is_file() and (d / "signals.npz").is_file()
        names.append(d.name)
    return names


# =========================================================================== expansion (no simulation)
def test_grid_and_cases_expansion(tmp_path):
    p = write_sweep(tmp_path, """\
set: {duration: 12, seed: 3}
grid:
  controller.position_scale: [2, 3]
  surface.wavelength: [10.0e-3, 5e-3]
cases:
  - {controller.kind: position, controller.kp: 1210, controller.kd: 900, controller.replica_force_reference: 0.8}
  - {seed: 7}
""")
    sw = load_sweep(p)
    assert sw.n_cases == 6
    assert sw.swept_keys == ["controller.position_scale", "surface.wavelength", "controller.kind", "controller.kp",
                             "controller.kd", "controller.replica_force_reference", "seed"]
    cases = expand(sw)
    assert [c.origin for c in cases] == ["grid"] * 4 + ["cases[0]", "cases[1]"]
    # cartesian product in file order, the last key fastest
    assert [(c.scenario["controller.position_scale"], c.scenario["surface.wavelength"]) for c in cases[:4]] == \
        [(2.0, 10e-3), (2.0, 5e-3), (3.0, 10e-3), (3.0, 5e-3)]
    assert all(c.scenario["duration"] == 12.0 for c in cases)  # set reaches grid and cases alike
    assert [c.scenario["seed"] for c in cases] == [3, 3, 3, 3, 3, 7]  # a case overrides set
    assert cases[4].scenario["controller.kind"] == "position" and cases[4].scenario["controller.kp"] == 1210.0
    assert cases[4].scenario["controller.position_scale"] == 3.0  # the base value: cases run besides the grid
    # ids: the content hash of the resolved scenario, distinct here
    for c in cases:
        assert c.valid and c.id == case_id(c.scenario) == hashlib.sha256(c.scenario.to_yaml().encode()).hexdigest()[:12]
    assert len({c.id for c in cases}) == 6


def test_base_relative_to_the_sweep_file_and_absolute(tmp_path, monkeypatch):
    (tmp_path / "paper").mkdir()
    shutil.copy(BASE, tmp_path / "paper" / "base.yaml")
    rel = write_sweep(tmp_path / "sweeps", "grid: {controller.kp: [1400, 1500]}\n", base="../paper/base.yaml")
    absolute = write_sweep(tmp_path / "elsewhere", "grid: {controller.kp: [1400, 1500]}\n",
                           base=str(tmp_path / "paper" / "base.yaml"))
    monkeypatch.chdir(tmp_path / "elsewhere")  # relative to the sweep file, not to the working folder
    a, b = expand(load_sweep(rel)), expand(load_sweep(absolute))
    assert load_sweep(rel).base == (tmp_path / "paper" / "base.yaml").resolve()
    assert [c.id for c in a] == [c.id for c in b]
    # the same scenarios as loading the base with overrides, wherever the base lives
    from hapamp_sim import load_scenario
    assert a[0].scenario == load_scenario(BASE, overrides={"controller.kp": 1400})


def test_no_grid_no_cases_is_the_base_plus_set(tmp_path):
    cases = expand(load_sweep(write_sweep(tmp_path, "set: {duration: 8}\n")))
    assert len(cases) == 1 and cases[0].scenario["duration"] == 8.0 and cases[0].swept == {}


def test_paired_section_axis_and_nested_grid(tmp_path):
    p = write_sweep(tmp_path, """\
grid:
  controller:
    - {kind: sbc, kp: 1500, kd: 1000, replica_force_reference: null}
    - {kind: position, kp: 1210, kd: 900, replica_force_reference: 0.8}
  observer: {rfob_cutoff: [200, 300, 400]}
""")
    sw = load_sweep(p)
    assert [label for label, _ in sw.grid] == ["controller", "observer.rfob_cutoff"]
    cases = expand(sw)
    assert len(cases) == 6
    assert {(c.scenario["controller.kind"], c.scenario["controller.kp"]) for c in cases} == \
        {("sbc", 1500.0), ("position", 1210.0)}
    assert sw.swept_keys == ["controller.kind", "controller.kp", "controller.kd", "controller.replica_force_reference",
                             "observer.rfob_cutoff"]


def test_invalid_after_expansion_is_a_case_not_a_file_error(tmp_path):
    # each value is fine on its own; 14 s is too short only for the 20 mm wavelength (2 periods = 8 s)
    p = write_sweep(tmp_path, "set: {duration: 8}\ngrid: {surface.wavelength: [5.0e-3, 20.0e-3]}\n")
    a, b = expand(load_sweep(p))
    assert a.valid and not b.valid
    assert "invalid after expansion" in b.error and "duration" in b.error
    assert len(b.id) == 12


def test_identical_cases_run_once(tmp_path, capsys):
    p = write_sweep(tmp_path, "grid: {controller.kp: [1500, 1500.0]}\ncases: [{}]\n")
    res = batch.run_batch(p, None, dry_run=True)
    assert res.counts["cases"] == 1
    assert "run once" in capsys.readouterr().out


BAD = [
    ("grid: {controller.kp: 1500}\n", "grid.controller.kp: expected a list of values"),
    ("grid: {controller.kp: []}\n", "grid.controller.kp: expected a non-empty list"),
    ("grid: {controller.kpp: [1500]}\n", "grid.controller.kpp: unknown scenario key (did you mean 'controller.kp'?)"),
    ("grid: {controller.kp: [1500, -1]}\n", "grid.controller.kp[1]: must be >= 0"),
    ("set: {duration: '10'}\n", "set.duration: expected a number"),
    ("set: {controler: {kp: 1}}\n", "set.controler: unknown scenario key"),
    ("set: {duration: 10}\ngrid: {duration: [5, 6]}\n", "grid.duration: duration is also given in set"),
    ("grid: {controller.kp: [1]}\ncases: {controller.kp: 2}\n", "cases: expected a list"),
    ("cases: [{controller.kind: sbcc}]\n", "cases[0].controller.kind: must be one of"),
    ("cases: [{surface: 3}]\n", "cases[0].surface: is a section"),
    ("grid:\n  controller.kp: [1]\n  controller.kp: [2]\n", "grid.controller.kp: given twice"),
    ("grid: {controller: [{kp: 1, kd: 2}, {kp: 3}]}\n", "grid.controller[1]: paired values"),
    ("grid: {controller.kp: [1], controller: {kp: [2]}}\n", "already swept"),
    ("gird: {controller.kp: [1]}\n", "gird: unknown sweep key (did you mean 'grid'?)"),
    ("controller.kp: 5\n", "controller.kp: unknown sweep key (scenario keys go under set, grid or cases)"),
    ("grid: [1, 2\n", "invalid YAML at line"),
]


@pytest.mark.parametrize("body, needle", BAD, ids=[n.split(":")[0] for _, n in BAD])
def test_bad_sweep_file_exits_2_naming_file_and_key(tmp_path, capsys, body, needle):
    p = write_sweep(tmp_path, body, name="bad_sweep.yaml")
    out = tmp_path / "out"
    assert batch.main([str(p), "--out", str(out)]) == 2
    err = capsys.readouterr().err
    lines = [line for line in err.splitlines() if line.strip()]
    assert len(lines) == 1 and "Traceback" not in err, err
    assert lines[0].startswith(f"error: {p}: ") and needle in lines[0], lines[0]
    assert not out.exists()


@pytest.mark.parametrize("text, needle", [
    ("grid: {controller.kp: [1]}\n", "base: required"),
    ("base: nothere.yaml\n", "base: nothere.yaml: no such file"),
    ("base: [a]\n", "base: expected a path"),
])
def test_bad_base(tmp_path, capsys, text, needle):
    p = tmp_path / "s.yaml"
    p.write_text(text)
    assert batch.main([str(p), "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    assert needle in err and str(p) in err and not (tmp_path / "out").exists()


def test_bad_value_in_the_base_names_the_base_file(tmp_path, capsys):
    base = tmp_path / "base.yaml"
    base.write_text(BASE.read_text().replace("kp: 1500.0", "kp: -1500.0"))
    p = write_sweep(tmp_path, "grid: {controller.kd: [900, 1000]}\n", base=str(base))
    assert batch.main([str(p), "--out", str(tmp_path / "out")]) == 2
    assert f"error: {base}: controller.kp: must be >= 0" in capsys.readouterr().err


def test_out_that_is_not_a_batch_folder_exits_2(tmp_path, capsys):
    p = write_sweep(tmp_path, SHORT)
    (tmp_path / "busy").mkdir()
    (tmp_path / "busy" / "notes.txt").write_text("mine")
    assert batch.main([str(p), "--out", str(tmp_path / "busy")]) == 2
    assert "not a batch folder" in capsys.readouterr().err
    assert sorted(os.listdir(tmp_path / "busy")) == ["notes.txt"]
    assert batch.main([str(p), "--out", str(tmp_path / "busy"), "--workers", "0"]) == 2


def test_dry_run_lists_cases_and_writes_nothing(tmp_path, capsys):
    p = write_sweep(tmp_path, SHORT + "grid: {controller.kp: [1400, 1500]}\ncases: [{duration: 1.0}]\n")
    assert batch.main([str(p), "--dry-run", "--out", str(tmp_path / "out")]) == 1  # one case is invalid
    out = capsys.readouterr().out
    assert out.count("to run") == 2 and out.count("invalid after expansion") == 1 and "duration" in out
    assert not (tmp_path / "out").exists()


def test_example_sweeps_expand_to_valid_cases():
    files = sorted((REPO / "scenarios" / "sweeps").glob("*.yaml"))
    names = {f.stem for f in files}
    assert {"scale_factors", "surface_wavelength", "sbc_gains", "observer_cutoff", "master_mass_error"} <= names
    for f in files:
        sw = load_sweep(f)
        cases = expand(sw)
        assert len(cases) >= 2, f
        bad = [c.error for c in cases if not c.valid]
        assert not bad, (f, bad)
        assert len({c.id for c in cases}) == len(cases), f
        assert sw.swept_keys


def test_sweep_figure_numeric_categorical_and_failed(tmp_path):
    rows = []
    for kind in ("sbc", "position"):
        for kp in (1000.0, 1500.0, 2000.0):
            rows.append({"status": "ok", "controller.kind": kind, "controller.kp": kp,
                         "position_scale_realized": 3 - kp / 1e4, "force_scale_realized": 3.1,
                         "force_phase_deg": 180.0, "master.position.peak_frequency_hz": 0.5,
                         "position_tracking_rms": 1e-6, "force_tracking_rms": None,
                         "position_scale_target": 3.0, "surface_frequency_hz": 0.5})
    rows.append({"status": "failed", "controller.kind": "force", "controller.kp": 2500.0})
    path = batch.sweep_figure(rows, ["controller.kp", "controller.kind"], tmp_path / "s.png", title="t")
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert batch.sweep_figure(rows, [], tmp_path / "none.png") is None


# =========================================================================== running
def counting_runner(task):
    """run_case, logging each case it is asked to run next to the batch folder (in the worker process)."""
    with open(Path(task.out_dir).parent / "ran.log", "a") as f:
        f.write(task.case_id + "\n")
    return batch.run_case(task)


def crashing_runner(task):
    """Kills its worker process on the case with controller.kp = 1450; runs the others."""
    if task.scenario["controller.kp"] == 1450.0:
        os._exit(7)
    return batch.run_case(task)


FAILING = SHORT + """\
grid: {controller.kp: [1400, 1500]}
cases:
  - {controller.cf: 1.0e5}     # diverges within 0.2 s
  - {duration: 1.0}            # too short for the window: invalid after expansion
"""


@pytest.fixture(scope="module")
def failing_batch(tmp_path_factory):
    root = tmp_path_factory.mktemp("failing")
    p = write_sweep(root, FAILING)
    out = root / "out"
    err = io.StringIO()
    res = batch.run_batch(p, out, workers=2, progress="lines", runner=counting_runner, stream=err)
    return p, out, res, err.getvalue()


def test_failing_cases_are_isolated_and_recorded(failing_batch):
    p, out, res, log = failing_batch
    assert res.exit_code == 1
    assert res.counts == {"cases": 4, "ok": 2, "failed": 2, "pending": 0, "resumed": 0}
    by_origin = {}
    for r in read_csv(out / "results.csv"):
        by_origin.setdefault(r["origin"], []).append(r)
    assert [r["status"] for r in by_origin["grid"]] == ["ok", "ok"]
    (div,), (inv,) = by_origin["cases[0]"], by_origin["cases[1]"]
    assert div["status"] == "failed" and div["error_kind"] == "diverged" and "simulation diverged" in div["error"]
    assert inv["status"] == "failed" and inv["error_kind"] == "invalid" and "duration" in inv["error"]
    assert sorted(complete_cases(out)) == sorted(r["case"] for r in by_origin["grid"])
    for r in (div, inv):
        doc = json.loads((out / "failed" / f"{r['case']}.json").read_text())
        assert doc["error_kind"] == r["error_kind"] and doc["overrides"]
    # the invalid case never reached a worker; the diverging one did
    ran = (out.parent / "ran.log").read_text().split()
    assert inv["case"] not in ran and div["case"] in ran
    assert not (out / ".staging").exists()
    assert "[1/4]" in log and "ETA" in log and "diverged" in log


def test_run_batch_returns_once_its_workers_have_exited(failing_batch):
    """The pool is closed on a thread while results.csv and sweep.png are written (its workers' teardown
    overlaps them); run_batch joins it: no worker process and no closing thread outlive the call."""
    import multiprocessing
    import threading

    assert failing_batch[2].counts["ok"] == 2  # the module's batch ran on the pool
    assert multiprocessing.active_children() == []
    assert not [t for t in threading.enumerate() if t.name == "hapamp-close-pool"]


def test_results_table_columns_and_figure(failing_batch):
    p, out, res, _ = failing_batch
    rows = read_csv(out / "results.csv")
    cols = list(rows[0])
    assert cols[:len(batch.RESULT_COLUMNS)] == list(batch.RESULT_COLUMNS)
    for col in ("controller.kp", "controller.cf", "duration", "master.position.peak_frequency_hz",
                "position_scale_realized", "force_scale_realized", "force_phase_deg", "position_tracking_rms",
                "force_tracking_rms", "truth.position_scale_realized", "versions.mujoco"):
        assert col in cols, col
    ok = [r for r in rows if r["status"] == "ok"]
    for r in ok:
        assert float(r["master.position.peak_frequency_hz"]) == pytest.approx(1.0, abs=0.05)
        assert float(r["position_scale_realized"]) == pytest.approx(3.0, rel=0.05)
        assert float(r["wall_time_s"]) > 0 and r["folder"] == f"cases/{r['case']}"
        summary = json.loads((out / r["folder"] / "summary.json").read_text())
        assert float(r["position_scale_realized"]) == summary["position_scale_realized"]
    assert {r["controller.kp"] for r in ok} == {"1400.0", "1500.0"}
    doc = json.loads((out / "results.json").read_text())
    assert doc["counts"]["failed"] == 2 and len(doc["cases"]) == 4 and doc["swept_keys"][0] == "controller.kp"
    assert (out / "sweep.png").read_bytes()[:4] == b"\x89PNG"
    assert (out / "sweep.yaml").read_text() == p.read_text()


def test_resume_skips_complete_cases_and_retries_failed(failing_batch, tmp_path):
    p, out0, _, _ = failing_batch
    out = tmp_path / "out"
    shutil.copytree(out0, out)
    ok = [r["case"] for r in read_csv(out / "results.csv") if r["status"] == "ok"]
    mtimes = {c: (out / "cases" / c / "summary.json").stat().st_mtime_ns for c in ok}
    err = io.StringIO()
    res = batch.run_batch(p, out, workers=2, progress="lines", runner=counting_runner, stream=err)
    assert res.exit_code == 1 and res.counts["resumed"] == 2 and res.counts["failed"] == 2
    assert {c: (out / "cases" / c / "summary.json").stat().st_mtime_ns for c in ok} == mtimes
    ran = (tmp_path / "ran.log").read_text().split()
    assert len(ran) == 1 and ran[0] not in ok  # only the diverging case ran again
    rows = read_csv(out / "results.csv")
    assert {r["case"]: r["resumed"] for r in rows if r["status"] == "ok"} == {c: "true" for c in ok}
    assert all(r["position_scale_realized"] for r in rows if r["status"] == "ok")
    assert "2 already complete, 1 to run" in err.getvalue()


def test_a_worker_crash_is_isolated_and_retried_on_rerun(tmp_path):
    p = write_sweep(tmp_path, SHORT + "grid: {controller.kp: [1400, 1450, 1500]}\n")
    out = tmp_path / "out"
    bar = io.StringIO()
    res = batch.run_batch(p, out, workers=2, progress="bar", runner=crashing_runner, stream=bar)
    assert res.exit_code == 1
    status = {r["controller.kp"]: (r["status"], r["error_kind"], r["error"]) for r in res.rows}
    assert status[1400.0][0] == "ok" and status[1500.0][0] == "ok"
    assert status[1450.0][:2] == ("failed", "crashed") and "exit code 7" in status[1450.0][2], status
    assert len(complete_cases(out)) == 2
    # the rerun (with a healthy worker) retries only the crashed case and completes
    res2 = batch.run_batch(p, out, workers=2, progress="none")
    assert res2.exit_code == 0 and res2.counts == {"cases": 3, "ok": 3, "failed": 0, "pending": 0, "resumed": 2}
    assert not list((out / "failed").iterdir())
    assert len(complete_cases(out)) == 3


def _children(pid):
    try:
        import psutil
    except ImportError:
        return []
    try:
        return psutil.Process(pid).children(recursive=True)
    except psutil.NoSuchProcess:
        return []


@pytest.mark.parametrize("sig", [signal.SIGKILL, signal.SIGTERM], ids=["SIGKILL", "SIGTERM"])
def test_kill_mid_batch_then_clean_resume(tmp_path, sig):
    p = write_sweep(tmp_path, SHORT + "grid: {controller.kp: [1300, 1400, 1500, 1600]}\n")
    out = tmp_path / "out"
    cmd = [sys.executable, "-m", "hapamp_sim.batch", str(p), "--out", str(out), "--workers", "2",
           "--progress", "lines"]
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        # Signal once the parent has recorded the first finished case: its progress line "[1/4] ok ..." is
        # printed (flushed) at the end of that bookkeeping, the step that once raced with the signal (a
        # SIGTERM landing in the lazy numpy import it triggered). A waiting read, not a guessed sleep.
        head = []
        guard = threading.Timer(180, proc.kill)  # a hung batch fails the test instead of hanging it
        guard.start()
        for line in proc.stderr:
            head.append(line)
            if line.startswith("[1/4] "):
                break
        guard.cancel()
        assert head and head[-1].startswith("[1/4] ok"), "".join(head) + proc.stderr.read()
        workers = _children(proc.pid)
        os.kill(proc.pid, sig)
        stdout, rest = proc.communicate(timeout=60)
        stderr = "".join(head) + rest
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    if sig == signal.SIGTERM:  # stops like Ctrl-C: results so far written, exit 143 (128 + SIGTERM)
        assert proc.returncode == 143, stderr
        assert "Traceback" not in stderr and "interrupted (SIGTERM)" in stderr
        assert "rerun the same command to resume" in stderr
        assert any(r["status"] == "pending" for r in read_csv(out / "results.csv"))
    else:
        assert proc.returncode == -signal.SIGKILL
    for w in workers:  # the pool's workers die with the batch
        try:
            w.wait(timeout=20)
        except Exception:  # noqa: BLE001 - psutil.NoSuchProcess: already gone
            pass
        assert not w.is_running() or w.status() == "zombie", w
    done_before = complete_cases(out)  # nothing half-written looks complete
    assert 1 <= len(done_before) < 4
    mtimes = {c: (out / "cases" / c / "summary.json").stat().st_mtime_ns for c in done_before}

    res = subprocess.run(cmd, capture_output=True, text=True, timeout=300)
    assert res.returncode == 0, res.stderr
    assert f"{len(done_before)} already complete" in res.stderr
    assert len(complete_cases(out)) == 4
    assert {c: (out / "cases" / c / "summary.json").stat().st_mtime_ns for c in done_before} == mtimes
    rows = read_csv(out / "results.csv")
    assert [r["status"] for r in rows] == ["ok"] * 4
    assert not (out / ".staging").exists()


# =========================================================================== Dask
def _start(cmd, log, cwd):
    return subprocess.Popen(cmd, stdout=log, stderr=subprocess.STDOUT, cwd=cwd)


def test_sweep_on_a_loopback_dask_cluster(tmp_path):
    pytest.importorskip("distributed", reason="the [dask] extra (dask[distributed]) is not installed")
    sched_file = tmp_path / "scheduler.json"
    procs = []
    logs = [open(tmp_path / "scheduler.log", "w"), open(tmp_path / "worker.log", "w")]
    try:
        procs.append(_start([sys.executable, "-m", "distributed.cli.dask_scheduler", "--host", "127.0.0.1",
                             "--port", "0", "--no-dashboard", "--scheduler-file", str(sched_file)], logs[0], tmp_path))
        deadline = time.monotonic() + 60
        while not sched_file.is_file() or not sched_file.read_text().strip():
            assert procs[0].poll() is None and time.monotonic() < deadline, (tmp_path / "scheduler.log").read_text()
            time.sleep(0.1)
        time.sleep(0.2)
        address = json.loads(sched_file.read_text())["address"]
        assert address.startswith("tcp://127.0.0.1:")
        procs.append(_start([sys.executable, "-m", "distributed.cli.dask_worker", address, "--nworkers", "2",
                             "--nthreads", "1", "--host", "127.0.0.1", "--no-dashboard", "--memory-limit", "0",
                             "--local-directory", str(tmp_path / "dask-worker-space")], logs[1], tmp_path))
        from distributed import Client
        with Client(address, timeout="30s", set_as_default=False) as c:
            c.wait_for_workers(2, timeout=60)

        p = write_sweep(tmp_path, SHORT + "grid: {controller.kp: [1400, 1500]}\ncases: [{controller.cf: 1.0e5}]\n")
        out = tmp_path / "out"
        err = io.StringIO()
        res = batch.run_batch(p, out, scheduler=address, progress="lines", stream=err)
        assert res.exit_code == 1, err.getvalue()
        status = {r["origin"]: r["status"] for r in res.rows}
        assert status == {"grid": "ok", "cases[0]": "failed"}
        assert [r["error_kind"] for r in res.rows if r["status"] == "failed"] == ["diverged"]
        assert len(complete_cases(out)) == 2
        # the cases ran in the worker processes, not here
        pids = {json.loads((out / "cases" / c / batch.CASE_META).read_text())["pid"] for c in complete_cases(out)}
        assert os.getpid() not in pids
        assert "dask: 2 worker(s)" in err.getvalue()
        # and the scheduler file works as the address; everything is complete, nothing runs
        res2 = batch.run_batch(p, out, scheduler=str(sched_file), progress="none")
        assert res2.counts["resumed"] == 2
    finally:
        for proc in reversed(procs):
            proc.terminate()
        for proc in reversed(procs):
            try:
                proc.wait(timeout=20)
            except subprocess.TimeoutExpired:
                proc.kill()
                proc.wait()
        for f in logs:
            f.close()


def test_unreachable_scheduler_exits_2(tmp_path, capsys, monkeypatch):
    pytest.importorskip("distributed", reason="the [dask] extra (dask[distributed]) is not installed")
    monkeypatch.setattr(executors, "CONNECT_TIMEOUT_S", 2.0)
    import socket
    s = socket.socket()
    s.bind(("127.0.0.1", 0))
    port = s.getsockname()[1]
    s.close()  # nothing listens there now
    p = write_sweep(tmp_path, SHORT)
    out = tmp_path / "out"
    t0 = time.monotonic()
    code = batch.main([str(p), "--out", str(out), "--scheduler", f"tcp://127.0.0.1:{port}"])
    assert code == 2 and "cannot connect" in capsys.readouterr().err
    assert time.monotonic() - t0 < 30
    assert not out.exists()


def test_batch_module_is_light_to_import():
    code = ("import sys, hapamp_sim.batch; "
            "print(sorted(m for m in ('mujoco', 'numpy', 'matplotlib', 'numba', 'distributed') if m in sys.modules))")
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert res.returncode == 0 and res.stdout.strip() == "[]", res.stdout + res.stderr


# =========================================================================== the hapamp command
def test_hapamp_batch_command(tmp_path, capsys):
    from hapamp_sim import cli
    p = write_sweep(tmp_path, "grid: {controller.kpp: [1]}\n")
    assert cli.main(["batch", str(p), "--out", str(tmp_path / "out")]) == 2
    assert "grid.controller.kpp: unknown scenario key" in capsys.readouterr().err
    p = write_sweep(tmp_path, SHORT + "grid: {controller.kp: [1400, 1500]}\n")
    assert cli.main(["batch", str(p), "--dry-run"]) == 0
    assert capsys.readouterr().out.count("to run") == 2


def test_a_swept_list_of_mappings_is_one_json_cell_of_results_csv():
    """A swept surface.defects resolves to a tuple of read-only FrozenMap items; results.csv's writer raised
    TypeError on them and stopped the batch (found running classify_force_noise.yaml, issue 17)."""
    import json

    from hapamp_sim.batch.results import _csv_value
    from hapamp_sim.config.yamlio import FrozenMap
    item = {"kind": "bump", "position": 0.025, "width": 0.002, "height": 2e-5}
    cell = _csv_value((FrozenMap(item),))
    assert json.loads(cell) == [item]
    with pytest.raises(TypeError, match="object is not JSON serializable"):
        _csv_value([object()])
