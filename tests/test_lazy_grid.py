"""Large grids are expanded lazily: the count comes from the grid's shape, the first case is resolved
alone, `--dry-run` prints at once, a batch resolves cases as its workers take them (with resume,
duplicates and invalid cases recorded as in the eager path: tests/test_batch.py)."""
from __future__ import annotations

import csv
import json
import subprocess
import sys
from pathlib import Path

from conftest import PAPER, REPO
from hapamp_sim import batch
from hapamp_sim.batch import case, run
from hapamp_sim.config import sweep

BASE = PAPER / "sbc_surface1.yaml"
# 10^6 cases: six axes of ten values (each value valid on its own and in combination).
MILLION = "".join(f"  {k}: [{', '.join(str(v0 * (1 + i / 100)) for i in range(10))}]\n" for k, v0 in [
    ("controller.kp", 1500.0), ("controller.kd", 1000.0), ("controller.cf", 1.0),
    ("observer.dob_cutoff", 300.0), ("observer.rfob_cutoff", 300.0), ("operator.force", 2.4)])


def write_sweep(folder: Path, body: str) -> Path:
    p = folder / "sweep.yaml"
    p.write_text(f"base: {BASE}\n" + body)
    return p


def test_a_million_case_grid_is_counted_from_its_shape_and_resolved_one_case_at_a_time(tmp_path, monkeypatch):
    sw = sweep.load_sweep(write_sweep(tmp_path, "grid:\n" + MILLION))
    assert sw.n_cases == 10**6
    calls = []
    real = sweep._resolve
    monkeypatch.setattr(sweep, "_resolve", lambda s, ov: calls.append(1) or real(s, ov))
    it = sweep.iter_cases(sw)
    first = next(it)
    assert len(calls) == 1 and first.valid and first.index == 0
    assert first.scenario["controller.kp"] == 1500.0 and first.scenario["operator.force"] == 2.4
    second = next(it)
    assert len(calls) == 2 and second.scenario["operator.force"] == 2.4 * 1.01  # the last key is fastest


def test_iter_cases_is_expand():
    for p in sorted((REPO / "scenarios" / "sweeps").glob("*.yaml")):
        sw = sweep.load_sweep(p)
        lazy = list(sweep.iter_cases(sw))
        assert [(c.id, c.origin, c.swept) for c in lazy] == [(c.id, c.origin, c.swept) for c in sweep.expand(sw)]
        assert len(lazy) == sw.n_cases


def test_dry_run_of_a_million_cases_prints_at_once_and_warns_once(tmp_path):
    p = write_sweep(tmp_path, "grid:\n" + MILLION)
    proc = subprocess.Popen([sys.executable, "-m", "hapamp_sim.cli", "batch", str(p), "--dry-run"], cwd=REPO,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        header = proc.stdout.readline()
        first = proc.stdout.readline()
    finally:
        proc.kill()
        _, err = proc.communicate(timeout=60)
    assert header.startswith("sweep sweep: 1000000 case(s) (duplicates not yet known) from ")
    assert "to run" in first and "controller.kp=1500" in first
    warnings = [line for line in err.splitlines() if line.startswith("warning:")]
    assert len(warnings) == 1 and "1000000 cases" in warnings[0] and str(batch.CASE_WARN) in warnings[0]


def fake_runner(task):
    """A case that 'runs' without simulating: a complete-looking folder and an ok record."""
    folder = Path(task.out_dir) / "cases" / task.case_id
    folder.mkdir(parents=True)
    (folder / "summary.json").write_text(json.dumps({"kp": task.scenario["controller.kp"]}) + "\n")
    with open(Path(task.out_dir).parent / "ran.log", "a") as f:
        f.write(task.case_id + "\n")
    return case.record(task.case_id, "ok", wall_time_s=0.0, summary={"kp": task.scenario["controller.kp"]})


LAZY = """\
set: {duration: 4.0, analysis.settle_time: 1.0, surface.wavelength: 5.0e-3}
grid: {controller.kp: [1400, 1500, 1500.0, 1600]}   # 1500.0 is the same case as 1500
cases:
  - {duration: 1.0}                                   # too short for the window: invalid after expansion
"""


def test_lazy_batch_records_every_case_once_and_resumes(tmp_path, monkeypatch):
    monkeypatch.setattr(run, "PRESCAN", 1)  # everything after the first distinct case is resolved lazily
    p = write_sweep(tmp_path, LAZY)
    out = tmp_path / "out"
    err = __import__("io").StringIO()
    res = batch.run_batch(p, out, workers=2, progress="lines", runner=fake_runner, stream=err)
    log = err.getvalue()
    assert res.exit_code == 1  # the invalid case
    assert res.counts == {"cases": 4, "ok": 3, "failed": 1, "pending": 0, "resumed": 0}
    assert "resolved as they run" in log and "1 case(s) resolve to the same scenario" in log
    with open(out / "results.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    assert [r["controller.kp"] for r in rows] == ["1400.0", "1500.0", "1600.0", "1500.0"]  # expansion order
    assert [r["status"] for r in rows] == ["ok", "ok", "ok", "failed"]
    assert (out / "failed" / f"{rows[3]['case']}.json").is_file()
    ran = (tmp_path / "ran.log").read_text().split()
    assert sorted(ran) == sorted(r["case"] for r in rows[:3])

    err = __import__("io").StringIO()
    res = batch.run_batch(p, out, workers=2, progress="lines", runner=fake_runner, stream=err)
    assert res.counts["resumed"] == 3 and res.counts["failed"] == 1 and res.counts["cases"] == 4
    assert (tmp_path / "ran.log").read_text().split() == ran  # nothing ran again
