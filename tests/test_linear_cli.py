"""`hapamp linear` (spec section 9): the folder, linear.json, linear.npz, the API's python-control objects,
the run summary's bandwidth keys and report.md's warning.

The loop itself is hapamp_sim.linear's (tests/test_linear_loop.py checks it against the simulation); here the
writing out is checked: every file there, the spec's keys present, no NaN, the numbers equal to the loop's own
(a second route: python-control's evaluation of the StateSpace the API returns), bad input exit 2.
"""
from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

from hapamp_sim import api, cli
from hapamp_sim.config.scenario import load_scenario
from hapamp_sim.results import metrics, report_md

REPO = Path(__file__).resolve().parents[1]
SBC1 = REPO / "scenarios" / "paper" / "sbc_surface1.yaml"

SPEC_KEYS = ("stable", "spectral_radius", "neutral_modes", "min_damping_ratio", "slowest_decay_rate_per_s",
             "at_surface_frequency.position_scale", "at_surface_frequency.force_scale",
             "at_surface_frequency.force_phase_deg", "amplification.bandwidth_hz",
             "amplification.force_bandwidth_hz")


def _no_nan(text: str):
    def bad(c):
        raise AssertionError(f"linear.json holds {c}")
    return json.loads(text, parse_constant=bad)


@pytest.fixture(scope="module")
def linear_dir(tmp_path_factory):
    out = tmp_path_factory.mktemp("lin") / "sbc1"
    assert cli.main(["linear", str(SBC1), "--out", str(out)]) == 0
    return out


def test_folder_files_and_keys(linear_dir, capsys):
    names = {p.name for p in linear_dir.iterdir()}
    assert names == {".hapamp-run", "scenario.yaml", "versions.json", "linear.json", "linear.npz", "figures"}
    assert (linear_dir / "figures" / "bode.png").stat().st_size > 10_000
    doc = _no_nan((linear_dir / "linear.json").read_text())
    for k in SPEC_KEYS:
        assert metrics.get(doc, k, "absent") != "absent", k
    assert isinstance(doc["stable"], bool)
    assert 0.0 <= doc["at_surface_frequency"]["force_phase_deg"] < 360.0
    assert doc["model"]["friction"].startswith("viscous part only")
    assert json.loads((linear_dir / ".hapamp-run").read_text())["kind"] == "linear"
    # the resolved scenario is stored: it loads back to the same scenario
    assert load_scenario(linear_dir / "scenario.yaml") == load_scenario(SBC1)


def test_numbers_agree_with_python_control(linear_dir):
    """linear.json's surface-frequency numbers against python-control's own evaluation of the StateSpace that
    load_linear reads back: the same transfer by two routes, so they agree to round-off (1e-9 relative; the
    loop's condition number near 0.5 Hz, |zI - A| ~ 1e-4 for the slow modes, leaves ~1e-12)."""
    doc = json.loads((linear_dir / "linear.json").read_text())
    ss = api.load_linear(linear_dir)
    assert list(ss.input_labels)[:1] == ["surface_height"] and "f_m_hat" in ss.output_labels
    f = doc["surface_frequency_hz"]
    z = np.exp(2j * np.pi * f * ss.dt)
    H = np.asarray(ss(z))  # (outputs, inputs)
    o, i = list(ss.output_labels), list(ss.input_labels)
    w = 2 * np.pi * f
    resp = {k: H[o.index(k), i.index("surface_height")] + 1j * w * H[o.index(k), i.index("surface_rate")]
            for k in ("x_m", "x_r", "f_m_hat", "f_r_hat")}
    pos = abs(resp["x_m"] / resp["x_r"])
    rf = resp["f_m_hat"] / resp["f_r_hat"]
    at = doc["at_surface_frequency"]
    assert pos == pytest.approx(at["position_scale"], rel=1e-9)
    assert abs(rf) == pytest.approx(at["force_scale"], rel=1e-9)
    assert math.degrees(np.angle(rf)) % 360 == pytest.approx(at["force_phase_deg"], abs=1e-7)


def test_npz_is_the_built_loop(linear_dir):
    """linear.npz holds exactly the matrices build() makes (bit for bit), and the API's StateSpace too."""
    import hapamp_sim.linear as lin
    sc = load_scenario(SBC1)
    loop = lin.build(sc)
    ss = api.load_linear(linear_dir / "linear.npz")
    for name in "ABCD":
        assert np.array_equal(getattr(ss, name), getattr(loop, name)), name
    assert list(ss.state_labels) == list(loop.state_names)
    direct = api.linear_model(sc)
    assert np.array_equal(direct.A, loop.A) and direct.dt == loop.dt
    assert list(direct.output_labels) == list(loop.output_names)


def test_load_linear_refuses_a_foreign_file(tmp_path):
    p = tmp_path / "x.npz"
    np.savez(p, A=np.eye(2))
    with pytest.raises(ValueError, match="not a linear.npz"):
        api.load_linear(p)


def test_summary_printed(linear_dir, tmp_path, capsys):
    out = tmp_path / "again"
    assert cli.main(["linear", str(SBC1), "--out", str(out)]) == 0
    text = capsys.readouterr().out
    assert f"wrote {out}" in text
    for k in ("stable", "amplification.bandwidth_hz", "amplification.force_bandwidth_hz",
              "at_surface_frequency.force_scale"):
        assert k in text


