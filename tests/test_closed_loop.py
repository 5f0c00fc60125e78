"""The closed loop: reproducibility, honest sensing, the experiment sequence, divergence errors."""
import math

import numpy as np
import pytest

from conftest import make_scenario
from hapamp_sim import api
from hapamp_sim.loop import simulate
from hapamp_sim.blocks import model as model_mod
from hapamp_sim.errors import SimulationDiverged

SHORT = dict(duration=1.7, platform__start="time", platform__start_time=0.4, analysis__settle_time=0.0,
             surface__wavelength=3e-3)  # 1.7 Hz: two periods fit a short run


def test_same_seed_gives_identical_signals_different_seed_does_not():
    kw = dict(SHORT, master__position_noise=2e-7, replica__position_noise=4e-6, seed=7)
    a, _ = api.simulate_scenario(make_scenario(**kw))
    b, _ = api.simulate_scenario(make_scenario(**kw))
    for name in a.names:
        np.testing.assert_array_equal(a[name], b[name], err_msg=name)
    c, _ = api.simulate_scenario(make_scenario(**dict(kw, seed=8)))
    assert not np.array_equal(a["x_m_enc"], c["x_m_enc"])


def test_controller_sees_quantised_positions_only():
    """Logged encoder positions are whole counts of the true positions (no noise configured)."""
    sc = make_scenario(**SHORT)
    sig, _ = api.simulate_scenario(sc)
    res_m, res_r, r = sc["master.encoder_resolution"], sc["replica.encoder_resolution"], sc["replica.arm_radius"]
    np.testing.assert_array_equal(sig["x_m_enc"], np.floor(sig["x_m"] / res_m) * res_m)
    np.testing.assert_allclose(sig["x_r_enc"], np.floor(sig["x_r"] / r / res_r) * res_r * r, rtol=0, atol=1e-18)


def test_tip_rides_the_surface_in_contact():
    """In steady contact the tip centre (from the true hinge angle) stays R - f/k from the
    profile: the distance is found here by brute force over the profile, independently of
    the Newton closest point the plant uses. Penetration f/k ~ 0.2 um, damping term negligible."""
    sc = make_scenario(duration=4.5, platform__start="time", platform__start_time=0.5, analysis__settle_time=0.0)
    sig, _ = api.simulate_scenario(sc)
    _, _, info = model_mod.build(sc)
    A, k, R, r = 0.3e-3, 2 * math.pi / sc["surface.wavelength"], info.tip_radius, info.arm_radius
    m = np.flatnonzero(sig.t > 1.5)[::40]
    assert np.ptp(sig["surface_height"][m]) > 1.9 * A  # it did travel over the texture
    grid = np.linspace(-1e-3, 1e-3, 20001)  # 0.1 um spacing around the tip
    for i in m:
        cu = -sig["x_platform"][i]
        cz = info.pivot_z - r * math.sin(sig["x_r"][i] / r) - info.surface_z
        u = cu + grid
        dist = np.sqrt(grid**2 + (A * np.sin(k * u) - cz) ** 2).min()
        pen = R - dist
        assert pen == pytest.approx(sig["f_contact"][i] / sc["contact.stiffness"], abs=2e-8)
    # surface_height is the analytic profile at the tip's profile coordinate u = -x_platform
    np.testing.assert_allclose(sig["surface_height"], A * np.sin(-k * sig["x_platform"]), rtol=0, atol=1e-15)


def test_platform_starts_once_contact_holds():
    sc = make_scenario(duration=6.5, platform__start_time=0.0, analysis__settle_time=0.5)
    sig, _ = api.simulate_scenario(sc)
    t0 = sig.meta["t_platform_start"]
    hold = sc["platform.contact_hold_time"]
    before = sig.t < t0
    # Held by its servo before the start: only the contact's tangential push (slope A k ~ 0.19
    # times ~1 N) over the servo stiffness, about 1 um.
    assert np.max(np.abs(sig["x_platform"][before])) < 0.19 * 1.5 / sc["platform.servo_stiffness"]
    # The rig starts on its RFOB estimate, which had held above the threshold for the hold time.
    held = (sig.t >= t0 - hold + 2 * sig.meta["log_period"]) & before
    assert np.all(sig["f_r"][held] > sc["platform.contact_force_threshold"])
    assert sig["x_platform"][-1] == pytest.approx(5e-3 * (sig.t[-1] - t0), rel=2e-3)


