"""The metrics registry changes no output: summary.json, report.md's table, the CLI's summary lines and the
batch's sweep panels are what the hand-kept lists made before the registry (commit 27f378d).

The expectations are that commit's code, kept here verbatim as the reference (``_main_*``): its summarize
body, its report table, its ``SUMMARY_FIELDS`` printing and its batch ``METRICS`` / ``_TARGETS``. They
run on the same signals as today's code, so the comparison is exact (bytes of summary.json and report.md,
printed lines) on any machine, and one short paper run goes through ``hapamp run`` end to end.

Only the old keys are frozen: a metric added through the registry (docs/architecture.md, "a new summary metric": "nothing else
changes") may put new keys, report rows, CLI lines and sweep panels anywhere, but the old ones keep their
values, their formatting and their order among themselves (a subsequence of today's), and old report rows,
CLI lines and panels stay exactly as they were.
"""
from __future__ import annotations

import json
import math

import numpy as np
import pytest

from conftest import PAPER
from hapamp_sim import batch, cli
from hapamp_sim.dotted import flatten
from hapamp_sim.results import analysis, figures, metrics, report_md, runfolder
from hapamp_sim.results.analysis import find_peak, relative_response, rms, sample_rate, wrap180
from hapamp_sim.version import versions
from hapamp_sim.results.signals import Signals

from test_report import scenario, synthetic_run


# --------------------------------------------------------------------------- 27f378d, verbatim
def _main_block(x_m, x_r, f_m, f_r, fs, f_surf, s_x, beta, textured):
    if textured:
        ps, pp = relative_response(x_m, x_r, fs, f_surf)
        fsc, fp = relative_response(f_m, f_r, fs, f_surf)
        pp = wrap180(pp)
    else:
        ps = pp = fsc = fp = math.nan
    return {
        "position_scale_realized": ps,
        "position_phase_deg": pp,
        "force_scale_realized": fsc,
        "force_phase_deg": fp,
        "position_tracking_rms": rms(x_m - s_x * x_r),
        "force_tracking_rms": rms(f_m + beta * f_r),
    }


def _main_summarize(signals, scenario_data):
    """27f378d's summarize after its checks (the checks are unchanged and tested in test_analysis)."""
    name = scenario_data["name"]
    kind = scenario_data["controller"]["kind"]
    s_x = float(scenario_data["controller"]["position_scale"])
    beta = float(scenario_data["controller"]["force_scale"])
    v = float(scenario_data["platform"]["velocity"])
    lam = float(scenario_data["surface"]["wavelength"])
    surface_kind = str(scenario_data["surface"]["kind"])
    fmin = float(scenario_data.get("analysis", {}).get("min_peak_frequency", 0.1))
    textured = surface_kind != "flat"
    f_surf = v / lam if textured else math.nan
    w = signals.window(signals.meta["t_steady_start"])
    n = len(w)
    duration = float(w.t[-1] - w.t[0]) if n > 1 else 0.0
    fs = sample_rate(w.t)

    def peaks(x):
        f, a = find_peak(x, fs, fmin)
        return {"peak_frequency_hz": f, "peak_amplitude": a}

    meas = _main_block(w["x_m_enc"], w["x_r_enc"], w["f_m"], w["f_r"], fs, f_surf, s_x, beta, textured)
    truth = _main_block(w["x_m"], w["x_r"], w["f_m_true"], w["f_r_true"], fs, f_surf, s_x, beta, textured)

    return {
        "scenario": name,
        "controller": kind,
        "surface_kind": surface_kind,
        "surface_frequency_hz": f_surf,
        "window_start": float(w.t[0]),
        "window_duration_s": duration,
        "window_samples": n,
        "sample_rate_hz": fs,
        "position_scale_target": s_x,
        "force_scale_target": beta,
        "master": {"position": peaks(w["x_m_enc"]), "force": peaks(w["f_m"])},
        "replica": {"position": peaks(w["x_r_enc"]), "force": peaks(w["f_r"])},
        **meas,
        "contact_lost_fraction": float(np.mean(w["f_contact"] <= 0.0)),
        "force_bias": {side: float(np.mean(w[f"f_{s}"]) - np.mean(w[f"f_{s}_true"]))
                       for side, s in (("master", "m"), ("replica", "r"))},
        "force_gain": {side: (relative_response(w[f"f_{s}"], w[f"f_{s}_true"], fs, f_surf)[0] if textured
                              else math.nan) for side, s in (("master", "m"), ("replica", "r"))},
        "truth": truth,
        "versions": versions(),
    }


