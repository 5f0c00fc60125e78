"""The whole linear loop (hapamp_sim.linear) against the simulation.

(a) In a regime where the simulation is linear, the linear model is the reference path's response: two
    reference runs that differ only by a small input (a step of the operator force; a small surface on a flat
    one) differ by the linear model's response to that input, from rest (the constant terms, gravity and the
    steady forces, cancel in the difference). The tip starts on the surface (initial_gap 0) so the loop is in
    contact from the start; the encoders' resolution is 1e-15 (quantisation negligible, see below).
(b) The done-when numbers: the position scale at the surface frequency within 0.5 % of the simulation's
    realised scale on the four paper scenarios, the force scale within 5 %, the 2 Hz SBC force resonance within
    15 % and 15 deg.
(c) The printed SBC inverse is unstable and the exact one stable at the paper's gains.
(d) The neutral modes are found with their origin.
"""
from __future__ import annotations

import copy

import numpy as np
import pytest

from hapamp_sim import linear
from hapamp_sim.blocks import surface as surf
from hapamp_sim.blocks.operator import pressing_force
from hapamp_sim.config.scenario import load_scenario
from hapamp_sim.linear import analysis as an
from hapamp_sim.loop import engines, simulate
from hapamp_sim.loop.layout import SIGNAL_INDEX

PAPER = "scenarios/paper/{}.yaml"
COMPARED = {"x_m": "x_m", "x_r": "x_r", "f_m_hat": "f_m", "f_r_hat": "f_r"}  # linear output -> logged signal


def lsim(loop, W):
    """Outputs (N, q) of the linear loop from rest for inputs W (N, p)."""
    x = np.zeros(loop.A.shape[-1])
    Y = []
    for w in W:
        Y.append(loop.C @ x + loop.D @ w)
        x = loop.A @ x + loop.B @ w
    return np.array(Y)


def contact_start(name="sbc_surface1", sets=(), duration=0.12):
    """The nested scenario dict of a paper scenario on a level surface, in contact from t = 0, fine encoders,
    the hand's force as a step, full-rate log."""
    d = load_scenario(PAPER.format(name), overrides=list(sets)).data
    d["replica"] = dict(d["replica"], initial_gap=0.0, encoder_resolution=1e-15)
    d["master"] = dict(d["master"], encoder_resolution=1e-15)
    d["platform"] = dict(d["platform"], start="time", start_time=0.02, velocity=10e-3)
    d["operator"] = dict(d["operator"], ramp_time=0.0)
    d["surface"] = dict(d["surface"], kind="sinusoid", amplitude=0.0)  # level: the tip rests at theta0
    d["log"] = dict(d["log"], decimation=1)
    d["duration"] = duration
    return d


def reference(d):
    res = engines.run_loop(simulate.prepare(d), "reference")
    return {n: res.log[i] for n, i in SIGNAL_INDEX.items()}, res.t


VARIANTS = {
    "sbc": (),
    "sbc_printed": ("controller.sbc_inverse=as_printed",),
    "force": ("controller.kind=force", "controller.replica_force_reference=0.8"),
    "position": ("controller.kind=position", "controller.replica_force_reference=0.8"),
    "sbc_lag_delay": ("master.amplifier_time_constant=5e-5", "replica.amplifier_time_constant=5e-5",
                      "controller.computation_delay=true"),
    "sbc_substeps_friction": ("timestep=17.5e-6", "master.viscous_friction=2.0", "replica.viscous_friction=1.0",
                              "master.model_viscous_friction=2.0"),
}


@pytest.mark.parametrize("variant", sorted(VARIANTS))
def test_linear_loop_is_the_reference_path_for_an_operator_force_step(variant):
    """A 0.05 N step of the operator force. In contact the reference path is linear up to terms of relative
    size (a) the quantisation, res / peak <= 1e-15 m / 1e-9 m = 1e-6 of the smallest response (x_r), (b) the
    arm's trigonometry about theta0 ~ 5e-6 rad (theta0 * dtheta / dtheta ~ 1e-5 of the gravity and contact
    torque slopes, themselves ~1e-4 of the loop's terms: 1e-9), (c) round-off of the two runs' difference
    (eps * |run| / |difference| ~ 1e-16 * 1e-3 / 1e-9 ~ 1e-10). Tolerance 1e-6 of each response's peak."""
    d0 = contact_start(sets=VARIANTS[variant])
    d1 = copy.deepcopy(d0)
    d1["operator"]["force"] = d0["operator"]["force"] + 0.05
    a, t = reference(d0)
    b, _ = reference(d1)
    assert a["f_contact"][1:].min() > 0.0 and b["f_contact"][1:].min() > 0.0  # contact held: the linear regime
    loop = linear.build(d0)
    n = len(t)
    step = np.array([pressing_force(tt, 0.05, 0.0) for tt in t])
    Y = lsim(loop, np.column_stack([np.zeros(n), np.zeros(n), step]))
    for o, s in COMPARED.items():
        diff = b[s] - a[s]
        y = Y[:, loop.output_names.index(o)]
        assert np.max(np.abs(diff - y)) <= 1e-6 * np.max(np.abs(diff)), (o, np.max(np.abs(diff - y)) / np.max(np.abs(diff)))


