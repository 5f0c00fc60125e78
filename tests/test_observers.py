"""DOB (1) and RFOB (2): discrete filters against their continuous transfer functions,
and the observers closed around a MuJoCo plant against known forces and masses."""
import math

import mujoco
import numpy as np
import pytest

from hapamp_sim.blocks.observers import f_error_model, lowpass_coeffs, lowpass_step, observer_step
from hapamp_sim.blocks.sensors import encoder_count, pseudo_derivative, pseudo_derivative_coeffs

T = 35e-6
G = 300.0
G_PD = 250.0


def test_lowpass_frequency_response_matches_continuous():
    """Impulse response of the Tustin low-pass vs g / (s + g).

    Tustin evaluates the continuous response at the warped frequency (2/T) tan(w T / 2)
    = w (1 + (w T)^2 / 12 + ...): exact against that to round-off, and within
    (w T)^2 / 12 of the unwarped continuous response.
    """
    a, b = lowpass_coeffs(G, T)
    n = 2**16
    y, u_prev, out = 0.0, 0.0, np.empty(n)
    for k in range(n):
        u = 1.0 if k == 0 else 0.0
        y = lowpass_step(y, u_prev, u, a, b)
        u_prev = u
        out[k] = y
    for w in (1.0, 30.0, 300.0, 3000.0):
        h = np.sum(out * np.exp(-1j * w * T * np.arange(n)))
        warped = 2.0 / T * math.tan(w * T / 2.0)
        assert abs(h - G / (1j * warped + G)) < 1e-12, w
        expected = G / (1j * w + G)
        assert abs(h - expected) / abs(expected) < (w * T) ** 2 / 12.0, w


def test_lowpass_dc_gain_is_one():
    a, b = lowpass_coeffs(G, T)
    assert 2 * b / (1 - a) == pytest.approx(1.0, rel=1e-15)


def test_observer_of_constant_force_input_reads_it():
    """At rest (v = 0) the observer is the low-pass of K I - f_error: a step reaches it."""
    a, b = lowpass_coeffs(G, T)
    st = np.zeros(2)
    for _ in range(int(0.1 / T)):  # 30 time constants
        f = observer_step(st, 0, 0.1, 0.0, -0.5, 0.643, 24.0, G, a, b)
    assert f == pytest.approx(24.0 * 0.1 + 0.5, rel=1e-12)


AXIS_XML = """
<mujoco>
  <option timestep="{h}" gravity="0 0 -9.81"/>
  <worldbody>
    <body>
      <joint name="x" type="{jtype}" axis="{axis}"/>
      <inertial pos="{com}" mass="{mass}" diaginertia="{inertia}"/>
    </body>
  </worldbody>
  <actuator><motor joint="x" gear="{gear}"/></actuator>
</mujoco>
"""


def _slide(mass):
    return mujoco.MjModel.from_xml_string(AXIS_XML.format(h=T, jtype="slide", axis="1 0 0", com="0 0 0",
                                                          mass=mass, inertia="1e-4 1e-4 1e-4", gear=24.0))


def _run_axis(model, n, kf_n, mass_n, force=None, accel_ref=None, use_dob=True, radius=None, grav=0.0,
              res=1e-7):
    """Robust acceleration control of one axis with DOB + RFOB on a MuJoCo plant.

    force(t): known external reaction force (N) applied to the axis (acts against +x);
    accel_ref(t): acceleration reference; default holds position with a PD.
    radius: hinge radius for a rotary axis (linear-equivalent quantities are r * theta etc.).
    Returns arrays t, f_ext_hat, qacc (true, linear-equivalent).
    """
    data = mujoco.MjData(model)
    a_pd, c_pd = pseudo_derivative_coeffs(G_PD, T)
    a_lp, b_lp = lowpass_coeffs(G, T)
    st = np.zeros(4)
    x_prev = v = i_prev = 0.0
    r = 1.0 if radius is None else radius
    out_t, out_f, out_a = np.empty(n), np.empty(n), np.empty(n)
    for k in range(n):
        t = k * T
        q = data.qpos[0]
        x = encoder_count(q, res, 0.0) * res * r
        v = pseudo_derivative(x, x_prev, v, a_pd, c_pd)
        x_prev = x
        fdis = observer_step(st, 0, i_prev, v, 0.0, mass_n, kf_n, G, a_lp, b_lp)
        ferr = f_error_model(v, math.cos(x / r), 0.0, 0.0, grav)
        fext = observer_step(st, 2, i_prev, v, ferr, mass_n, kf_n, G, a_lp, b_lp)
        a_ref = accel_ref(t) if accel_ref is not None else -(400.0 * x + 40.0 * v)
        i = (mass_n * a_ref + (fdis if use_dob else 0.0)) / kf_n
        i_prev = i
        data.ctrl[0] = i
        data.qfrc_applied[0] = -(force(t) if force is not None else 0.0) * r
        mujoco.mj_step(model, data)
        out_t[k], out_f[k], out_a[k] = t, fext, data.qacc[0] * r
    return out_t, out_f, out_a


