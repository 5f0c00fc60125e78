"""A new summary metric is one registration (hapamp_sim.results.metrics), nothing else: a toy metric shows up
in summary.json, report.md's table, the batch's results.csv and sweep.png, and the CLI's summary, with its
value, label and unit; it goes away with its registration."""
from __future__ import annotations

import csv
import json
import struct
import subprocess
import sys

import numpy as np
import pytest

from conftest import PAPER
from hapamp_sim import batch, cli
from hapamp_sim.dotted import flatten
from hapamp_sim.results import analysis, metrics, report
from hapamp_sim.results.signals import Signals

from test_report import make_run

TOY = "toy.mean_contact_force"
SHORT = ["--set", "duration=3", "--set", "analysis.settle_time=0.5", "--set", "surface.wavelength=2.5e-3"]


def register_toy() -> None:
    """The whole recipe: the metric's declaration and its computation (mean contact force over the window)."""
    @metrics.metric(TOY, label="toy mean contact force", unit="N", doc="mean of f_contact over the window",
                    claim="the replica force reference", report=True, cli=True, batch=0.5,
                    target="force_scale_target", signals=("f_contact",))
    def _toy(run):
        return run.mean(run.w["f_contact"])


def toy_runner(task):
    """A batch worker with the toy registered (a spawned process imports the registry afresh)."""
    if TOY not in {m.key for m in metrics.registered()}:
        register_toy()
    return batch.run_case(task)


@pytest.fixture
def toy():
    register_toy()
    try:
        yield metrics.registered()[-1]
    finally:
        metrics.unregister(TOY)
    assert TOY not in {m.key for m in metrics.registered()}


def window_mean(sig: Signals, name: str) -> float:
    return float(np.mean(sig.window(sig.meta["t_steady_start"])[name]))


def png_height(path) -> int:
    data = open(path, "rb").read(24)
    return struct.unpack(">I", data[20:24])[0]


def test_toy_in_summary_and_report(tmp_path, toy):
    out, sig, summary, scen = make_run(tmp_path)
    value = window_mean(sig, "f_contact")
    assert summary["toy"]["mean_contact_force"] == value
    back = json.loads((out / "summary.json").read_text())
    assert list(back)[-1] == "toy" and back["toy"] == {"mean_contact_force": value}
    assert flatten(back)[TOY] == value
    md = (out / "report.md").read_text()
    assert f"| toy mean contact force | {value:.4g} N | the replica force reference |" in md
    # the report row sits after the registered rows before it (declaration order): last of the summary table
    # (the first table; the felt-profile section's ISO and defects tables follow the figures)
    lines = md.splitlines()
    start = next(i for i, ln in enumerate(lines) if ln.startswith("| quantity |"))
    end = next((i for i in range(start, len(lines)) if not lines[i].startswith("|")), len(lines))
    table = [ln for ln in lines[start:end] if "---" not in ln]
    assert table[-1].startswith("| toy mean contact force |")
    assert f"| `{TOY}` | N | mean of f_contact over the window | the replica force reference |" \
        in metrics.markdown_table()


def test_toy_gone_after_unregister(tmp_path):
    register_toy()
    metrics.unregister(TOY)
    _, _, summary, _ = make_run(tmp_path)
    assert "toy" not in summary and TOY not in metrics.cli_fields()
    assert TOY not in dict(batch.METRICS)


def test_registration_refuses_duplicates_and_nesting_clashes(toy):
    with pytest.raises(ValueError, match="already registered"):
        register_toy()
    for key in ("toy", "toy.mean_contact_force.x", "force_bias"):
        with pytest.raises(ValueError):
            metrics.metric(key, label="x", unit="", doc="x")(lambda run: 0.0)
    assert metrics.registered()[-1] is toy


def test_a_metric_on_a_signal_the_log_lacks_is_a_clear_error(tmp_path):
    from hapamp_sim.errors import SimulationError
    from test_report import scenario, synthetic_run

    metrics.metric("toy_new", label="toy", unit="", doc="x", signals=("x_new",))(lambda run: run.mean(run.w["x_new"]))
    try:
        assert metrics.needed_signals()[-1] == "x_new"
        scen = scenario()
        with pytest.raises(SimulationError, match="signals lack x_new, needed by the analysis"):
            analysis.summarize(synthetic_run(scen), scen)
    finally:
        metrics.unregister("toy_new")


def test_toy_in_cli_summary(tmp_path, capsys, toy):
    out = tmp_path / "run"
    assert cli.main(["run", str(PAPER / "sbc_surface1.yaml"), *SHORT, "--out", str(out)]) == 0
    printed = capsys.readouterr().out.splitlines()
    value = window_mean(Signals.from_npz(out / "signals.npz"), "f_contact")
    assert json.loads((out / "summary.json").read_text())["toy"]["mean_contact_force"] == value
    assert printed[-1] == f"  {TOY:<36s} {value:.4g} N"  # last: declared last; 4 digits and its unit (issue 30)
    assert 0.5 < value < 1.5  # about the replica force reference, 0.8 N


def test_toy_in_batch_results_and_sweep_figure(tmp_path, toy):
    assert batch.METRICS[0] == (TOY, "toy mean contact force (N)")  # rank 0.5: the first row of panels
    sweep = tmp_path / "sweep.yaml"
    sweep.write_text(f"base: {PAPER / 'sbc_surface1.yaml'}\n"
                     "set: {duration: 3.0, analysis.settle_time: 0.5, surface.wavelength: 2.5e-3}\n"
                     "grid:\n  controller.position_scale: [2, 3]\n")
    out = tmp_path / "batch"
    res = batch.run_batch(sweep, out, workers=1, progress="none", runner=toy_runner)
    assert res.exit_code == 0
    with open(out / "results.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == 2
    for row in rows:
        case = out / row["folder"]
        value = window_mean(Signals.from_npz(case / "signals.npz"), "f_contact")
        assert float(row[TOY]) == value
        assert json.loads((case / "summary.json").read_text())["toy"]["mean_contact_force"] == value
    # sweep.png has one more row of panels (2 inches at 100 dpi) than without the toy
    with_toy = png_height(out / "sweep.png")
    metrics.unregister(TOY)
    try:
        table = [{k: (float(v) if k in dict(batch.METRICS) else v) for k, v in r.items()} for r in res.rows]
        without = png_height(batch.sweep_figure(table, res.swept_keys, tmp_path / "without.png"))
    finally:
        register_toy()
    assert with_toy - without == 200


def test_registry_and_doc_tables_are_light_to_import():
    """The batch's parent and the docs generator read the registry without numpy (or anything heavy)."""
    from test_architecture import _loaded_after

    assert _loaded_after("hapamp_sim.results.metrics", "hapamp_sim.results.doctables") == []
    code = ("import sys, json\nfrom hapamp_sim.results import metrics, doctables\nfrom hapamp_sim import batch\n"
            "metrics.cli_fields(); batch.METRICS; doctables.signals_table(); doctables.summary_table()\n"
            "print(json.dumps([m for m in ('numpy', 'numba', 'mujoco', 'scipy', 'matplotlib') if m in sys.modules]))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert json.loads(out.stdout.strip().splitlines()[-1]) == []