def _main_get(d, dotted, default=None):
    cur = d
    for part in dotted.split("."):
        if not isinstance(cur, dict) or part not in cur:
            return default
        cur = cur[part]
    return cur


def _main_fmt(v, unit="", scale=1.0, digits=4):
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return "n/a"
    if isinstance(v, (int, float)) and not isinstance(v, bool):
        return f"{v * scale:.{digits}g}{(' ' + unit) if unit else ''}"
    return str(v)


def _main_report_rows(summary, scenario_data):
    g = lambda k: _main_get(summary, k)  # noqa: E731
    _fmt = _main_fmt
    kind = g("controller")
    s_x = _main_get(scenario_data, "controller.position_scale")
    beta = _main_get(scenario_data, "controller.force_scale")
    f_surf = g("surface_frequency_hz")
    paper_f = "paper: 0.5 Hz (surface 1), 1 Hz (surface 2)"
    peak_claim = {"sbc": "the surface frequency, amplitude 3 x replica (Figs. 11c, 12)",
                  "position": "the surface frequency (Fig. 10c)",
                  "force": "0.5 Hz not prominent (Fig. 9c)"}.get(kind, "")
    return [
        ("surface frequency v / lambda", _fmt(f_surf, "Hz"), paper_f),
        ("master position peak", _fmt(g("master.position.peak_frequency_hz"), "Hz") + ", "
         + _fmt(g("master.position.peak_amplitude"), "mm", 1e3), peak_claim),
        ("replica position peak", _fmt(g("replica.position.peak_frequency_hz"), "Hz") + ", "
         + _fmt(g("replica.position.peak_amplitude"), "mm", 1e3), "the surface: 0.3 mm amplitude"),
        ("master force peak", _fmt(g("master.force.peak_frequency_hz"), "Hz") + ", "
         + _fmt(g("master.force.peak_amplitude"), "N"), ""),
        ("replica force peak", _fmt(g("replica.force.peak_frequency_hz"), "Hz") + ", "
         + _fmt(g("replica.force.peak_amplitude"), "N"), ""),
        ("position scale realised abs(X_m / X_r)", _fmt(g("position_scale_realized")),
         f"target s_x = {_fmt(s_x)}" + (" (paper: 3, held by position control and SBC)" if kind != "force"
                                        else " (paper: force control fails it)")),
        ("position phase X_m vs X_r", _fmt(g("position_phase_deg"), "deg"), "0 deg"),
        ("force scale realised abs(F_m / F_r)", _fmt(g("force_scale_realized")),
         f"target beta = {_fmt(beta)}" + (" (paper: position control only partly)" if kind == "position"
                                         else " (paper: 3)")),
        ("force phase F_m vs F_r", _fmt(g("force_phase_deg"), "deg"), "180 deg (action-reaction, Fig. 11b)"),
        ("position tracking rms x_m - s_x x_r", _fmt(g("position_tracking_rms"), "mm", 1e3), "0"),
        ("force tracking rms f_m + beta f_r", _fmt(g("force_tracking_rms"), "N"), "0"),
        ("contact lost fraction", _fmt(g("contact_lost_fraction")), "0"),
        ("force bias RFOB - true, master / replica",
         " / ".join(_fmt(g(f"force_bias.{s}"), "N") for s in ("master", "replica")),
         "0 when the f_error model and K_fn are right"),
        ("force gain abs(F_RFOB / F_true), master / replica",
         " / ".join(_fmt(g(f"force_gain.{s}")) for s in ("master", "replica")),
         "1 (a force-constant error makes it K_fn / K_f,true)"),
        ("truth: position scale / force scale / force phase",
         " / ".join(_fmt(g(k)) for k in ("truth.position_scale_realized", "truth.force_scale_realized",
                                         "truth.force_phase_deg")), "from true x_m, x_r, f_m, f_r"),
    ]


_MAIN_SUMMARY_FIELDS = (
    "surface_frequency_hz", "master.position.peak_frequency_hz", "position_scale_realized",
    "force_scale_realized", "force_phase_deg", "position_tracking_rms", "force_tracking_rms",
    "contact_lost_fraction", "force_bias.master", "force_bias.replica",
)


def _main_cli_lines(summary):
    """The old fields' console lines, as issue 30 prints them: 4 significant digits and the registry's unit
    (yes/no for a flag); a null one (skipped here) says n/a with its reason (test_null_cli_lines_say_why)."""
    units = {m.key: m.unit for m in metrics.registered()}
    lines = []
    for key in _MAIN_SUMMARY_FIELDS:
        v = metrics.get(summary, key)
        if v is None or (isinstance(v, float) and not math.isfinite(v)):
            continue
        if isinstance(v, bool):
            text = "yes" if v else "no"
        elif isinstance(v, float):
            text = f"{v:.4g}" + (f" {units[key]}" if units[key] else "")
        else:
            text = str(v)
        lines.append(f"  {key:<36s} {text}")
    return lines


