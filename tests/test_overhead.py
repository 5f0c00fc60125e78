"""Issue 15 (pay only for the simulation): what `--figures` leaves out is all that changes, `hapamp report`
draws the same figures later, report.md links only what exists, a figure-less batch worker never imports
matplotlib, and a worker loads the compiled kernel once for all its cases.

Timings are benchmarks (benchmarks/bench_run.py, bench_batch.py), never asserted here.
"""
from __future__ import annotations

import json
import re
import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest

from hapamp_sim import cli
from hapamp_sim.results import figures as figs
from hapamp_sim.results import report, runfolder

REPO = Path(__file__).resolve().parents[1]
SBC = REPO / "scenarios" / "paper" / "sbc_surface1.yaml"
# sbc_surface1 for 3 s on a 2.5 mm wavelength (2 Hz): the shortest run whose analysis holds 2 surface periods
SHORT = ["--set", "duration=3", "--set", "analysis.settle_time=0.5", "--set", "surface.wavelength=2.5e-3"]


def _links(md: str) -> list:
    """The targets of report.md's markdown links and images ([text](target), ![alt](target))."""
    return re.findall(r"!?\[[^\]]*\]\(([^)\s]+)\)", md)


def _files(folder: Path) -> list:
    return sorted(str(p.relative_to(folder)) for p in folder.rglob("*") if p.is_file())


@pytest.fixture(scope="module")
def two_runs(tmp_path_factory):
    """The same short run with `--figures all` and `--figures none` (separate processes' worth of state is
    not needed: both are deterministic, docs/contract.md)."""
    root = tmp_path_factory.mktemp("figures")
    with_f, without = root / "all", root / "none"
    assert cli.main(["run", str(SBC), *SHORT, "--out", str(with_f)]) == 0
    assert cli.main(["run", str(SBC), *SHORT, "--figures", "none", "--out", str(without)]) == 0
    return with_f, without


def test_figures_none_leaves_out_the_figures_only(two_runs):
    with_f, without = two_runs
    assert not (without / runfolder.FIGURES).exists()
    assert sorted(p.name for p in (with_f / runfolder.FIGURES).iterdir()) == sorted(f.file for f in figs.RUN_FIGURES)
    for name in ("scenario.yaml", "versions.json", "surface.npz", runfolder.MARKER):
        assert (with_f / name).read_bytes() == (without / name).read_bytes(), name
    s1, s2 = (json.loads((d / "summary.json").read_text()) for d in two_runs)
    assert s1.pop("wall_time_s") > 0 and s2.pop("wall_time_s") > 0  # the one key that is a measurement
    assert s1 == s2
    with np.load(with_f / "signals.npz") as a, np.load(without / "signals.npz") as b:
        assert a.files == b.files
        for k in a.files:
            if k != "__meta__":
                assert np.array_equal(a[k], b[k]), k  # bit for bit (NaN-free logs)
        assert str(a["__meta__"]) == str(b["__meta__"])


def test_surface_npz_is_the_profile_of_the_stored_scenario(two_runs):
    """api.run hands write_run the profile computed while the kernel ran (from the Scenario object); it is
    the one run_profile gives for the scenario.yaml the folder stores, to the bit."""
    from hapamp_sim.blocks import envelope

    d = two_runs[1]
    expect = envelope.run_profile(runfolder.load_yaml_text((d / "scenario.yaml").read_text()))
    with np.load(d / "surface.npz") as z:
        assert sorted(z.files) == sorted(expect)
        for k in z.files:
            assert np.array_equal(z[k], np.asarray(expect[k])), k


def test_report_md_without_figures_has_no_broken_links_and_says_how(two_runs):
    with_f, without = two_runs
    md = (without / "report.md").read_text()
    assert _links(md) == []
    assert "`hapamp report RUN_DIR` draws them" in md
    links = _links((with_f / "report.md").read_text())
    assert links == [f"figures/{f.file}" for f in figs.RUN_FIGURES]
    assert all((with_f / link).is_file() for link in links)