def test_default_folder_and_replace(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    assert cli.main(["linear", str(SBC1)]) == 0
    made = list((tmp_path / "runs").iterdir())
    assert len(made) == 1 and made[0].name.startswith("sbc_surface1-linear-")
    # a complete linear folder is replaced; nothing else is left beside it
    assert cli.main(["linear", str(SBC1), "--set", "controller.kp=1400", "--out", str(made[0])]) == 0
    assert load_scenario(made[0] / "scenario.yaml")["controller.kp"] == 1400.0
    assert sorted(p.name for p in (tmp_path / "runs").iterdir()) == [made[0].name]


def assert_exit2(capsys, argv, *needles):
    assert cli.main(argv) == 2
    err = capsys.readouterr().err
    assert "Traceback" not in err and err.startswith("error: ")
    for n in needles:
        assert n in err, (n, err)


def test_bad_input_exit_2(tmp_path, capsys):
    assert_exit2(capsys, ["linear", str(SBC1), "--set", "observer.dob_cutof=3"], "observer.dob_cutof")
    assert_exit2(capsys, ["linear", str(SBC1), "--set", "contact.stiffness=-1"], "contact.stiffness")
    assert_exit2(capsys, ["linear", str(tmp_path / "nope.yaml")], "nope.yaml")
    mine = tmp_path / "mine"
    mine.mkdir()
    (mine / "thesis.tex").write_text("keep")
    assert_exit2(capsys, ["linear", str(SBC1), "--out", str(mine)], "not a complete hapamp linear folder")
    assert (mine / "thesis.tex").read_text() == "keep"
    # a run folder is not a linear folder: not replaced
    run = tmp_path / "run"
    run.mkdir()
    (run / ".hapamp-run").write_text(json.dumps({"package": "hapamp-sim", "version": "x", "format": 1}))
    (run / "summary.json").write_text("{}")
    assert_exit2(capsys, ["linear", str(SBC1), "--out", str(run)], "run folder, not a linear folder")
    assert sorted(p.name for p in run.iterdir()) == [".hapamp-run", "summary.json"]
    assert not any(p.name.startswith(".") and "tmp" in p.name for p in tmp_path.iterdir())


# --------------------------------------------------------------------------- the run summary's keys
class _Run:
    def __init__(self, data):
        self.scenario = data


def test_summary_keys_are_the_linear_models():
    """The two registered metrics return analyse()'s bandwidths of the run's scenario, computed once."""
    import hapamp_sim.linear as lin
    sc = load_scenario(SBC1)
    run = _Run(sc.data)
    m = {x.key: x for x in metrics.registered()}
    bw = m["amplification.bandwidth_hz"].compute(run)
    fbw = m["amplification.force_bandwidth_hz"].compute(run)
    amp = lin.analyse(lin.build(sc), sc)["amplification"]
    assert (bw, fbw) == (amp["bandwidth_hz"], amp["force_bandwidth_hz"])
    assert run._cache[("linear",)][2] is None


def test_summary_keys_null_with_reason_where_no_model(monkeypatch):
    """The model's refusal (a ValueError) becomes null keys and its reason; an error of another kind (a bug)
    is not swallowed."""
    from hapamp_sim.linear import analysis, loop as lin_loop

    def refuses(values):
        raise ValueError("not in contact at the operating point")

    monkeypatch.setattr(lin_loop, "build", refuses)
    bw, fbw, why = analysis.run_bandwidths(load_scenario(SBC1))
    assert bw is None and fbw is None and why == "ValueError: not in contact at the operating point"

    def breaks(values):
        raise TypeError("a bug")

    monkeypatch.setattr(lin_loop, "build", breaks)
    with pytest.raises(TypeError, match="a bug"):
        analysis.run_bandwidths(load_scenario(SBC1))


def test_report_warns_above_a_bandwidth(tmp_path):
    summary = {"scenario": "s", "controller": "sbc", "surface_frequency_hz": 2.0, "position_scale_target": 3.0,
               "force_scale_target": 3.0, "amplification": {"bandwidth_hz": 41.0, "force_bandwidth_hz": 1.04}}
    w = report_md.bandwidth_warnings(summary)
    assert len(w) == 1 and "force scale is not beta here" in w[0] and "1.04 Hz" in w[0]
    summary["amplification"]["bandwidth_hz"] = 0.0  # already off s_x at 0.1 Hz
    assert len(report_md.bandwidth_warnings(summary)) == 2
    summary["surface_frequency_hz"] = 0.5
    summary["amplification"] = {"bandwidth_hz": 41.0, "force_bandwidth_hz": 1.04}
    assert report_md.bandwidth_warnings(summary) == []
    summary["amplification"] = {"bandwidth_hz": None, "force_bandwidth_hz": None}  # no model: no warning
    summary["surface_frequency_hz"] = 5.0
    assert report_md.bandwidth_warnings(summary) == []
    summary["amplification"]["force_bandwidth_hz"] = 1.0
    report_md.write_report_md(tmp_path, summary, {"controller": {"position_scale": 3, "force_scale": 3}})
    assert "force scale is not beta here" in (tmp_path / "report.md").read_text()


def test_a_scenario_the_model_refuses_exit_1_nothing_written(tmp_path, monkeypatch, capsys):
    """The model's own refusal (a route it does not cover) is one line, exit 1 (not bad input), no folder."""
    from hapamp_sim.linear import outputs

    class Refuses:
        @staticmethod
        def build(values):
            raise ValueError("no linear form for this route")

    monkeypatch.setattr(outputs, "core", lambda: Refuses)
    out = tmp_path / "lin"
    assert cli.main(["linear", str(SBC1), "--out", str(out)]) == 1
    err = capsys.readouterr().err
    assert "Traceback" not in err and len(err.strip().splitlines()) == 1
    assert "the linear model cannot be built" in err and "no linear form for this route" in err
    assert list(tmp_path.iterdir()) == []
