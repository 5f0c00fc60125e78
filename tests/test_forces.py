"""Honest forces: the RFOB's mean and texture forces against the truth, in closed loop.

The RFOB (observers.py) computes f_hat = LP[K_fn I_ref - M_n s v_est - f_error_model], LP = g_r/(s + g_r).
The plant (MuJoCo) obeys K_f I = M xdd + f_true + f_friction - F_g cos(theta) per side, where f_true is
the contact reaction (replica, tip-equivalent) or -f_h (master) and F_g = M g l_c / r (replica only).
So, in terms of the truth,

    f_hat = LP[(K_fn/K_f)(f_true + M xdd + B v + F_c sgn v - F_g cos th)
               - M_n s v_est - (B_m v_est + F_cm tanh(v_est/v_c) - F_gm cos th_enc)].

Mean over a window of length T_w: the identity mean(LP x) = mean(x) - (y_end - y_start)/(g_r T_w) for
the filter state y = f_hat + M_n g_r v_est gives the observer's lag over a finite window of a drifting
force (and the M_n s v_est term, quantisation noise included); the inertia term integrates to
(K_fn/K_f) M (v_end - v_start) / T_w. Both are part of the prediction; what is left is bounded by
    eps = [ptp(y) T + ptp(f_true) T + (K_fn/K_f) M 2 max|xdd| T] / T_w
(the Tustin sum's end terms, the one-period shift between I_ref and the force it balanced, and between
the velocities at the window's ends). Quantisation enters through v_est, whose noise is in y's ptp.
The texture component at the surface frequency follows the same expression with phasors, the filters at
their Tustin responses; the RFOB gain is |F_hat| / |F_true|, K_fn/K_f for a pure force-constant error.
Runs are 5 s at the full log rate (decimation 1: the mean identity holds sample by sample).
"""
import math

import numpy as np
import pytest

from conftest import make_scenario
from hapamp_sim.results import analysis, spectra
from hapamp_sim import api
from hapamp_sim.loop import simulate
from hapamp_sim.blocks.observers import COULOMB_VELOCITY, lowpass_coeffs
from hapamp_sim.blocks.sensors import pseudo_derivative_coeffs

BASE = dict(duration=5.0, platform__start="time", platform__start_time=0.5, analysis__settle_time=1.0,
            surface__wavelength=3e-3, log__decimation=1)  # 1.67 Hz: 5.8 surface periods in the window


def run(**kw):
    sc = make_scenario(**dict(BASE, **kw))
    sig, _ = api.simulate_scenario(sc)
    return sc, sig