def test_hapamp_report_draws_the_same_figures_later(two_runs, tmp_path, capsys):
    import shutil

    with_f, without = two_runs
    later = tmp_path / "later"
    shutil.copytree(without, later)
    before = {n: (later / n).read_bytes() for n in _files(later) if n != "report.md"}
    assert cli.main(["report", str(later)]) == 0
    assert f"wrote {later / 'report.md'}" in capsys.readouterr().out
    assert _files(later) == _files(with_f)
    assert {n: (later / n).read_bytes() for n in before} == before  # nothing else touched
    # Agg with fixed margins and no timestamps is deterministic: the very bytes, report.md included
    for name in _files(with_f):
        if name != "summary.json":  # (its wall_time_s differs)
            assert (later / name).read_bytes() == (with_f / name).read_bytes(), name
    assert runfolder.not_a_run(later) is None  # still a complete, replaceable run folder
    # drawn again over existing figures: the same folder
    assert cli.main(["report", str(later)]) == 0
    assert _files(later) == _files(with_f)


def test_hapamp_report_refuses_what_is_not_a_run_folder(tmp_path, capsys):
    (tmp_path / "x").mkdir()
    (tmp_path / "x" / "notes.txt").write_text("mine")
    assert cli.main(["report", str(tmp_path / "x")]) == 2
    err = capsys.readouterr().err
    assert err.startswith("error: ") and "not a complete hapamp run folder" in err and "Traceback" not in err
    assert sorted(p.name for p in (tmp_path / "x").iterdir()) == ["notes.txt"]


def test_a_failed_redraw_keeps_the_old_figures(two_runs, tmp_path, monkeypatch):
    import shutil

    later = tmp_path / "later"
    shutil.copytree(two_runs[0], later)
    before = {n: (later / n).read_bytes() for n in _files(later)}

    def boom(*a, **k):
        raise KeyboardInterrupt

    monkeypatch.setattr(figs, "figure_fft", boom)
    with pytest.raises(KeyboardInterrupt):
        report.redraw(later)
    assert {n: (later / n).read_bytes() for n in _files(later)} == before  # and no temporary folder
    assert sorted(p.name for p in later.iterdir()) == sorted(p.name for p in two_runs[0].iterdir())


def test_sweep_figures_key_is_checked(tmp_path):
    from hapamp_sim.config.sweep import load_sweep
    from hapamp_sim.errors import ScenarioError

    f = tmp_path / "s.yaml"
    f.write_text(f"base: {SBC}\nfigures: some\n")
    with pytest.raises(ScenarioError, match=r"figures: expected one of none, failed, all, got"):
        load_sweep(f)
    f.write_text(f"base: {SBC}\nfigures: all\n")
    assert load_sweep(f).figures == "all"


_WORKER = textwrap.dedent("""
    import json, sys
    from hapamp_sim.batch.case import CaseTask, run_case
    from hapamp_sim.config.scenario import load_scenario
    from hapamp_sim.loop import fastloop
    sets = dict(a.split("=", 1) for a in sys.argv[3:])
    sc = load_scenario(sys.argv[1], overrides={k: float(v) for k, v in sets.items()})
    recs = [run_case(CaseTask(f"c{i}", sc.with_overrides({"controller.kp": 1400.0 + 20 * i}), sys.argv[2],
                              "compiled", "none")) for i in range(2)]
    st = fastloop._kernel.stats
    print(json.dumps({"status": [r["status"] for r in recs], "pids": [r["pid"] for r in recs],
                      "modules": sorted(m for m in sys.modules if m.split(".")[0] in ("matplotlib", "scipy")),
                      "overloads": len(fastloop._kernel.overloads),
                      "loads": st.cache_hits.total() + st.cache_misses.total() if hasattr(st.cache_hits, "total")
                               else sum(st.cache_hits.values()) + sum(st.cache_misses.values())}))
""")


