"""Details of the metrics registry: missing signals named in the log's order, a shared report row's claim,
and the run metadata (wall_time_s, engine) declared in the registry but filled by api.run."""
from __future__ import annotations

import pytest

from hapamp_sim.errors import SimulationError
from hapamp_sim.loop.layout import SIGNALS
from hapamp_sim.results import analysis, metrics
from hapamp_sim.results.signals import Signals

from test_report import scenario, synthetic_run


def _without(sig: Signals, *names) -> Signals:
    data = {k: sig[k] for k in sig.names if k not in names}
    return Signals(sig.t, data, {k: u for k, u in sig.units.items() if k not in names}, meta=dict(sig.meta))


def test_missing_signals_are_named_in_the_logs_row_order():
    scen = scenario()
    sig = _without(synthetic_run(scen), "f_r_true", "x_m_enc", "f_contact")
    log_order = [n for n, _, _ in SIGNALS if n in ("f_r_true", "x_m_enc", "f_contact")]
    with pytest.raises(SimulationError, match="signals lack " + ", ".join(log_order) + ", needed by"):
        analysis.summarize(sig, scen)
    for names in (("f_contact", "f_r_true", "x_m_enc", "zz_new"), ("zz_new", "x_m_enc", "f_r_true", "f_contact")):
        with pytest.raises(SimulationError) as e:  # whatever order they are asked in; undeclared ones last
            analysis._require(sig, *names)
        assert str(e.value) == f"signals lack {', '.join(log_order)}, zz_new, needed by the analysis"


def test_a_shared_report_row_shows_its_first_non_empty_claim():
    metrics.metric("toy_row.a", label="toy a", unit="", doc="x", report="toy row")(lambda run: 1.0)
    metrics.metric("toy_row.b", label="toy b", unit="", doc="x", report="toy row", claim="b's claim",
                   report_sep=", ")(lambda run: 2.0)
    metrics.metric("toy_row.c", label="toy c", unit="", doc="x", report="toy row", claim="c's claim")(
        lambda run: 3.0)
    try:
        rows = metrics.report_rows({"toy_row": {"a": 1.0, "b": 2.0, "c": 3.0}}, {})
        assert ("toy row", "1, 2 / 3", "b's claim") in rows
    finally:
        for k in ("a", "b", "c"):
            metrics.unregister(f"toy_row.{k}")
    replica = [m for m in metrics.registered() if m.key.startswith("replica.position.")]
    assert [m.claim for m in replica] == ["", "the surface: 0.3 mm amplitude"]  # the claim is the amplitude's


def test_run_metadata_is_declared_but_filled_by_api_run():
    meta = [m for m in metrics.registered() if m.run_meta]
    assert [(m.key, m.unit) for m in meta] == [("wall_time_s", "s"), ("engine", "")]
    keys = [m.key for m in metrics.registered()]
    assert keys[keys.index("versions") + 1:keys.index("versions") + 3] == ["wall_time_s", "engine"]
    table = metrics.markdown_table()
    assert "| `wall_time_s` | s | wall-clock time" in table and "| `engine` | - | the engine" in table
    scen = scenario()
    summary = analysis.summarize(synthetic_run(scen), scen)
    assert "wall_time_s" not in summary and "engine" not in summary and list(summary)[-1] == "versions"
    with pytest.raises(TypeError, match="run metadata"):
        meta[0].compute(None)
    assert not any(m.report or m.cli or m.batch is not None for m in meta)