def test_linear_loop_is_the_reference_path_for_the_surface():
    """A sinusoid of amplitude A = 1e-7 m (wavelength 5 mm at 10 mm/s) against the level surface. The sphere on
    the profile is linear in A only to first order: the tip resting on the slope A k, the closest point's shift
    and the normal's tilt add terms in A^2 (measured: 1.2e-3 of the response at A = 1e-7, 1.2e-4 at 1e-8). So
    the linear part is extracted from runs at A and 2A by Richardson's step, L A = 2 D(A) - D(2A) / 2 (D: the
    run's difference from the level surface), which cancels the A^2 terms; what is left is of relative size
    (1.2e-3)^2 ~ 1.5e-6 (the A^3 terms) plus the closest-point search's tolerance NEWTON_TOL / A = 1e-6.
    Tolerance 1e-5 of each response's peak."""
    lam, amp = 5e-3, 1e-7
    d0 = contact_start(duration=0.3)
    d0["surface"] = dict(d0["surface"], wavelength=lam)
    runs = []
    for a_ in (0.0, amp, 2 * amp):
        d = copy.deepcopy(d0)
        d["surface"]["amplitude"] = a_
        runs.append(reference(d)[0])
    flat, one, two = runs
    loop = linear.build(d0)
    s = one["surface_height"] - flat["surface_height"]
    xp = one["x_platform"]
    v = np.concatenate([[0.0], np.diff(xp) / d0["timestep"]])  # Euler: qvel at a step's start = dx / h
    d1 = copy.deepcopy(d0)
    d1["surface"]["amplitude"] = amp
    sp = surf.make_params(d1)
    rate = -np.array([surf.height_derivatives(sp, -x)[1] for x in xp]) * v
    Y = lsim(loop, np.column_stack([s, rate, np.zeros(len(s))]))
    for o, sig in COMPARED.items():
        lin = 2 * (one[sig] - flat[sig]) - 0.5 * (two[sig] - flat[sig])
        y = Y[:, loop.output_names.index(o)]
        err = np.max(np.abs(lin - y)) / np.max(np.abs(lin))
        assert err <= 1e-5, (o, err)


# --- (b) the done-when numbers against the simulation's realised scales -----------------------------------------

CASES = {
    "sbc_surface1": ("sbc_surface1", ()),
    "sbc_surface2": ("sbc_surface2", ()),
    "force_surface1": ("force_surface1", ()),
    "position_surface1": ("position_surface1", ()),
    "sbc_2hz": ("sbc_surface2", ("platform.velocity=10e-3",)),
    "sbc_surface1_mujoco": ("sbc_surface1", ("contact.model=mujoco",)),
}


@pytest.fixture(scope="module")
def realised():
    """Each case's scenario, simulation summary (compiled path) and linear analysis, computed once."""
    from hapamp_sim import api
    from hapamp_sim.results import analysis as results
    out = {}
    for case, (name, sets) in CASES.items():
        sc = load_scenario(PAPER.format(name), overrides=list(sets))
        sig, _ = api.simulate_scenario(sc)
        out[case] = (sc, results.summarize(sig, sc.data), linear.analyse(linear.build(sc), sc))
    return out


@pytest.mark.slow
@pytest.mark.parametrize("case", ["sbc_surface1", "sbc_surface2", "force_surface1", "position_surface1",
                                  "sbc_surface1_mujoco"])
def test_predicted_scales_agree_with_the_paper_runs(realised, case):
    """Position scale within 0.5 %, force scale within 5 % (issue 12's done-when). The simulation is the
    nonlinear loop on the 0.6 mm profile (quantised, contact geometry): the linear model's residuals are the
    second-order geometry (R A k^2 ~ 6e-3 on surface 1, at twice the surface frequency, not at it) and the
    quantisation noise, both far inside the bounds (measured: < 0.01 % and < 0.1 %). The mujoco route (the
    hfield's soft contact by its solref/solimp equivalent) is held to the same bounds."""
    sc, summ, lin = realised[case]
    at = lin["at_surface_frequency"]
    assert at["position_scale"] == pytest.approx(summ["position_scale_realized"], rel=5e-3)
    assert at["force_scale"] == pytest.approx(summ["force_scale_realized"], rel=5e-2)