def test_a_figureless_batch_worker_imports_no_matplotlib_and_loads_the_kernel_once(tmp_path):
    pytest.importorskip("numba")
    from hapamp_sim.loop import fastloop
    if not fastloop.available():
        pytest.skip("the compiled loop is not available here")
    sets = [a for a in SHORT if a != "--set"]
    res = subprocess.run([sys.executable, "-c", _WORKER, str(SBC), str(tmp_path), *sets], capture_output=True,
                         text=True, cwd=tmp_path)
    assert res.returncode == 0, res.stderr
    got = json.loads(res.stdout.strip().splitlines()[-1])
    assert got["status"] == ["ok", "ok"]
    assert not [m for m in got["modules"] if m.startswith("matplotlib")]
    # numba itself imports scipy (its version check) and scipy.linalg (its BLAS, numba/np/linalg.py) when it
    # loads the kernel; nothing of ours pulls in scipy.signal (~1 s) or scipy.io
    assert not [m for m in got["modules"] if m.startswith(("scipy.signal", "scipy.io"))]
    assert got["overloads"] == 1  # one machine-code kernel for both cases ...
    assert got["loads"] == 1  # ... loaded from the disk cache (or compiled) once, then reused
    for c in ("c0", "c1"):
        case = tmp_path / "cases" / c
        assert (case / "summary.json").is_file() and not (case / runfolder.FIGURES).exists()
        assert _links((case / "report.md").read_text()) == []
    # `hapamp report DIR/cases/<id>` draws a batch case's figures later; its batch_case.json stays as it was
    case = tmp_path / "cases" / "c0"
    meta = (case / "batch_case.json").read_bytes()
    assert cli.main(["report", str(case)]) == 0
    assert sorted(p.name for p in (case / runfolder.FIGURES).iterdir()) == sorted(f.file for f in figs.RUN_FIGURES)
    assert (case / "batch_case.json").read_bytes() == meta
    assert _links((case / "report.md").read_text()) == [f"figures/{f.file}" for f in figs.RUN_FIGURES]


@pytest.mark.parametrize("figures, warns, drawn", [("failed", True, True), ("failed", False, False),
                                                   ("none", True, False), ("all", False, True)])
def test_batch_figures_failed_draws_the_cases_that_warned(tmp_path, monkeypatch, figures, warns, drawn):
    """--figures failed: a case that completed with a MuJoCo warning gets its figures (report.redraw of its
    staged folder), one that did not gets none; none / all as they say (api.run stubbed: a synthetic run)."""
    import types

    import yaml

    from hapamp_sim import batch
    from hapamp_sim import mjlog
    from hapamp_sim.results import analysis
    from test_report import scenario, synthetic_run

    def run(scenario_, out=None, overwrite=False, engine="auto", figures=True, figure_processes=1):
        s = scenario()
        sig = synthetic_run(s)
        summary = analysis.summarize(sig, s)
        report.write_run(Path(out), yaml.safe_dump(s), sig, summary, figures=figures)
        if warns:
            mjlog.warn("; MuJoCo warned: Pretend warning")
        return types.SimpleNamespace(out_dir=Path(out), summary=summary)

    mod = types.ModuleType("hapamp_sim.api")
    mod.run = run
    monkeypatch.setitem(sys.modules, "hapamp_sim.api", mod)
    import hapamp_sim
    monkeypatch.setattr(hapamp_sim, "api", mod, raising=False)
    rec = batch.run_case(batch.CaseTask("0123456789ab", {}, str(tmp_path), "auto", figures))
    assert rec["status"] == "ok", rec
    case = tmp_path / "cases" / "0123456789ab"
    links = _links((case / "report.md").read_text())
    if drawn:
        assert sorted(p.name for p in (case / "figures").iterdir()) == sorted(f.file for f in figs.RUN_FIGURES)
        assert links == [f"figures/{f.file}" for f in figs.RUN_FIGURES]
    else:
        assert not (case / "figures").exists() and links == []
    assert sorted(p.name for p in case.iterdir() if p.name.startswith(".")) == [runfolder.MARKER]


