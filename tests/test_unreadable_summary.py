"""A run folder whose summary.json is corrupt (truncated, not JSON, not UTF-8, not a mapping): one clear line,
never a traceback.

- ``runfolder.read_summary`` raises the project's one-line ScenarioError naming the file and what is wrong;
- a resumed batch reports such a case as failed (exit 1) with that line and how to run it again, resumes the
  others, leaves the folder as it is (the batch never deletes it) and does not rerun it, on the eager path and
  on the lazy one (more than PRESCAN cases);
- ``hapamp compare`` on such a folder: exit 2, one line naming the folder and summary.json.
"""
from __future__ import annotations

import csv
import io
import json
from pathlib import Path

import pytest

from hapamp_sim import batch, cli
from hapamp_sim.batch import run
from hapamp_sim.errors import ScenarioError
from hapamp_sim.results import runfolder

from test_lazy_grid import fake_runner, write_sweep
from test_run_folder import base_run, copy_run, one_error_line, tree  # noqa: F401  (base_run: a fixture)

SPOILS = {
    "truncated": b'{"scenario": "x", "controll',
    "empty": b"",
    "not_utf8": b'{"scenario": "\xff\xfe"}',
    "a_list": b"[1, 2]\n",
}


@pytest.mark.parametrize("spoil", SPOILS, ids=list(SPOILS))
def test_read_summary_says_which_file_and_what_is_wrong(tmp_path, spoil):
    (tmp_path / "summary.json").write_bytes(SPOILS[spoil])
    with pytest.raises(ScenarioError) as e:
        runfolder.read_summary(tmp_path)
    msg = str(e.value)
    assert msg.startswith(f"{tmp_path / 'summary.json'}: ") and "\n" not in msg
    assert ("not a mapping" if spoil == "a_list" else "unreadable: ") in msg
    if spoil == "truncated":
        assert "JSONDecodeError" in msg
    if spoil == "not_utf8":
        assert "UnicodeDecodeError" in msg


def test_read_summary_reads_a_good_one(tmp_path):
    (tmp_path / "summary.json").write_text('{"b": 1, "a": {"c": null}}\n')
    assert list(runfolder.read_summary(tmp_path).items()) == [("b", 1), ("a", {"c": None})]


GRID = "set: {duration: 4.0, analysis.settle_time: 1.0, surface.wavelength: 5.0e-3}\n" \
       "grid: {controller.kp: [1400, 1500, 1600]}\n"


@pytest.mark.parametrize("lazy", [False, True], ids=["eager", "lazy"])
def test_a_resumed_batch_reports_an_unreadable_summary_as_one_failed_case(tmp_path, monkeypatch, lazy):
    if lazy:
        monkeypatch.setattr(run, "PRESCAN", 1)  # the spoilt case is met while the workers take cases
    p = write_sweep(tmp_path, GRID)
    out = tmp_path / "out"
    res = batch.run_batch(p, out, workers=1, progress="lines", runner=fake_runner, stream=io.StringIO())
    assert res.exit_code == 0 and res.counts["ok"] == 3
    ran = (tmp_path / "ran.log").read_text().split()
    spoilt = sorted(ran)[1]
    bad = out / "cases" / spoilt / "summary.json"
    bad.write_bytes(SPOILS["truncated"])
    before = tree(out / "cases")

    err = io.StringIO()
    res = batch.run_batch(p, out, workers=1, progress="lines", runner=fake_runner, stream=err)
    assert "Traceback" not in err.getvalue()
    assert res.exit_code == 1
    assert res.counts == {"cases": 3, "ok": 2, "failed": 1, "pending": 0, "resumed": 2}
    assert (tmp_path / "ran.log").read_text().split() == ran  # nothing ran again, the spoilt one neither
    assert tree(out / "cases") == before  # its folder is left as it was
    with open(out / "results.csv", newline="") as f:
        rows = {r["case"]: r for r in csv.DictReader(f)}
    row = rows[spoilt]
    assert row["status"] == "failed" and row["error_kind"] == "error" and row["resumed"] == "false"
    assert row["error"].startswith(f"{bad}: unreadable: JSONDecodeError") and "\n" not in row["error"]
    assert f"remove {out / 'cases' / spoilt} to run the case again" in row["error"]
    doc = json.loads((out / "failed" / f"{spoilt}.json").read_text())
    assert doc["error"] == row["error"]
    assert all(rows[c]["status"] == "ok" and rows[c]["resumed"] == "true" for c in rows if c != spoilt)

    # once the user removes the folder, the next rerun runs the case again and the batch is whole
    import shutil
    shutil.rmtree(out / "cases" / spoilt)
    res = batch.run_batch(p, out, workers=1, progress="lines", runner=fake_runner, stream=io.StringIO())
    assert res.exit_code == 0 and res.counts["ok"] == 3 and res.counts["resumed"] == 2
    assert (tmp_path / "ran.log").read_text().split() == ran + [spoilt]
    assert not (out / "failed" / f"{spoilt}.json").exists()


def test_run_case_on_a_folder_with_an_unreadable_summary_is_a_failed_record(tmp_path):
    from hapamp_sim.batch import case

    folder = tmp_path / "cases" / "c1"
    folder.mkdir(parents=True)
    (folder / "summary.json").write_bytes(SPOILS["empty"])
    rec = case.run_case(case.CaseTask("c1", None, str(tmp_path)))
    assert rec["status"] == "failed" and rec["case"] == "c1"
    assert rec["error"].startswith(f"{folder / 'summary.json'}: unreadable: JSONDecodeError")


@pytest.mark.parametrize("spoil", ["truncated", "not_utf8"])
def test_compare_names_a_run_folder_with_an_unreadable_summary(tmp_path, capsys, base_run, spoil):
    good = copy_run(base_run, tmp_path / "good")
    bad = copy_run(base_run, tmp_path / "bad")
    (bad / "summary.json").write_bytes(SPOILS[spoil])
    before = tree(tmp_path)
    assert cli.main(["compare", str(good), str(bad), "--out", str(tmp_path / "fig.png")]) == 2
    line = one_error_line(capsys.readouterr().err, str(bad), "summary.json is unreadable")
    assert "Traceback" not in line
    assert tree(tmp_path) == before