def closed_form(sc, sig, side):
    """(measured mean bias, predicted mean bias, eps bound, measured gain, predicted gain, gain tolerance)."""
    w = sig.window(sig.meta["t_steady_start"])
    s = side[0]
    p = side + "."
    kr = sc[p + "nominal_force_constant"] / sc[p + "force_constant"]  # K_fn / K_f
    M, Mn = sc[p + "mass"], sc[p + "nominal_mass"]
    B, Fc = sc[p + "viscous_friction"], sc[p + "coulomb_friction"]
    Bm, Fcm = sc[p + "model_viscous_friction"], sc[p + "model_coulomb_friction"]
    T, gr = sc["control_period"], sc["observer.rfob_cutoff"]
    t, x = w.t, w["x_" + s]
    Tw = t[-1] - t[0] + T
    v = np.gradient(x, t)
    a = np.gradient(v, t)
    v_est = w["v_" + s]
    f_true, f_hat = w[f"f_{s}_true"], w[f"f_{s}"]
    if side == "replica":
        r = sc["replica.arm_radius"]
        c, c_enc = np.cos(x / r), np.cos(w["x_r_enc"] / r)
        Fg = M * sc["physics.gravity"] * sc["replica.com_distance"] / r
        Fgm = sc["replica.model_gravity_force"]
    else:
        c = c_enc = np.ones_like(x)
        Fg = Fgm = 0.0
    fric_true = B * v + Fc * np.sign(v)
    fric_model = Bm * v_est + Fcm * np.tanh(v_est / COULOMB_VELOCITY)
    # the inertia term integrates exactly to M (v_end - v_start) / T_w (true velocities, known here)
    # and the observer's lag over the finite window to (y_end - y_start) / (g_r T_w), y its filter state
    y = f_hat + Mn * gr * v_est
    pred_mean = (kr * (np.mean(f_true + fric_true - Fg * c) + M * (v[-1] - v[0]) / Tw)
                 - np.mean(fric_model - Fgm * c_enc) - (y[-1] - y[0]) / (gr * Tw))
    eps = (np.ptp(y) * T + np.ptp(f_true) * T + kr * M * 2 * np.max(np.abs(a)) * T) / Tw
    # Coulomb friction is F_c sgn(v) in the truth only where MuJoCo's friction constraint saturates; elsewhere
    # (stuck, or reversing) it may take any value in [-F_c, F_c]. The model's F_cm tanh(v_est / v_c) is exact:
    # it is what the RFOB computed from the logged v_est. The constraint's force is -d M (a_unc + b v)
    # clipped at +-F_c (a_ref = -b v, b = 2 / (d_max tau), tau = 2 timesteps (model.py), impedance d = 0.9,
    # d_max = 0.95: MuJoCo's default solimp; A = 1/M), with a_unc = a - f/M, |a_unc| <= |a| + F_c/M. So it
    # is -F_c sgn(v) wherever b |v| >= max|a| + F_c/M + F_c/(d M); v here (central differences of the
    # logged positions) is off the step's velocity by up to max|a| T.
    amax = np.max(np.abs(a))
    v_stick = (amax + Fc / M + Fc / (0.9 * M)) * (0.95 * 2 * sc["timestep"]) / 2 + amax * T
    stick = np.abs(v) < v_stick
    eps += 2 * kr * Fc * np.mean(stick)
    # texture component at the surface frequency
    fs = analysis.sample_rate(t)
    f0 = sc["platform.velocity"] / sc["surface.wavelength"]
    wj = 2 * math.pi * f0
    z = np.exp(1j * wj * T)
    la, lb = lowpass_coeffs(gr, T)
    LP = lb * (1 + 1 / z) / (1 - la / z)
    pa, pc = pseudo_derivative_coeffs(sc["observer.velocity_cutoff"], T)
    PD = pc * (1 - 1 / z) / (1 - pa / z)  # v_est / x_enc
    D = lambda q: analysis.dtft(q, fs, f0)  # noqa: E731
    Ft = D(f_true)
    terms = [kr * Ft, kr * M * D(a), kr * D(fric_true), -Mn * 1j * wj * PD * D(x), -D(fric_model)]
    P = LP * sum(terms)
    gain_meas, gain_pred = abs(D(f_hat)) / abs(Ft), abs(P) / abs(Ft)
    # Hann leakage of everything else in the window into the bin (analysis.py: < 1/(2 pi P (4P^2 - 1))
    # relative, P periods), and the one-period delay of I_ref (phase w T on each term).
    periods = (t[-1] - t[0]) * f0
    leak = 1.0 / (2 * math.pi * periods * (4 * periods**2 - 1))
    tol = (leak * (np.ptp(y) + kr * np.ptp(f_true)) + wj * T * sum(abs(q) for q in terms)) / abs(Ft)
    # the stick samples' true friction, off F_c sgn(v) by up to 2 F_c each: at most (2 / sum(w)) sum_stick(w) 2 F_c
    # in the Hann-weighted bin, plus the leakage of the linear trend the detrending takes out (an OLS line of a
    # sequence bounded by 2 F_c stays within 2.5 times that: ptp <= 10 F_c), through the RFOB's low-pass
    hann = spectra._hann(t.size)
    tol += kr * abs(LP) * (2 * np.sum(hann[stick]) / np.sum(hann) * 2 * Fc + leak * 10 * Fc) / abs(Ft)
    return f_hat.mean() - f_true.mean(), pred_mean - f_true.mean(), eps, gain_meas, gain_pred, tol


CASES = {
    "nominal": {},
    "masses": dict(replica__mass=0.212, master__mass=1.2),
    "force_constants": dict(replica__force_constant=8.87 * 1.1, master__force_constant=24.0 * 0.9),
    "viscous": dict(replica__viscous_friction=2.0, master__viscous_friction=3.0),
    "coulomb": dict(replica__coulomb_friction=0.05, master__coulomb_friction=0.1),
    "coulomb_modelled": dict(replica__coulomb_friction=0.05, master__coulomb_friction=0.1,
                             replica__model_coulomb_friction=0.05, master__model_coulomb_friction=0.1),
}