def test_fuzz_sweep_figures_key(tmp_path_factory):
    """Any YAML value under a sweep's `figures`: one of the three choices loads, anything else is a one-line
    ScenarioError naming the key (never another exception)."""
    import os

    import yaml
    from hypothesis import given, settings, strategies as st

    from hapamp_sim.config.sweep import FIGURES_CHOICES, load_sweep
    from hapamp_sim.errors import ScenarioError

    d = tmp_path_factory.mktemp("fuzz_figures")
    values = st.one_of(st.sampled_from(FIGURES_CHOICES), st.text(max_size=8), st.integers(), st.floats(),
                       st.booleans(), st.none(), st.lists(st.integers(), max_size=3))

    @settings(max_examples=int(os.environ.get("HAPAMP_FUZZ_EXAMPLES", 40)), deadline=None,
              derandomize=not os.environ.get("HAPAMP_FUZZ_RANDOM"))
    @given(values)
    def check(v):
        f = d / "s.yaml"
        f.write_text(yaml.safe_dump({"base": str(SBC), "figures": v}))
        try:
            sw = load_sweep(f)
        except ScenarioError as e:
            assert v not in FIGURES_CHOICES and "figures" in str(e) and "\n" not in str(e)
        else:
            assert sw.figures == v and (v is None or v in FIGURES_CHOICES)

    check()


def test_every_registered_figure_is_a_file_a_run_folder_may_hold():
    """A RUN_FIGURES entry whose file runfolder.FIGURE_FILES lacks would make its own folder unreplaceable."""
    files = [f.file for f in figs.RUN_FIGURES]
    assert len(set(files)) == len(files) and set(files) <= runfolder.FIGURE_FILES


# --------------------------------------------------------------------------- BLAS threads (fix15)
def _blas_threads():
    from threadpoolctl import threadpool_info
    return sorted({d["num_threads"] for d in threadpool_info() if d["user_api"] == "blas"})


def test_summary_is_the_same_on_one_and_on_several_blas_threads(two_runs, monkeypatch):
    """OpenBLAS threads the analysis's ~1e4-sample matrix-vector products by default, and the thread count
    changes the last bits of the sums: summarize runs every metric with BLAS on one thread whatever the
    caller's setting, so the summary is bit-identical for 1 and 4 threads, and the caller's setting is back
    afterwards."""
    from threadpoolctl import threadpool_limits

    from hapamp_sim.config.scenario import load_scenario
    from hapamp_sim.results import analysis, metrics
    from hapamp_sim.results.signals import Signals
    folder = two_runs[1]
    sig = Signals.from_npz(folder / "signals.npz")
    data = load_scenario(folder / "scenario.yaml").data
    seen = []
    spy = metrics.Metric(key="zz_blas_spy", label="", unit="", doc="",
                         compute=lambda run: seen.append(_blas_threads()) or 0.0)
    orig = metrics.registered
    monkeypatch.setattr(metrics, "registered", lambda: (*orig(), spy))
    got = {}
    for n in (1, 4):
        with threadpool_limits(limits=n, user_api="blas"):
            got[n] = json.dumps(analysis.to_jsonable(analysis.summarize(sig, data)), sort_keys=True)
            assert _blas_threads() == [n]  # restored
    assert seen == [[1], [1]]
    assert got[1] == got[4]


def test_nested_single_threaded_blas_restores_only_when_the_outer_one_ends():
    """A summarize inside an analysis already limited (api.run, a metric calling summarize) keeps one thread
    until the outermost limit ends, then the caller's setting is back. (Reference counting also covers
    analyses on several threads; OpenBLAS 0.3.31 does not reliably report a setting made from a non-main
    thread, so that case is not asserted here.)"""
    from threadpoolctl import threadpool_limits

    from hapamp_sim.results.analysis import single_threaded_blas
    with threadpool_limits(limits=2, user_api="blas"):
        with single_threaded_blas():
            with single_threaded_blas():
                assert _blas_threads() == [1]
            assert _blas_threads() == [1]
        assert _blas_threads() == [2]


