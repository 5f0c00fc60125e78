"""An imported profile of the paper's sine gives the sinusoid's scales (issue 11, "Done when").

The paper's surface 1 (A = 0.3 mm, lambda = 10 mm: h(u) = A sin(k u), so z(x) = -A sin(k x) along the travel
x = -u) is written as a profile file and run against the sinusoid kind itself, on the analytic route. The
profile kind's summary periodic keys are null (spec section 8: it has no characteristic period), so the
scales are computed here from the logged signals as the summary computes them for the sinusoid
(analysis.relative_response of x_m_enc / x_r_enc and f_m / f_r at v / lambda = 0.5 Hz), over the same
steady window of an integer number of periods.
"""
from __future__ import annotations

import math

import numpy as np
import pytest

from conftest import make_scenario
from test_mujoco_route import hfield_profile
from hapamp_sim import api
from hapamp_sim.blocks import model as model_mod
from hapamp_sim.blocks import surface as surf
from hapamp_sim.results.analysis import relative_response

A, LAM = 0.3e-3, 10e-3
DURATION = 7.0  # s: 3.5 periods at 0.5 Hz; the last 2 periods (4 s) are compared
PERIODS = 2
FILE_DX = 2e-6  # m: the file's spacing (linear resampling error A k^2 dx^2 / 8 = 1.5e-10 m)


def _write_sine(path, travel):
    x = np.arange(-10e-3, travel + 10e-3 + FILE_DX / 2, FILE_DX)
    z = -A * np.sin(2 * math.pi * x / LAM)
    np.savetxt(path, np.column_stack([x, z]), delimiter=",", header="x_m,z_m", comments="", fmt="%.17g")
    return str(path)


def _scales(run, f):
    """(|X_m / X_r|, |F_m / F_r|, |F_r|) at f (Hz) over the last PERIODS periods of the run."""
    fs = 1.0 / (run.t[1] - run.t[0])
    n = int(round(PERIODS / f * fs))
    sl = slice(len(run.t) - n, len(run.t))
    pos = relative_response(run["x_m_enc"][sl], run["x_r_enc"][sl], fs, f)[0]
    force = relative_response(run["f_m"][sl], run["f_r"][sl], fs, f)[0]
    fr = run["f_r"][sl]
    w = np.exp(-2j * math.pi * f * np.arange(n) / fs)
    return pos, force, abs(2.0 * np.dot(fr - fr.mean(), w) / n)


def test_profile_of_the_paper_sine_gives_the_sinusoids_scales(tmp_path):
    """Tolerance, from the table's own error. e = max |h_table(u) - A sin(k u)| over the travel (measured
    on a grid finer than the table: the file's linear resampling and the C1 Hermite table) + the table's
    stated locus lookup error: the locus is the profile dilated by the tip disc, which moves by no more
    than the profile does (sup norm), so the two runs' tip-centre paths differ by at most e. The
    fundamental of a perturbation bounded by e is at most 2 e, so X_r at 0.5 Hz moves by at most 2 e / A
    relative (the tip follows the surface there), and X_m, the loop's response to it, by as much again:
    |X_m/X_r| within 4 e / A relative. The contact force turns the path difference into at most k e
    (k = contact.stiffness, the positions held); its fundamental is at most 2 k e, on F_r and on F_m (the
    loop feeds F_r back), so |F_m/F_r| within 4 k e / |F_r(f)| relative."""
    sc0 = make_scenario(duration=DURATION)
    travel = sc0["platform.velocity"] * DURATION
    path = _write_sine(tmp_path / "surface1.csv", travel)
    runs = {}
    for name, over in (("sinusoid", {}), ("profile", {"surface__kind": "profile", "surface__file": path})):
        sc = make_scenario(duration=DURATION, **over)
        runs[name], _ = api.simulate_scenario(sc)
        if name == "profile":
            sp = surf.params(sc.data)
    assert sp.kind == surf.TABULATED and math.isnan(sp.period)
    u = np.linspace(-travel - 1e-3, 1e-3, 400_001)  # 0.09 um: about 1/20 of the table's spacing
    e = float(np.max(np.abs(surf.heights(sp, u) - A * np.sin(2 * math.pi / LAM * u)))) + sp.lookup_error
    assert e < 1e-8  # the table resolves the sine far below the contact's penetration (0.27 um)
    f = sc0["platform.velocity"] / LAM
    pos_s, force_s, fr_s = _scales(runs["sinusoid"], f)
    pos_p, force_p, _ = _scales(runs["profile"], f)
    k = sc0["contact.stiffness"]
    print(f"e {e:.3g} m; position {pos_s:.7f} / {pos_p:.7f} (tol {4 * e / A:.2g}); force {force_s:.7f} / "
          f"{force_p:.7f} (tol {4 * k * e / fr_s:.2g}); |F_r| {fr_s:.4g} N")  # shown with pytest -s
    assert abs(pos_p / pos_s - 1.0) <= 4.0 * e / A
    assert abs(force_p / force_s - 1.0) <= 4.0 * k * e / fr_s
    # the scales are the paper's: the sinusoid's own targets (a sanity check that the window is steady)
    assert abs(pos_s / sc0["controller.position_scale"] - 1.0) < 0.05


@pytest.mark.slow  # two 7 s mujoco runs: about 20 s on the shared VM
def test_profile_of_the_paper_sine_gives_the_sinusoids_position_scale_on_the_mujoco_route(tmp_path):
    """The same on the mujoco route (position scale only: MuJoCo's contact is rigid, 1.4e9 N/m per contact,
    so a force bound k e says nothing). The two hfields differ: the sinusoid's spans its bounds +-A
    (surface.hfield_samples) over a margin of one wavelength, the profile's its samples' own range over
    SURFACE_MARGIN, so their samples lie at other points. Both are piecewise linear; e = max |P_sin - P_prof|
    over the travel (+- the tip radius), measured on a grid 20 times finer than the hfields, is what the
    sphere's loci can differ by (the dilation moves by no more than the profile), and as above the position
    scale within 4 e / A relative. e is the faceting of either, up to dx^2 A k^2 / 8 = 0.15 um each."""
    sc0 = make_scenario(duration=DURATION)
    travel = sc0["platform.velocity"] * DURATION
    path = _write_sine(tmp_path / "surface1.csv", travel)
    runs, fields = {}, {}
    for name, over in (("sinusoid", {}), ("profile", {"surface__kind": "profile", "surface__file": path})):
        # 16 um: the validation's hfield rule for a file (64 of its 2 um samples, / 8), for both runs
        sc = make_scenario(duration=DURATION, contact__model="mujoco", contact__hfield_resolution=16e-6, **over)
        runs[name], _ = api.simulate_scenario(sc)
        _, m, info = model_mod.build(sc)
        fields[name] = hfield_profile(m, info)
    radius = sc0["replica.tip_radius"]
    u = np.arange(-travel - 2 * radius, 2 * radius, info.hfield_dx / 20)
    e = float(np.max(np.abs(np.interp(u, *fields["sinusoid"]) - np.interp(u, *fields["profile"]))))
    assert e < 2 * info.hfield_dx ** 2 * A * (2 * math.pi / LAM) ** 2 / 8 + 2 * A * 2.0 ** -23
    f = sc0["platform.velocity"] / LAM
    pos_s = _scales(runs["sinusoid"], f)[0]
    pos_p = _scales(runs["profile"], f)[0]
    print(f"mujoco: e {e:.3g} m; position {pos_s:.6f} / {pos_p:.6f}")  # shown with pytest -s
    assert abs(pos_p / pos_s - 1.0) <= 4.0 * e / A
