"""An interrupted lazy sweep (more than batch.PRESCAN distinct cases): the counts on disk, in the
message and in the start line agree (review of the loaders branch, item 4)."""
from __future__ import annotations

import io
import json

import pytest

from conftest import PAPER
from hapamp_sim import batch, cli
from hapamp_sim.batch import case, executors, run

GRID = "base: {base}\nset: {{duration: 4.0, analysis.settle_time: 1.0, surface.wavelength: 5.0e-3}}\ngrid: {{seed: [{seeds}]}}\n"
SEEDS = list(range(20)) + [0, 1, 2, 3]  # 24 grid cases, 20 distinct: the 4 duplicates come last


def sweep(tmp_path):
    p = tmp_path / "lazy.yaml"
    p.write_text(GRID.format(base=PAPER / "sbc_surface1.yaml", seeds=", ".join(map(str, SEEDS))))
    return p


def test_an_interrupted_lazy_batch_writes_the_counts_it_reports(tmp_path, monkeypatch):
    monkeypatch.setattr(run, "PRESCAN", 4)
    taken = []

    def run_some(tasks, workers, runner, done, closing=None):
        """Fail 6 cases without running them, then a Ctrl-C."""
        for task in tasks:
            taken.append(task.case_id)
            done(task, case.record(task.case_id, "failed", error_kind="error", error="x", host=None, pid=None))
            if len(taken) == 6:
                raise KeyboardInterrupt

    monkeypatch.setattr(run, "run_local", run_some)
    err = io.StringIO()
    out = tmp_path / "out"
    with pytest.raises(KeyboardInterrupt):
        batch.run_batch(sweep(tmp_path), out, workers=1, progress="lines", stream=err)
    counts = json.loads((out / "results.json").read_text())["counts"]
    # 6 failed; 24 - 6 grid cases left, of which the 4 duplicates are not yet known: at most 18
    assert counts["failed"] == 6 and counts["ok"] == 0 and counts["pending"] == 18, counts
    assert "interrupted: 0 ok, 6 failed, at most 18 not run (duplicates not yet known)" in err.getvalue()
    assert "0 already complete of the first 5" in err.getvalue()


def test_a_dry_run_counts_a_small_sweep_without_its_duplicates(tmp_path, capsys, monkeypatch):
    assert cli.main(["batch", str(sweep(tmp_path)), "--dry-run"]) == 0
    head = capsys.readouterr().out.splitlines()[0]
    assert head.startswith("sweep lazy: 20 case(s) from "), head
    monkeypatch.setattr(run, "PRESCAN", 4)
    assert cli.main(["batch", str(sweep(tmp_path)), "--dry-run"]) == 0
    head = capsys.readouterr().out.splitlines()[0]
    assert head.startswith("sweep lazy: 24 case(s) (duplicates not yet known) from "), head


def test_the_dask_path_submits_a_bounded_window(monkeypatch):
    """Cases are resolved as results come back: never more than the window ahead (was: all at once)."""
    distributed = pytest.importorskip("distributed", reason="the [dask] extra is not installed")
    pulled, ahead = [], []

    def tasks():
        for i in range(40):
            pulled.append(i)
            yield batch.CaseTask(f"{i:012x}", None, "/nonexistent", "reference")

    def done(task, rec):
        ahead.append(len(pulled) - len(ahead) - 1)  # submitted but not yet reported

    with distributed.Client(processes=False, n_workers=1, threads_per_worker=1, dashboard_address=None) as client:
        executors.run_dask(tasks(), client, "inproc", _ok_runner, done, lambda text: None)
    assert len(ahead) == 40 and max(ahead) <= batch.DASK_WINDOW, ahead


def _ok_runner(task):
    return case.record(task.case_id, "ok")