# --------------------------------------------------------------------------- figures on two processes (forked)
from hapamp_sim.results import forked  # noqa: E402

needs_fork = pytest.mark.skipif(not forked.available(), reason="figures share a forked child on Linux, 2+ CPUs")


@pytest.mark.parametrize("costs", [[0.25, 0.2, 0.33, 0.2, 0.5], [1.0], [], [3.0, 1.0, 1.0, 1.0], [1.0] * 7])
def test_split_gives_each_job_once_and_balances_within_the_largest(costs):
    mine, theirs = forked.split(costs)
    assert sorted(mine + theirs) == list(range(len(costs)))
    assert mine == sorted(mine) and theirs == sorted(theirs)
    load = [sum(costs[i] for i in mine), sum(costs[i] for i in theirs)]
    # LPT: the two loads differ by at most one job's cost (the last one placed)
    assert abs(load[0] - load[1]) <= max(costs, default=0.0) + 1e-12


def _read(folder):
    return runfolder.read_run(folder)


def _changed(folder):
    """The run's changes its scenario.yaml records (results/labels.py): the titles hapamp run drew."""
    from hapamp_sim.results import labels
    return labels.read_comment((Path(folder) / "scenario.yaml").read_text())


def _pngs(folder: Path) -> dict:
    return {p.name: p.read_bytes() for p in sorted((folder / runfolder.FIGURES).glob("*.png"))}


@needs_fork
def test_figures_on_two_processes_are_the_files_one_process_draws(two_runs, tmp_path):
    """`hapamp run` (two_runs: cli.main) shares the figures with a forked child; one process draws the same bytes."""
    with_f = two_runs[0]
    signals, data, summary = _read(with_f)
    figs.draw_figures(tmp_path, signals, data, summary, processes=1, changed=_changed(with_f))
    assert _pngs(tmp_path) == _pngs(with_f) and len(_pngs(tmp_path)) == len(figs.RUN_FIGURES)


@needs_fork
def test_a_child_that_fails_leaves_its_share_to_the_parent(two_runs, tmp_path, monkeypatch):
    import os

    signals, data, summary = _read(two_runs[0])
    parent = os.getpid()
    real = figs.figure_fft  # fft is the child's (forked.split of RUN_FIGURES' costs)
    assert "fft.png" in [figs.RUN_FIGURES[i].file for i in forked.split([f.cost for f in figs.RUN_FIGURES])[1]]

    def fft_fails_in_the_child(signals_, data_, path, *a, **k):
        if os.getpid() != parent:  # half-written, then a failure: the file is there but not whole
            Path(path).write_bytes(b"partial")
            raise RuntimeError("child fails")
        return real(signals_, data_, path, *a, **k)

    monkeypatch.setattr(figs, "figure_fft", fft_fails_in_the_child)
    figs.draw_figures(tmp_path, signals, data, summary, processes=2, changed=_changed(two_runs[0]))
    assert _pngs(tmp_path) == _pngs(two_runs[0])


@needs_fork
def test_a_parent_failure_kills_the_child_and_raises(two_runs, tmp_path, monkeypatch):
    import os
    import time

    signals, data, summary = _read(two_runs[0])
    parent, pid_file = os.getpid(), tmp_path / "child.pid"

    def position_in_the_child_hangs(*a, **k):  # position is the child's, psd the parent's
        if os.getpid() != parent:
            pid_file.write_text(str(os.getpid()))
            time.sleep(60)
        raise AssertionError("position drawn in the parent")

    def psd_fails(*a, **k):
        deadline = time.monotonic() + 30
        while not pid_file.exists() and time.monotonic() < deadline:  # the child is in its share
            time.sleep(0.01)
        raise RuntimeError("parent fails")

    monkeypatch.setattr(figs, "figure_position", position_in_the_child_hangs)
    monkeypatch.setattr(figs, "figure_psd", psd_fails)
    t0 = time.monotonic()
    with pytest.raises(RuntimeError, match="parent fails"):
        figs.draw_figures(tmp_path, signals, data, summary, processes=2)
    assert time.monotonic() - t0 < 30  # not the child's 60 s: it was killed, not waited for
    child = int(pid_file.read_text())
    with pytest.raises(ProcessLookupError):  # killed and reaped: no such process (no zombie either)
        os.kill(child, 0)


