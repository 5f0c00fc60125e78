"""docs/contract.md's generated tables can't go stale: the logged signals (loop.layout.SIGNALS) and the
summary.json keys (the metrics registry), each between its markers."""
from __future__ import annotations

import subprocess
import sys

import pytest

from conftest import REPO
from hapamp_sim.loop import layout
from hapamp_sim.results import doctables, metrics

CONTRACT = REPO / "docs" / "contract.md"
STALE = f"docs/contract.md is out of date: run `{doctables.COMMAND}`"


@pytest.mark.parametrize("name", list(doctables.TABLES))
def test_contract_tables_are_generated(name):
    text = CONTRACT.read_text(encoding="utf-8")
    table = doctables.between(text, name)
    assert table is not None, f"docs/contract.md lacks the {name} table markers"
    assert table.strip() == doctables.TABLES[name]().strip(), STALE
    assert doctables.render(text) == text, STALE


def test_signals_table_follows_the_declared_signals(monkeypatch):
    rows = [ln for ln in doctables.signals_table().splitlines()[2:]]
    assert rows == [f"| `{n}` | {u or '-'} | {d} |" for n, u, d in layout.SIGNALS]
    text = CONTRACT.read_text(encoding="utf-8")
    monkeypatch.setattr(layout, "SIGNALS", layout.SIGNALS + (("x_new", "m", "a new signal"),))
    assert doctables.between(text, "SIGNALS").strip() != doctables.signals_table().strip()  # the check bites
    assert "| `x_new` | m | a new signal |" in doctables.render(text)


def test_summary_table_has_every_registered_key():
    table = doctables.summary_table()
    keys = [ln.split("`")[1] for ln in table.splitlines()[2:]]
    assert keys == [m.key for m in metrics.registered()]


def test_update_command(tmp_path):
    text = CONTRACT.read_text(encoding="utf-8")
    begin, end = doctables.markers("SIGNALS")
    stale = tmp_path / "contract.md"
    stale.write_text(text.replace(doctables.between(text, "SIGNALS"), "\nold\n"), encoding="utf-8")
    run = lambda *a: subprocess.run([sys.executable, "-m", "hapamp_sim.results.doctables", *a],  # noqa: E731
                                    capture_output=True, text=True, cwd=REPO)
    r = run("--update", str(stale))
    assert r.returncode == 0 and r.stdout.startswith("updated"), r.stderr
    assert stale.read_text(encoding="utf-8") == text
    assert run("--update", str(stale)).stdout.endswith("is up to date\n")
    bare = tmp_path / "bare.md"
    bare.write_text("no markers here\n")
    r = run("--update", str(bare))
    assert r.returncode == 2 and r.stderr.count("\n") == 1 and "markers" in r.stderr
    assert bare.read_text() == "no markers here\n"
    r = run()
    assert r.returncode == 0 and "| `x_m_enc` |" in r.stdout and "| `position_scale_realized` |" in r.stdout
