"""The multisine surface kind (spec section 8): a sum of sinusoids, through the same HARMONICS kernel.

- one component is the sinusoid, bit for bit, in every logged signal (both engines, analytic route);
- the dominant component (largest amplitude, on a tie the longest wavelength) gives the periodic summary
  keys; a surface with no period (flat) gives null there, and summary.json never holds NaN;
- the done-when criterion of issue 11: under the paper's SBC gains the master amplifies both components
  of a 0.5 Hz + 2 Hz multisine by s_x.
"""
import json
import math

import numpy as np
import pytest

from conftest import PAPER
from hapamp_sim import api, load_scenario
from hapamp_sim.blocks import surface
from hapamp_sim.results import analysis

# 0.5 Hz + 2 Hz at v = 10 mm/s: wavelengths 20 mm and 5 mm. Amplitudes of the paper's order (its surface 1 is
# 0.3 mm): 0.1 mm and 0.05 mm. The tip (radius 0.5 mm) follows them: tip_radius * sum A_i k_i^2 = 0.044 < 1.
V = 10e-3
LINES = ((0.5, 1e-4, 20e-3), (2.0, 5e-5, 5e-3))  # (Hz, amplitude m, wavelength m)
COMPONENTS = "[" + ", ".join(f"{{amplitude: {a!r}, wavelength: {lam!r}}}" for _, a, lam in LINES) + "]"
#: The window: 14 s holds 7 periods of 0.5 Hz and 28 of 2 Hz, and is a whole number of logged samples
#: (14 s / (35 us * 10) = 40000): both lines fall on exact DFT bins (no leakage between them).
WINDOW_S = 14.0


def _short(kind_set, duration=1.2):
    """A short run's overrides on the paper's surface-1 SBC scenario: start at 0.1 s, no settle window."""
    return ["duration=" + repr(duration), "platform.start_time=0.1", "analysis.settle_time=0.0",
            f"platform.velocity={V!r}"] + kind_set


@pytest.mark.parametrize("engine", ["compiled", "reference"])
def test_one_component_is_the_sinusoid_bit_for_bit(engine):
    """A multisine of one component lowers to the sinusoid's kernel data (A, 2 pi / lambda, phase), so
    every logged signal is identical to the last bit: no tolerance."""
    base = PAPER / "sbc_surface1.yaml"
    sine = load_scenario(base, overrides=_short(["surface.amplitude=2e-4", "surface.wavelength=5e-3",
                                                 "surface.phase=0.3"]))
    multi = load_scenario(base, overrides=_short(
        ["surface.kind=multisine", "surface.components=[{amplitude: 2e-4, wavelength: 5e-3, phase: 0.3}]"]))
    assert list(surface.make_params(multi.data).data) == list(surface.make_params(sine.data).data)
    a, _ = api.simulate_scenario(sine, engine)
    b, _ = api.simulate_scenario(multi, engine)
    assert a.names == b.names and np.array_equal(a.t, b.t)
    for name in a.names:
        assert np.array_equal(a[name], b[name]), name


def test_dominant_component_tie_rule():
    """period: the largest amplitude's wavelength; on a tie the longest; NaN when all amplitudes are 0."""
    ms = {"surface": {"kind": "multisine", "components": [
        {"amplitude": 1e-4, "wavelength": 5e-3}, {"amplitude": 2e-4, "wavelength": 2e-3},
        {"amplitude": 1e-4, "wavelength": 9e-3}]}}
    assert surface.params(ms).period == 2e-3
    ms["surface"]["components"][1]["amplitude"] = 1e-4  # a three-way tie: the longest wavelength
    assert surface.params(ms).period == 9e-3
    assert surface.harmonics([1e-4, 1e-4], [9e-3, 5e-3], [0.0, 0.0]).period == 9e-3  # order does not matter
    assert math.isnan(surface.harmonics([0.0, 0.0], [9e-3, 5e-3], [0.0, 0.0]).period)
    # the sinusoid keeps its own wavelength whatever its amplitude
    assert surface.params({"surface": {"kind": "sinusoid", "amplitude": 0.0, "wavelength": 4e-3}}).period == 4e-3


@pytest.fixture(scope="module")
def multisine_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("multisine") / "run"
    sc = load_scenario(PAPER / "sbc_surface1.yaml", overrides=[
        "name=multisine_0p5_2hz", "duration=17", f"platform.velocity={V!r}", "surface.kind=multisine",
        f"surface.components={COMPONENTS}"])
    return api.run(sc, out=out)