_MAIN_METRICS = (
    ("position_scale_realized", "position scale |X_m|/|X_r|"),
    ("force_scale_realized", "force scale |F_m|/|F_r|"),
    ("force_phase_deg", "force phase (deg)"),
    ("master.position.peak_frequency_hz", "master x peak (Hz)"),
    ("position_tracking_rms", "x tracking rms (m)"),
    ("force_tracking_rms", "f tracking rms (N)"),
    ("contact_lost_fraction", "contact lost fraction"),
)
_MAIN_TARGETS = {"position_scale_realized": "position_scale_target", "force_scale_realized": "force_scale_target",
                 "master.position.peak_frequency_hz": "surface_frequency_hz"}

#: summary.json's flattened keys at 27f378d, in order (results.csv's summary columns follow it).
_MAIN_KEYS = (
    "scenario", "controller", "surface_kind", "surface_frequency_hz", "window_start", "window_duration_s",
    "window_samples", "sample_rate_hz", "position_scale_target", "force_scale_target",
    "master.position.peak_frequency_hz", "master.position.peak_amplitude",
    "master.force.peak_frequency_hz", "master.force.peak_amplitude",
    "replica.position.peak_frequency_hz", "replica.position.peak_amplitude",
    "replica.force.peak_frequency_hz", "replica.force.peak_amplitude",
    "position_scale_realized", "position_phase_deg", "force_scale_realized", "force_phase_deg",
    "position_tracking_rms", "force_tracking_rms", "contact_lost_fraction",
    "force_bias.master", "force_bias.replica", "force_gain.master", "force_gain.replica",
    "truth.position_scale_realized", "truth.position_phase_deg", "truth.force_scale_realized",
    "truth.force_phase_deg", "truth.position_tracking_rms", "truth.force_tracking_rms",
    "versions.package", "versions.mujoco", "versions.numpy", "versions.scipy", "versions.matplotlib",
    "versions.python",
)


def _json(summary) -> str:
    """summary.json's text, as report.write_run writes it."""
    return json.dumps(analysis.to_jsonable(summary), indent=2, allow_nan=False) + "\n"


def _table(rows):
    return [f"| {a} | {b} | {c} |" for a, b, c in rows]


def _is_subsequence(old, new) -> bool:
    """Every item of old appears in new, in the same order (new may hold others in between)."""
    it = iter(new)
    return all(any(x == y for y in it) for x in old)


def _old_only(summary, prefix=""):
    """summary with only the keys of 27f378d (_MAIN_KEYS, flattened), in summary's own order."""
    out = {}
    for k, v in summary.items():
        key = prefix + k
        if isinstance(v, dict):
            sub = _old_only(v, key + ".")
            if sub:
                out[k] = sub
        elif key in _MAIN_KEYS:
            out[k] = v
    return out


def _assert_old_summary(summary, expected):
    """summary holds every old key, in the old order among themselves, with the old values to the bit and
    the old JSON formatting (summary.json's bytes once the new keys are left out)."""
    flat = tuple(flatten(summary))
    assert tuple(k for k in flat if k in _MAIN_KEYS) == _MAIN_KEYS
    assert _json(_old_only(summary)) == _json(expected)


def _assert_old_table(md, old_rows):
    """report.md's table: the header, then rows among which the old rows are, exactly and in order."""
    head = "| quantity | this run | paper / target |\n| --- | --- | --- |\n"
    assert head in md
    rows = md.split(head, 1)[1].split("\n\n", 1)[0].split("\n")
    assert all(r.startswith("| ") and r.endswith(" |") for r in rows), rows
    assert _is_subsequence(_table(old_rows), rows), (rows, _table(old_rows))


# --------------------------------------------------------------------------- synthetic runs (fast)
CASES = [dict(kind="sbc"), dict(kind="position"), dict(kind="force"), dict(kind="sbc", wavelength=5e-3)]


def _lose_contact(sig: Signals) -> Signals:
    """The same record with the contact force exactly 0 on the troughs (a tip that leaves the surface)."""
    data = {k: sig[k] for k in sig.names}
    data["f_contact"] = np.where(sig["f_r"] < 0.8, 0.0, sig["f_r"])
    return Signals(sig.t, data, dict(sig.units), meta=dict(sig.meta))