def test_full_rate_logging_matches_decimated():
    full, _ = api.simulate_scenario(make_scenario(**dict(SHORT, log__decimation=1)))
    dec, _ = api.simulate_scenario(make_scenario(**dict(SHORT, log__decimation=10)))
    assert len(dec.t) == -(-len(full.t) // 10)
    for name in dec.names:
        np.testing.assert_array_equal(full[name][::10], dec[name], err_msg=name)


def test_runaway_stops_with_time_and_signal():
    """A replica force gain that makes the stiff contact loop unstable diverges; the error says when and what."""
    sc = make_scenario(**dict(SHORT, controller__kind="force", controller__cf=2000.0))
    with pytest.raises(SimulationDiverged, match=r"diverged at t = [0-9.]+ s: (x_m|theta)"):
        api.simulate_scenario(sc)


def test_run_writes_nothing_when_it_diverges(tmp_path):
    sc = make_scenario(**dict(SHORT, controller__kind="force", controller__cf=2000.0))
    out = tmp_path / "run"
    with pytest.raises(SimulationDiverged):
        api.run(sc, out=out)
    assert not out.exists() and list(tmp_path.iterdir()) == []


def test_loop_steps_are_an_integer_number_of_physics_steps():
    sc = make_scenario(timestep=17.5e-6, **SHORT)
    setup = simulate.prepare(sc)
    assert setup.n_sub == 2
    assert setup.n_steps == round(1.7 / 35e-6)


def test_signs_in_contact_follow_the_spec():
    """Spec section 2: in contact f_r > 0, the hand pushing gives f_m < 0, and SBC keeps
    f_m = -beta f_r and x_m = s_x x_r, both moving forward from the start."""
    sc = make_scenario(duration=6.5)
    sig, _ = api.simulate_scenario(sc)
    w = sig.window(sig.meta["t_steady_start"])
    assert np.all(w["f_r_true"] > 0) and np.all(w["f_r"] > 0)
    assert np.all(w["f_m"] < 0) and np.all(w["f_h"] > 0)
    assert np.all(w["x_r"] > 0) and np.all(w["x_m"] > 0)  # +theta toward the surface, +x_m pushed
    assert np.mean(w["f_m"]) == pytest.approx(-3.0 * np.mean(w["f_r"]), rel=0.02)
    assert np.mean(w["x_m"]) == pytest.approx(3.0 * np.mean(w["x_r"]), rel=0.01)


def test_force_controller_master_runs_away_without_hand_impedance():
    """Spec section 3: with a constant hand force nothing holds the force-controlled master in
    place (a double integrator on force error), while the hand's impedance does."""
    kw = dict(controller__kind="force", controller__kp=0.0, controller__kd=0.0, duration=6.5)
    held, _ = api.simulate_scenario(make_scenario(operator__model="impedance", **kw))
    assert np.max(np.abs(held["x_m"])) < 0.02
    with pytest.raises(SimulationDiverged, match=r"x_m \(master position"):
        api.simulate_scenario(make_scenario(operator__model="constant_force", **kw))


@pytest.mark.parametrize("kind", ["sbc", "position", "force"])
def test_controller_outputs_follow_from_encoder_counts_alone(kind):
    """Honesty: replaying the logged encoder counts through a fresh controller reproduces every
    current reference exactly, so nothing else (MuJoCo truth) entered the controller."""
    from hapamp_sim.blocks import controllers as ctl
    gains = {"position": dict(controller__kp=1210.0, controller__kd=900.0)}.get(kind, {})
    sc = make_scenario(controller__kind=kind, log__decimation=1, master__position_noise=1e-7,
                       replica__position_noise=2e-6, **gains, **SHORT)
    sig, _ = api.simulate_scenario(sc)
    p = ctl.make_params(sc.data)
    counts_m = np.round(sig["x_m_enc"] / p.master.res)
    counts_r = np.round(sig["x_r_enc"] / (p.replica.radius * p.replica.res))
    cs, out = ctl.initial_state(p), np.zeros(ctl.CO_SIZE)
    i_m, i_r = np.empty(len(sig.t)), np.empty(len(sig.t))
    for k in range(len(sig.t)):
        ctl.controller_step(p, cs, k, counts_m[k], counts_r[k], out)
        i_m[k], i_r[k] = out[ctl.CO_I_M], out[ctl.CO_I_R]
    np.testing.assert_array_equal(i_m, sig["i_m_ref"])
    np.testing.assert_array_equal(i_r, sig["i_r_ref"])


def test_computation_delay_and_amplifier_lag_act_as_modelled():
    """Delay: the current applied at step k is the reference of step k-1. Lag (MuJoCo filterexact,
    one physics step per period): i[k+1] = i[k] + (1 - exp(-T / tau)) (u[k] - i[k])."""
    sig, _ = api.simulate_scenario(make_scenario(controller__computation_delay=True, log__decimation=1, **SHORT))
    np.testing.assert_array_equal(sig["i_m"][1:], sig["i_m_ref"][:-1])
    assert sig["i_m"][0] == 0.0
    tau = 2e-4
    sig, _ = api.simulate_scenario(make_scenario(master__amplifier_time_constant=tau, log__decimation=1, **SHORT))
    a = 1.0 - math.exp(-35e-6 / tau)
    u, i = sig["i_m_ref"], sig["i_m"]
    np.testing.assert_allclose(i[1:], i[:-1] + a * (u[:-1] - i[:-1]), rtol=0, atol=1e-14)
