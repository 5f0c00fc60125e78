"""Paper regression (spec section 6): the four paper scenarios at full duration.

Claims checked, each from the paper's section V and the spec:
- SBC master position peak at the surface frequency: 0.50 +- 0.02 Hz (surface 1),
  1.00 +- 0.02 Hz (surface 2);
- SBC position scale within 5 % of 3 and force phase within 20 deg of 180;
- the ranking: the force controller fails position (realised scale off by > 50 %),
  the position controller fails force (realised force scale off by > 50 %),
  the SBC holds both (position within 5 %, force scale within 50 % and phase within 20 deg).
"""
import json

import pytest

from conftest import PAPER
from hapamp_sim import api, load_scenario

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def paper_runs(tmp_path_factory):
    out = tmp_path_factory.mktemp("paper")
    runs = {}
    for name in ("sbc_surface1", "sbc_surface2", "position_surface1", "force_surface1"):
        res = api.run(load_scenario(PAPER / f"{name}.yaml"), out=out / name)
        runs[name] = res
    return runs


def _off(x, target):
    return abs(x / target - 1.0)


@pytest.mark.parametrize("name, f_surface", [("sbc_surface1", 0.5), ("sbc_surface2", 1.0)])
def test_sbc_reproduces_surface(paper_runs, name, f_surface):
    s = paper_runs[name].summary
    assert s["surface_frequency_hz"] == pytest.approx(f_surface, rel=1e-12)
    assert s["master"]["position"]["peak_frequency_hz"] == pytest.approx(f_surface, abs=0.02)
    assert s["replica"]["position"]["peak_frequency_hz"] == pytest.approx(f_surface, abs=0.02)
    assert _off(s["position_scale_realized"], 3.0) < 0.05
    assert abs(s["force_phase_deg"] - 180.0) < 20.0
    # The replica follows the 0.3 mm texture and the master shows it amplified 3x: 0.9 mm.
    assert s["replica"]["position"]["peak_amplitude"] == pytest.approx(0.3e-3, rel=0.05)
    assert s["master"]["position"]["peak_amplitude"] == pytest.approx(0.9e-3, rel=0.05)
    assert s["contact_lost_fraction"] == 0.0


def test_ranking_of_section_v(paper_runs):
    force = paper_runs["force_surface1"].summary
    position = paper_runs["position_surface1"].summary
    sbc = paper_runs["sbc_surface1"].summary
    # Force controller: mirrors force, fails position.
    assert _off(force["position_scale_realized"], 3.0) > 0.5
    assert _off(force["force_scale_realized"], 3.0) < 0.5
    # Position controller: mirrors position, fails force.
    assert _off(position["position_scale_realized"], 3.0) < 0.05
    assert _off(position["force_scale_realized"], 3.0) > 0.5
    # SBC holds both.
    assert _off(sbc["position_scale_realized"], 3.0) < 0.05
    assert _off(sbc["force_scale_realized"], 3.0) < 0.5
    assert abs(sbc["force_phase_deg"] - 180.0) < 20.0
    # And the texture is prominent in the master position only where position is reproduced
    # (the paper's Fig. 9(c) remark): the force controller's master peak is a small fraction.
    assert force["master"]["position"]["peak_amplitude"] < 0.2 * sbc["master"]["position"]["peak_amplitude"]


def test_run_folders_are_complete(paper_runs):
    for name, res in paper_runs.items():
        d = res.out_dir
        for f in ("scenario.yaml", "summary.json", "signals.npz", "report.md", "figures/position.png",
                  "figures/force.png", "figures/fft.png"):
            assert (d / f).is_file(), (name, f)
        summary = json.loads((d / "summary.json").read_text())
        assert summary["scenario"] == name
        assert set(summary["versions"]) >= {"package", "mujoco", "numpy"}
        # The resolved scenario reproduces the run's inputs.
        assert load_scenario(d / "scenario.yaml") == res.scenario


@pytest.mark.parametrize("name", ["sbc_surface1", "sbc_surface2"])
def test_sbc_force_scale_follows_the_common_mode_closed_form(paper_runs, name):
    """Why the SBC force scale is not exactly beta: the common-mode law xdd_C = -C_f f_C needs
    f_C = w^2 X_C / C_f to move the texture (X_C = X_m + beta X_r), so
    |F_m| / |F_r| = beta |F_m| / |F_m - w^2 X_C / C_f|. The remainder is the observers' finite
    bandwidth (w / g ~ 1-2 %) and the DOB's residual, hence 3 %."""
    import math

    from hapamp_sim.results import analysis
    res = paper_runs[name]
    w = res.signals.window(res.signals.meta["t_steady_start"])
    fs = analysis.sample_rate(w.t)
    f = res.summary["surface_frequency_hz"]
    X_m, X_r, F_m = (analysis.dtft(w[n], fs, f) for n in ("x_m_enc", "x_r_enc", "f_m"))
    beta, cf = res.scenario["controller.force_scale"], res.scenario["controller.cf"]
    omega = 2 * math.pi * f
    predicted = beta * abs(F_m) / abs(F_m - omega**2 * (X_m + beta * X_r) / cf)
    assert res.summary["force_scale_realized"] == pytest.approx(predicted, rel=0.03)
    assert abs(predicted / beta - 1) > 0.05  # the effect is real at the paper gains, not noise