@pytest.mark.parametrize("flat", [False, True])
@pytest.mark.parametrize("case", CASES + [dict(kind="sbc", lost=True)])
def test_summary_report_cli_and_batch_as_before(tmp_path, case, flat):
    case = dict(case)
    lost = case.pop("lost", False)
    scen = scenario(**case)
    if flat:
        scen["surface"]["kind"] = "flat"
    sig = synthetic_run(scen)
    if lost:
        sig = _lose_contact(sig)
        assert 0.3 < analysis.summarize(sig, scen)["contact_lost_fraction"] < 0.7
    summary = analysis.summarize(sig, scen)
    expected = _main_summarize(sig, scen)
    _assert_old_summary(summary, expected)  # the old keys: nesting, order, values to the bit, formatting
    assert _is_subsequence(_main_report_rows(expected, scen), metrics.report_rows(summary, scen))
    md = report_md.write_report_md(tmp_path, summary, scen).read_text()
    _assert_old_table(md, _main_report_rows(expected, scen))
    lines = cli._summary_lines(summary, scen)
    assert _is_subsequence(_main_cli_lines(expected), lines), lines


def test_registry_views_hold_the_old_hand_lists():
    assert _is_subsequence(_MAIN_SUMMARY_FIELDS, metrics.cli_fields())
    assert _is_subsequence(_MAIN_METRICS, batch.METRICS)
    targets = {m.key: m.target for m in metrics.batch_panels() if m.target}
    assert {k: targets.get(k) for k in _MAIN_TARGETS} == _MAIN_TARGETS


def test_write_report_md_unchanged_around_the_table(tmp_path):
    scen = scenario()
    sig = synthetic_run(scen)
    summary = analysis.summarize(sig, scen)
    (tmp_path / "figures").mkdir()  # report.md links the figures it finds (tests/test_overhead.py: none)
    for f in figures.RUN_FIGURES:
        (tmp_path / "figures" / f.file).write_bytes(b"")
    md = report_md.write_report_md(tmp_path, summary, scen).read_text()
    head = (f"# Run report: {scen['name']} (sbc controller)\n\nSurface: sinusoid, analysis window "
            f"{_main_fmt(summary['window_start'], 's')} + {_main_fmt(summary['window_duration_s'], 's')} "
            f"({summary['window_samples']} samples). Positions are encoder readings, forces RFOB estimates, as "
            "in the paper.\n\n## What this run shows\n\n")
    assert md.startswith(head)  # issue 30: the run's verdicts open the report, the paper's claim follows them
    paper = ("\nPaper, Section V (what the paper claims, not what this run shows): Fig. 11: both reproduced: x_m = "
             "3 x_r, f_m = -3 f_r (phase 180 deg), peak at the surface frequency.\n\n| quantity | this run | "
             "paper / target |\n| --- | --- | --- |\n")
    assert paper in md and md.index(paper) > len(head)
    rows = md[md.index(paper) + len(paper):].split("\n\n", 1)
    assert rows[1].startswith("## (a) Position response\n")
    _assert_old_table(md, _main_report_rows(_main_summarize(sig, scen), scen))


# --------------------------------------------------------------------------- one short paper run, end to end
def test_hapamp_run_outputs_as_before(tmp_path, capsys):
    """sbc_surface1 for 3 s (2.5 mm wavelength, 2 Hz): the run folder and the printed lines."""
    out = tmp_path / "run"
    rc = cli.main(["run", str(PAPER / "sbc_surface1.yaml"), "--set", "duration=3", "--set",
                   "analysis.settle_time=0.5", "--set", "surface.wavelength=2.5e-3", "--out", str(out)])
    printed = capsys.readouterr().out.splitlines()
    assert rc == 0
    text = (out / "summary.json").read_text()
    summary = json.loads(text)
    sig = Signals.from_npz(out / "signals.npz")
    scen = runfolder.load_yaml_text((out / "scenario.yaml").read_text())
    expected = _main_summarize(sig, scen)
    assert text == _json(summary)  # written as ever (to_jsonable, indent 2)
    _assert_old_summary(summary, expected)
    flat = list(flatten(summary))
    assert flat[-2:] == ["wall_time_s", "engine"]  # added by api.run, last
    assert isinstance(summary["wall_time_s"], float) and summary["engine"] in ("compiled", "reference")
    assert printed[0] == f"wrote {out}" and _is_subsequence(_main_cli_lines(expected), printed[1:]), printed
    md = (out / "report.md").read_text()
    _assert_old_table(md, _main_report_rows(json.loads(_json(expected)), scen))
