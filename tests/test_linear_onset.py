"""The linear loop's least-stable mode against the simulation's growth rate of that mode (issue 12, chatter onset).

Raising the current-amplifier lag (master and replica together) makes the SBC's approach loop (tip in the air)
unstable at a 90 Hz mode from 3.79e-5 s (linear); the contact loop stays stable. In a run that keeps the tip
in the air (replica.initial_gap = 1 cm, hapamp_sim.linear.onset.AIRBORNE) the mode's envelope in i_r_ref grows
or decays at the linear model's rate until it reaches its limit cycle.

Tolerance, from what the check must resolve: the linear rate moves with the lag by
d sigma / d tau = (5.90 - 1.87) / (7.58e-5 - 5e-5) = 1.56e5 /s per s; 0.5 /s is 3.2e-6 s of lag, 8 % of the
onset lag, so agreement within 0.5 /s on both sides of the onset places the simulated onset within 8 % of the
linear one (well inside issue 12's factor 1.5). Frequency: the fit window (>= 0.5 s, >= 45 cycles) resolves
the zero-crossing frequency to ~1/(2 * 0.5 s * 45) ~ 0.03 Hz; the operating point differs (linear at the start
angle, the run hovers ~6 mm lower: the arm's gravity slope m g l_c sin(theta0) changes), so 1 Hz.
"""
import numpy as np
import pytest

from hapamp_sim.config.scenario import load_scenario
from hapamp_sim.api import simulate_scenario
import hapamp_sim.linear as lin
from hapamp_sim.linear.onset import AIRBORNE, CHATTER_MIN_HZ, envelope_growth, least_stable_mode, saturation_free_window

BASE = "scenarios/paper/sbc_surface1.yaml"
LAG = ("master.amplifier_time_constant", "replica.amplifier_time_constant")


def _case(tau):
    sc = load_scenario(BASE, overrides=dict(AIRBORNE, **{k: tau for k in LAG}))
    mode = least_stable_mode(lin.build(sc, operating_point="approach"), CHATTER_MIN_HZ)
    sig, _ = simulate_scenario(sc)
    assert not np.any(sig["f_contact"] > 0), "the tip must stay in the air"
    w = saturation_free_window(sig.t, sig["i_r_ref"], mode["frequency_hz"])
    assert w[1] - w[0] >= 0.5
    rate, freq = envelope_growth(sig.t, sig["i_r_ref"], mode["frequency_hz"], w)
    return mode, rate, freq


@pytest.mark.slow
@pytest.mark.parametrize("tau", [3e-5, 5e-5])
def test_growth_rate_matches_linear_on_both_sides_of_onset(tau):
    mode, rate, freq = _case(tau)
    assert abs(rate - mode["growth_rate_per_s"]) < 0.5, (rate, mode)
    assert abs(freq - mode["frequency_hz"]) < 1.0, (freq, mode)
    # the sign is the onset: stable below 3.79e-5 s, unstable above, in both
    assert np.sign(rate) == np.sign(mode["growth_rate_per_s"])


def test_contact_loop_stable_where_approach_loop_is_not():
    """At 1.14e-4 s (where the 7 s paper run loses contact) the contact loop is stable and the approach loop
    not: the chatter is the airborne mode, the linear onset the approach loop's."""
    sc = load_scenario(BASE, overrides={k: 1.14e-4 for k in LAG})
    assert least_stable_mode(lin.build(sc, operating_point="contact"))["growth_rate_per_s"] < 0
    assert least_stable_mode(lin.build(sc, operating_point="approach"))["growth_rate_per_s"] > 5


@pytest.mark.parametrize("sigma", [-3.0, 0.0, 6.0])
def test_envelope_growth_recovers_a_synthetic_mode(sigma):
    """x = e^{sigma t} sin(2 pi 90 t) + a slow ramp and a 2 Hz swing (the approach's mean motion), sampled at the
    log's 350 us: the band-pass removes the slow terms (4th order, 60 Hz edge: > 80 dB down at 2 Hz); an LTI
    filter maps e^{(sigma + j w) t} to itself times a constant, so the half-cycle peaks lie on e^{sigma t} away
    from the filter's end transients (excluded: 0.2 s from each end, 18 cycles); the parabolic peak estimate
    errs by O((w dt)^2 sigma dt) ~ 1e-4 relative: 0.05 /s and 0.05 Hz are generous."""
    t = np.arange(0, 3.0, 350e-6)
    x = np.exp(sigma * t) * np.sin(2 * np.pi * 90.0 * t) + 1e-2 * t + 0.5 * np.sin(2 * np.pi * 2.0 * t)
    rate, freq = envelope_growth(t, x, 90.0, (0.2, 2.8))
    assert abs(rate - sigma) < 0.05
    assert abs(freq - 90.0) < 0.05