def test_master_amplifies_both_components_by_s_x(multisine_run):
    """|X_m / X_r| at each line, from the encoder positions over the steady window, against s_x = 3.

    Tolerances: issue 11's done-when: at 0.5 Hz the paper regression's position tolerance (5 %,
    tests/test_paper.py: |position_scale_realized / 3 - 1| < 0.05), at 2 Hz 8 %. The replica must
    follow the surface for the ratio to mean amplification: |X_r| at each line within 5 % of the
    component's amplitude (the paper regression's tolerance on the replica's 0.3 mm)."""
    res = multisine_run
    sig, s_x = res.signals, res.scenario["controller.position_scale"]
    w = sig.window(sig.meta["t_steady_start"])
    fs = analysis.sample_rate(w.t)
    n = int(round(WINDOW_S * fs))
    assert n == 40000 and len(w) >= n  # the window fits in the run (17 s - about 2.5 s of start and settle)
    x_m, x_r = w["x_m_enc"][:n], w["x_r_enc"][:n]
    for (f, amp, lam), tol in zip(LINES, (0.05, 0.08)):
        assert V / lam == f
        assert abs(analysis.dtft(x_r, fs, f)) == pytest.approx(amp, rel=0.05)  # the tip follows
        ratio, phase = analysis.relative_response(x_m, x_r, fs, f)
        assert abs(ratio / s_x - 1.0) < tol, (f, ratio)
        assert min(phase, 360.0 - phase) < 5.0  # in phase: the master moves with the replica
    # the summary's periodic keys are the dominant component's (0.1 mm at 0.5 Hz)
    s = res.summary
    assert s["surface_frequency_hz"] == 0.5
    assert abs(s["position_scale_realized"] / s_x - 1.0) < 0.05
    assert abs(s["force_phase_deg"] - 180.0) < 20.0


def test_summary_json_has_no_nan_multisine(multisine_run):
    text = (multisine_run.out_dir / "summary.json").read_text()
    assert "NaN" not in text and "Infinity" not in text
    s = json.loads(text)
    assert s["surface_kind"] == "multisine"
    assert s["force_scale_realized"] is not None and s["truth"]["position_scale_realized"] is not None
    yaml_text = (multisine_run.out_dir / "scenario.yaml").read_text()
    assert "kind:                     multisine" in yaml_text
    assert load_scenario(multisine_run.out_dir / "scenario.yaml") == multisine_run.scenario


def test_flat_run_nulls_periodic_keys_and_records_the_file(tmp_path):
    """A surface without a period (flat; here a periodic profile file, the kind that owns surface.file, whose
    period the summary does not report either): surface_frequency_hz, the *_scale_realized and
    force_phase_deg keys are null (not NaN) in summary.json; the given surface.file is recorded in the run
    folder's scenario.yaml with its absolute path and SHA-256."""
    import hashlib
    import math

    prof = tmp_path / "scen" / "trace.csv"
    prof.parent.mkdir()
    prof.write_text("x_m,z_m\n" + "".join(f"{i * 1e-4!r},{1e-6 * math.sin(2 * math.pi * i / 100)!r}\n"
                                          for i in range(101)))
    scen = tmp_path / "scen" / "flat.yaml"
    scen.write_text((PAPER / "sbc_surface1.yaml").read_text())
    sc = load_scenario(scen, overrides=["surface.kind=profile", "surface.periodic=true", "duration=1.5",
                                        "analysis.settle_time=0.5", "surface.file=trace.csv"])
    res = api.run(sc, out=tmp_path / "run")
    text = (res.out_dir / "summary.json").read_text()
    assert "NaN" not in text and "Infinity" not in text
    s = json.loads(text)
    for key in ("surface_frequency_hz", "position_scale_realized", "force_scale_realized", "force_phase_deg",
                "position_phase_deg"):
        assert s[key] is None, key
        assert s["truth"].get(key, None) is None
    recorded = load_scenario(res.out_dir / "scenario.yaml")
    assert recorded["surface.file"] == str(prof.resolve())
    assert recorded["surface.file_sha256"] == hashlib.sha256(prof.read_bytes()).hexdigest()
    assert recorded == sc


def test_multisine_runs_on_the_mujoco_route():
    """The hfield of a two-component multisine is built and run (the routes' agreement on the tip trajectory,
    with its bound from the hfield sampling, is tests/test_mujoco_route.py's); every logged signal finite."""
    sc = load_scenario(PAPER / "sbc_surface1.yaml", overrides=_short(
        ["surface.kind=multisine", "contact.model=mujoco",
         "surface.components=[{amplitude: 1e-4, wavelength: 5e-3}, {amplitude: 5e-5, wavelength: 2.5e-3}]"]))
    sig, _ = api.simulate_scenario(sc)
    assert all(np.isfinite(sig[name]).all() for name in sig.names)
    assert math.isfinite(sig.meta["t_steady_start"])  # contact was made and the platform started