def test_api_run_loads_the_kernel_before_the_loop_and_its_thread(monkeypatch):
    """The kernel load (numba, GIL held) comes first, then the work beside the loop, then the loop; the loop's
    wall time is the loop's."""
    from hapamp_sim import api
    from hapamp_sim.loop import engines, fastloop

    if not fastloop.available():
        pytest.skip("the compiled engine is not available")
    calls = []
    real_load, real_loop = fastloop.load, engines.run_loop
    monkeypatch.setattr(fastloop, "load", lambda setup: (calls.append("load"), real_load(setup))[1])
    monkeypatch.setattr(engines, "run_loop", lambda setup, engine, **k: (calls.append("loop"),
                                                                     real_loop(setup, engine, **k))[1])
    from hapamp_sim.config.scenario import load_scenario

    sc = load_scenario(SBC, overrides={"duration": 3, "analysis.settle_time": 0.5, "surface.wavelength": 2.5e-3})
    _, wall = api.simulate_scenario(sc, "compiled", before_loop=lambda: calls.append("before"))
    assert calls == ["load", "before", "loop"] and wall > 0


@pytest.mark.parametrize("thread", [False, True])
def test_leave_runs_atexit_flushes_and_exits_with_the_code(thread):
    """exits.leave: the console scripts' exit without the interpreter's teardown; atexit handlers run and
    buffered output comes out; with another thread alive it is the normal exit (which waits for it)."""
    code = textwrap.dedent(f"""
        import atexit, sys, threading, time
        from hapamp_sim.exits import leave
        atexit.register(lambda: print("atexit ran"))
        if {thread}:
            threading.Thread(target=lambda: (time.sleep(0.2), print("thread done"))).start()
        sys.stdout.write("buffered ")
        leave(3)
    """)
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60,
                       env={**__import__("os").environ, "PYTHONUNBUFFERED": ""})
    assert r.returncode == 3, r.stderr
    assert r.stdout.startswith("buffered ") and "atexit ran" in r.stdout
    assert ("thread done" in r.stdout) == thread


@needs_fork
def test_the_child_dies_with_a_killed_parent(tmp_path):
    """A command killed outright (SIGKILL: no handler runs) takes its figure child with it (PR_SET_PDEATHSIG)."""
    import os
    import signal
    import time

    pid_file = tmp_path / "child.pid"
    script = textwrap.dedent(f"""
        import os, time
        from hapamp_sim.results import forked
        parent = os.getpid()
        def do(job):
            if os.getpid() != parent:
                open({str(pid_file)!r}, "w").write(str(os.getpid()))
            time.sleep(120)
        forked.run([0, 1], do, [1.0, 1.0], lambda job: False, processes=2)
    """)
    proc = subprocess.Popen([sys.executable, "-c", script])
    try:
        deadline = time.monotonic() + 60
        while not pid_file.exists() or not pid_file.read_text():
            assert proc.poll() is None and time.monotonic() < deadline
            time.sleep(0.01)
        child = int(pid_file.read_text())
        proc.kill()
        proc.wait()

        def gone() -> bool:  # no such process, or a zombie waiting for init to reap it
            try:
                return Path(f"/proc/{child}/stat").read_text().split(")")[-1].split()[0] in ("Z", "X")
            except FileNotFoundError:
                return True
        deadline = time.monotonic() + 10
        while not gone():
            assert time.monotonic() < deadline, "the child outlived its killed parent"
            time.sleep(0.01)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
        if pid_file.exists() and pid_file.read_text():
            try:
                os.kill(int(pid_file.read_text()), signal.SIGKILL)
            except ProcessLookupError:
                pass