@pytest.mark.parametrize("case", sorted(CASES))
def test_rfob_mean_and_gain_match_closed_form(case):
    sc, sig = run(**CASES[case])
    for side in ("master", "replica"):
        bias, pred, eps, g_meas, g_pred, tol = closed_form(sc, sig, side)
        print(case, side, "bias-pred", bias - pred, "eps", eps, "gain-pred", g_meas - g_pred, "tol", tol)
        assert abs(bias - pred) <= eps, (case, side, bias, pred, eps)
        # the check resolves an f_error error of 1 % of the 0.8 N pressing force (the SBC's F_op / beta),
        # Coulomb cases included
        assert sc["controller.kind"] == "sbc"
        assert abs(bias - pred) + eps < 0.01 * sc["operator.force"] / sc["controller.force_scale"], (case, side, eps)
        assert abs(g_meas - g_pred) <= tol, (case, side, g_meas, g_pred, tol)


def test_summary_force_bias_and_gain_are_the_rfob_against_the_truth():
    sc, sig = run(**CASES["masses"])
    summ = analysis.summarize(sig, sc.data)
    w = sig.window(sig.meta["t_steady_start"])
    for side in ("master", "replica"):
        s = side[0]
        assert summ["force_bias"][side] == pytest.approx(np.mean(w[f"f_{s}"]) - np.mean(w[f"f_{s}_true"]),
                                                         rel=1e-12)
        bias, pred, eps, g_meas, g_pred, tol = closed_form(sc, sig, side)
        assert abs(summ["force_bias"][side] - pred) <= eps
        assert abs(summ["force_gain"][side] - g_pred) <= tol
    # the replica under-reads by the true arm's extra weight, (M - M_n) g l_c / r = 0.52 N
    assert summ["force_bias"]["replica"] == pytest.approx(-(0.212 - 0.106) * 9.81 * 0.025 / 0.05, abs=1e-3)


def test_controller_knows_only_nominal_and_model_values():
    """True masses, force constants and friction all differ from the nominal ones: the controller's
    parameters are the nominal values and the (default, nominal) f_error model; the plant is the truth."""
    sc = make_scenario(master__mass=1.0, replica__mass=0.2, master__force_constant=20.0,
                       replica__force_constant=10.0, master__viscous_friction=2.0, master__coulomb_friction=0.1,
                       replica__viscous_friction=1.0, replica__coulomb_friction=0.05, replica__com_distance=0.02)
    setup = simulate.prepare(sc)
    cp = setup.cp
    assert (cp.master.mn, cp.replica.mn, cp.master.kn, cp.replica.kn) == (0.643, 0.106, 24.0, 8.87)
    assert cp.law_m.gamma == cp.law_r.gamma == 0.106 / 0.643
    assert (cp.master.visc, cp.master.coul, cp.replica.visc, cp.replica.coul) == (0.0, 0.0, 0.0, 0.0)
    assert cp.replica.grav == pytest.approx(0.106 * 9.81 * 0.02 / 0.05, rel=1e-15)
    m = setup.model
    assert m.body_mass[m.body("master/carriage").id] == 1.0
    assert m.body_mass[m.body("replica/arm").id] == 0.2
    assert m.actuator_gear[setup.info.act_r, 0] == pytest.approx(10.0 * 0.05)
    # a model the user gives is used as given
    cp2 = simulate.prepare(sc.with_overrides({"replica.model_gravity_force": 0.3,
                                              "master.model_viscous_friction": 1.5})).cp
    assert (cp2.replica.grav, cp2.master.visc) == (0.3, 1.5)


def test_report_md_shows_force_bias_and_gain(tmp_path):
    from hapamp_sim.results import report_md
    sc, sig = run(**CASES["masses"])
    summ = analysis.summarize(sig, sc.data)
    text = report_md.write_report_md(tmp_path, summ, sc.data).read_text()
    row = next(line for line in text.splitlines() if line.startswith("| force bias"))
    assert f"{summ['force_bias']['replica']:.4g} N" in row and f"{summ['force_bias']['master']:.4g} N" in row
    row = next(line for line in text.splitlines() if line.startswith("| force gain"))
    assert f"{summ['force_gain']['master']:.4g}" in row