def test_rfob_recovers_step_force_in_mujoco():
    """A 1 N reaction force step: after 20 observer time constants the estimate reads it within 2 %."""
    model = _slide(0.643)
    t, f, _ = _run_axis(model, int(0.4 / T), 24.0, 0.643, force=lambda t: 1.0 if t >= 0.1 else 0.0)
    tail = f[t > 0.3]
    assert np.mean(tail) == pytest.approx(1.0, rel=0.02)
    assert np.max(np.abs(tail - 1.0)) < 0.02


def test_rfob_recovers_sine_force_below_cutoff():
    """0.5 N at 5 Hz (31 rad/s, a tenth of g_r): amplitude within 2 %, lag as the low-pass predicts."""
    model = _slide(0.643)
    w = 2 * math.pi * 5.0
    t, f, _ = _run_axis(model, int(1.0 / T), 24.0, 0.643, force=lambda t: 0.5 * math.sin(w * t))
    m = t > 0.4
    basis = np.column_stack([np.sin(w * t[m]), np.cos(w * t[m]), np.ones(m.sum())])
    (s, c, _), *_ = np.linalg.lstsq(basis, f[m], rcond=None)
    amp, phase = math.hypot(s, c), math.atan2(c, s)
    assert amp == pytest.approx(0.5, rel=0.02)
    # The estimate is g_r / (s + g_r) of the force (and the pseudo-derivative adds a little more lag).
    assert phase == pytest.approx(-math.atan(w / G), abs=math.radians(3))


def test_rfob_with_gravity_model_reads_only_the_external_force():
    """Rotary arm with gravity: f_error's gravity term removes it; the known tip force remains."""
    r, m_eq, lc = 0.05, 0.106, 0.025
    J = m_eq * r * r
    model = mujoco.MjModel.from_xml_string(AXIS_XML.format(
        h=T, jtype="hinge", axis="-1 0 0", com=f"0 {lc} 0", mass=m_eq,
        inertia=f"{J - m_eq * lc * lc} {0.01 * J} {J - m_eq * lc * lc}", gear=8.87 * r))
    grav = m_eq * 9.81 * lc / r  # tip-equivalent gravity force at theta = 0
    t, f, _ = _run_axis(model, int(0.4 / T), 8.87, m_eq, force=lambda t: 0.8 if t >= 0.1 else 0.0,
                        radius=r, grav=grav, res=2 * math.pi / 2**20)
    tail = f[t > 0.3]
    assert np.mean(tail) == pytest.approx(0.8, rel=0.02)
    # Without the gravity model the estimate is off by the gravity force (0.52 N, pushing
    # toward the surface, so it reads as less reaction).
    t, f0, _ = _run_axis(model, int(0.4 / T), 8.87, m_eq, force=lambda t: 0.8 if t >= 0.1 else 0.0,
                         radius=r, grav=0.0, res=2 * math.pi / 2**20)
    assert np.mean(f0[t > 0.3]) == pytest.approx(0.8 - grav, rel=0.02)


@pytest.mark.parametrize("mass_ratio", [1.3, 0.7])
def test_dob_makes_mismatched_plant_follow_nominal_acceleration(mass_ratio):
    """True mass 30 % off nominal. Closed form with the pseudo-derivative P = g_pd/(s+g_pd),
    Q = g_d/(s+g_d):  a / a_ref = 1 / ((M/M_n)(1 - Q) + Q P)  -> ~1 at 2 Hz,
    while without the DOB a / a_ref = M_n / M."""
    mn = 0.643
    model = _slide(mn * mass_ratio)
    w = 2 * math.pi * 2.0
    ref = lambda t: 1.0 * math.sin(w * t)  # noqa: E731
    s = 1j * w
    Q, P = G / (s + G), G_PD / (s + G_PD)
    expected = 1.0 / (mass_ratio * (1 - Q) + Q * P)
    for use_dob, target in ((True, expected), (False, 1.0 / mass_ratio)):
        t, _, acc = _run_axis(model, int(1.5 / T), 24.0, mn, accel_ref=ref, use_dob=use_dob, res=1e-9)
        m = t > 0.5
        basis = np.column_stack([np.sin(w * t[m]), np.cos(w * t[m])])
        (sc, cc), *_ = np.linalg.lstsq(basis, acc[m], rcond=None)
        ratio = complex(sc, cc)  # a = Re(ratio * e^{jwt}) in the sin/cos basis: sin -> 1, cos -> j
        assert abs(ratio) == pytest.approx(abs(target), rel=5e-3), use_dob
    # The DOB brings the 30 % error below 1 %.
    assert abs(abs(expected) - 1.0) < 0.01