@pytest.mark.slow
def test_the_2hz_sbc_force_resonance_is_predicted(realised):
    """v = 10 mm/s on the 5 mm surface (2 Hz): the impedance hand's common-mode resonance near 2 Hz makes the
    force scale 11.4 at ~110 deg in the simulation; within 15 % and 15 deg."""
    sc, summ, lin = realised["sbc_2hz"]
    at = lin["at_surface_frequency"]
    assert at["force_scale"] == pytest.approx(summ["force_scale_realized"], rel=0.15)
    dphi = (at["force_phase_deg"] - summ["force_phase_deg"] + 180.0) % 360.0 - 180.0
    assert abs(dphi) <= 15.0
    assert at["force_scale"] > 2 * sc["controller.force_scale"]  # a resonance, not beta


# --- (c) stability of the two inverses; (d) neutral modes --------------------------------------------------------

def test_printed_sbc_inverse_is_unstable_and_the_exact_one_stable():
    """At the paper's gains the printed inverse (15)(16) is unstable in the approach (the tip in the air: a
    ~97 Hz mode grows ~40/s), which the experiment runs before contact; the exact inverse is stable there and
    in contact (the stiff default contact is stable for both)."""
    sc = load_scenario(PAPER.format("sbc_surface1"))
    exact = linear.analyse(linear.build(sc), sc)
    pr = sc.with_overrides(["controller.sbc_inverse=as_printed"])
    printed = linear.analyse(linear.build(pr), pr)
    assert exact["stable"] and exact["approach"]["stable"] and exact["stable_in_contact"]
    assert not printed["stable"] and not printed["approach"]["stable"]
    assert printed["approach"]["slowest_decay_rate_per_s"] < -10.0  # grows faster than e per 0.1 s


def test_neutral_modes_are_found_with_their_origin():
    """SBC with the impedance hand: one neutral mode, the operator's slow mean (|lambda| ~ exp(-dt/tau_h)).
    Force controller with a constant-force hand: the master's position is free (a double integrator at
    lambda = 1), besides the mean."""
    sc = load_scenario(PAPER.format("sbc_surface1"))
    r = linear.analyse(linear.build(sc), sc)
    assert [n["state"] for n in r["neutral_modes"]] == ["plant.op.xbar"]
    assert "slow mean" in r["neutral_modes"][0]["origin"]
    assert r["neutral_modes"][0]["magnitude"] == pytest.approx(np.exp(-sc["control_period"] / 5.0), abs=1e-7)
    f = sc.with_overrides(["controller.kind=force", "controller.replica_force_reference=0.8",
                           "operator.model=constant_force"])
    r = linear.analyse(linear.build(f), f)
    origins = [n["origin"] for n in r["neutral_modes"]]
    assert sum("master's position is free" in o for o in origins) == 2
    assert sum("slow mean" in o for o in origins) == 1
    assert r["stable"]


def test_build_batch_is_build_per_point():
    sc = load_scenario(PAPER.format("sbc_surface1"))
    pts = [sc.with_overrides([f"contact.stiffness={k}", f"observer.dob_cutoff={g}"]).flat
           for k, g in ((1e5, 250.0), (3e6, 300.0), (1e7, 450.0))]
    b = linear.build_batch(pts)
    assert b.A.shape == (3, len(b.state_names), len(b.state_names))
    for i, p in enumerate(pts):
        one = linear.build(p)
        for m in ("A", "B", "C", "D"):
            np.testing.assert_array_equal(getattr(b, m)[i], getattr(one, m))
    m = an.mode_metrics(b)
    for i, p in enumerate(pts):
        r = linear.analyse(linear.build(p), p)
        assert m["min_damping_ratio"][i] == pytest.approx(r["min_damping_ratio"], rel=1e-9)
        assert bool(m["stable"][i]) == r["stable_in_contact"]
    with pytest.raises(ValueError, match="different structure"):
        linear.build_batch([pts[0], sc.with_overrides(["controller.kind=force",
                                                       "controller.replica_force_reference=0.8"]).flat])


def test_to_control_has_the_names_and_the_same_frequency_response():
    import control
    sc = load_scenario(PAPER.format("sbc_surface1"))
    loop = linear.build(sc)
    sys = loop.to_control()
    assert sys.dt == sc["control_period"]
    assert {"surface_height", "operator_force"} <= set(sys.input_labels)
    assert {"x_m", "x_r", "f_m_hat", "f_r_hat"} <= set(sys.output_labels)
    assert list(sys.state_labels) == list(loop.state_names)
    f = np.array([0.5, 2.0, 50.0])
    ours = loop.freqresp(f, ("x_m",), ("surface_height",))[:, 0, 0]
    theirs = control.frequency_response(sys[sys.output_labels.index("x_m"), sys.input_labels.index("surface_height")],
                                        2 * np.pi * f).complex.ravel()
    np.testing.assert_allclose(ours, theirs, rtol=1e-9)
