"""The hand's force noise (issue 17): operator.excitation.kind noise, band-limited Gaussian noise added to F_op
through the excitation's table (blocks/operator.py). Its samples against their definition (band, rms, seed,
Gaussian), the table against the loop (no repeat within the run, compiled == reference bit-exact, logged f_h =
ramp + noise), its bad input, and any noise keys over their ranges (hypothesis)."""
from __future__ import annotations

import math
import os

import numpy as np
import pytest

from conftest import make_scenario
from hapamp_sim.blocks import operator as opr
from hapamp_sim.errors import ScenarioError
from hapamp_sim.loop import fastloop, simulate

NOISE = {"operator.excitation.kind": "noise", "operator.excitation.start": 0.02,
         "operator.excitation.f_min": 20.0, "operator.excitation.f_max": 1000.0,
         "operator.excitation.rms": 0.3, "operator.excitation.seed": 7}
FLAT = dict(duration=0.06, platform__start="time", platform__start_time=0.01, replica__initial_gap=0.0,
            analysis__settle_time=0.0, surface__kind="flat", surface__amplitude=0.0)


def test_noise_samples_are_band_limited_gaussian_of_the_given_rms():
    n, dt, f1, f2 = 2 ** 16, 1e-4, 50.0, 800.0
    x = opr.noise_samples(n, 0.4, f1, f2, dt, seed=3)
    # rms exact by construction (scaled over the record): rounding only
    assert math.sqrt(np.mean(x * x)) == pytest.approx(0.4, rel=1e-12)
    # an ideal band-pass of the record: no power in the bins outside [f1, f2] beyond rounding (1e-12 of the band)
    p = np.abs(np.fft.rfft(x)) ** 2
    f = np.fft.rfftfreq(n, dt)
    inside = (f >= f1) & (f <= f2)
    assert p[~inside].sum() < 1e-20 * p[inside].sum()
    # Gaussian: a linear map of Gaussian samples; skewness and excess kurtosis within ~5 standard errors of 0
    # for the ~2 (f2 - f1) n dt = 9800 independent values the band holds (se sqrt(6/m), sqrt(24/m))
    m = 2 * (f2 - f1) * n * dt
    z = x / x.std()
    assert abs(np.mean(z ** 3)) < 5 * math.sqrt(6 / m)
    assert abs(np.mean(z ** 4) - 3.0) < 5 * math.sqrt(24 / m)
    # seeded: the same seed repeats it, another differs
    np.testing.assert_array_equal(x, opr.noise_samples(n, 0.4, f1, f2, dt, seed=3))
    assert not np.allclose(x, opr.noise_samples(n, 0.4, f1, f2, dt, seed=4))
    with pytest.raises(ValueError, match="no frequency"):
        opr.noise_samples(8, 1.0, 1.0, 2.0, 1e-3, seed=0)  # bins at 125 Hz steps


def test_noise_table_spans_the_run_and_is_the_samples_held_over_each_control_period():
    sc = make_scenario(timestep=17.5e-6, control_period=35e-6, log__decimation=1, **dict(FLAT, duration=0.1), **NOISE)
    d = sc.data
    p = opr.make_params(d)
    cp = d["control_period"]
    n, i0 = opr.noise_length(d)
    k0 = round(0.02 / cp)
    assert p.exc_on == 1 and p.exc_start == i0 == 2 * k0
    # no wrap within the run: the last physics step of the run indexes inside the table
    last = round(d["duration"] / d["timestep"]) - i0
    assert last < len(p.exc_table) == 2 * n
    e = opr.noise_samples(n, 0.3, 20.0, 1000.0, cp, seed=7)
    for k in (0, k0 - 1, k0, k0 + 1, k0 + 1000, round(d["duration"] / cp)):
        for j in (0, 1):
            t = k * cp + j * 17.5e-6
            assert opr.excitation_force(p, t) == (0.0 if k < k0 else e[k - k0])
    # seed from the scenario's seed when the key is absent
    auto = make_scenario(seed=11, **FLAT, **{k: v for k, v in NOISE.items() if not k.endswith("seed")})
    assert auto.data["operator"]["excitation"]["seed"] == 11


def test_compiled_matches_reference_with_the_force_noise_on():
    sc = make_scenario(**FLAT, **NOISE)
    setup = simulate.prepare(sc)
    ref = simulate.run_reference(setup)
    fast = fastloop.run_compiled(setup)
    for i, (name, _, _) in enumerate(simulate.SIGNALS):
        np.testing.assert_array_equal(fast.log[i], ref.log[i], err_msg=name)
    f_h = ref.log[simulate.SIGNAL_INDEX["f_h"]]
    assert np.std(np.diff(f_h[ref.t > 0.025])) > 0.1  # the noise is really on (rms 0.3 N, broad band)


def test_logged_hand_force_is_ramp_plus_noise_in_the_loop():
    """constant_force hand: the logged f_h (first physics step of each control period) is the ramp plus the
    noise sample of that control period, 0 before the noise's start."""
    sc = make_scenario(**FLAT, operator__model="constant_force", operator__ramp_time=0.03, log__decimation=1,
                       **NOISE)
    res = simulate.run_reference(simulate.prepare(sc))
    d = sc.data
    cp = d["control_period"]
    n, _ = opr.noise_length(d)
    e = opr.noise_samples(n, 0.3, 20.0, 1000.0, cp, seed=7)
    k = np.rint(res.t / cp).astype(int)
    k0 = round(0.02 / cp)
    ramp = d["operator"]["force"] * np.minimum(res.t / 0.03, 1.0)
    want = ramp + np.where(k >= k0, e[np.clip(k - k0, 0, n - 1)], 0.0)
    np.testing.assert_allclose(res.log[simulate.SIGNAL_INDEX["f_h"]], want, rtol=0, atol=1e-12)
    # the noise's rms in the loop is the given rms (over the whole table; the run holds all but one sample)
    got = res.log[simulate.SIGNAL_INDEX["f_h"]][k >= k0] - ramp[k >= k0]
    assert math.sqrt(np.mean(got ** 2)) == pytest.approx(0.3, rel=0.05)


def test_bad_force_noise_keys_name_the_key():
    with pytest.raises(ScenarioError, match=r"operator\.excitation\.f_min: .* above"):
        make_scenario(**dict(NOISE, **{"operator.excitation.f_min": 2000.0, "operator.excitation.f_max": 1000.0}))
    with pytest.raises(ScenarioError, match=r"operator\.excitation\.f_max: .*Nyquist"):
        make_scenario(**dict(NOISE, **{"operator.excitation.f_max": 50000.0}))
    # a band narrower than the record's frequency step 1 / (duration - start)
    with pytest.raises(ScenarioError, match=r"operator\.excitation\.f_min: noise: no frequency"):
        make_scenario(**FLAT, **dict(NOISE, **{"operator.excitation.f_min": 30.0,
                                                      "operator.excitation.f_max": 40.0}))
    with pytest.raises(ScenarioError, match=r"operator\.excitation\.kind: noise: the table spans the run"):
        make_scenario(timestep=17.5e-6, control_period=35e-6, log__decimation=100, **dict(FLAT, duration=400.0),
                      **dict(NOISE, **{"operator.excitation.f_max": 100.0}))
    with pytest.raises(ScenarioError, match=r"operator\.excitation\.rms"):
        make_scenario(**dict(NOISE, **{"operator.excitation.rms": -1.0}))


# ----------------------------------------------------------------------------- property: the noise keys
from hypothesis import given, strategies as st  # noqa: E402

from test_run_bounds import in_range, property_settings, validates_then_runs  # noqa: E402
from hapamp_sim.config.schema import KEY_BY_PATH  # noqa: E402

NOISE_NUMERIC = [KEY_BY_PATH[f"operator.excitation.{n}"] for n in ("rms", "f_min", "f_max", "seed", "start")]


@st.composite
def noise_overrides(draw):
    keys = draw(st.lists(st.sampled_from(NOISE_NUMERIC), min_size=1, max_size=4, unique_by=lambda k: k.path))
    out = {"operator.excitation.kind": "noise", "contact.model": "analytic"}
    out.update({k.path: draw(in_range(k)) for k in keys})
    return "sbc_surface1.yaml", out


@property_settings(40)
@given(case=noise_overrides())
def test_a_force_noise_that_validates_runs_or_stops_with_a_simulation_error(case):
    """Any operator.excitation.* noise values over their whole ranges: refused with exit 2 naming a key, or
    prepared (the table built) and the first control periods run (test_run_bounds' rule)."""
    validates_then_runs(case)


def test_a_band_of_one_bin_is_accepted_exactly_where_the_samples_have_it():
    """The check and noise_samples compute the bins alike (k / (n dt) as numpy's rfftfreq does): a band that is
    one bin wide validates and builds its table; one just between two bins is refused, with the key."""
    d = make_scenario(**FLAT, **NOISE).data
    n, _ = opr.noise_length(d)
    f3 = float(np.fft.rfftfreq(n, d["control_period"])[3])
    one = {"operator.excitation.f_min": f3, "operator.excitation.f_max": f3}
    p = opr.make_params(make_scenario(**FLAT, **dict(NOISE, **one)).data)
    assert math.sqrt(np.mean(np.asarray(p.exc_table) ** 2)) == pytest.approx(0.3, rel=1e-9)
    between = {"operator.excitation.f_min": 3.2 * f3 / 3, "operator.excitation.f_max": 3.8 * f3 / 3}
    with pytest.raises(ScenarioError, match=r"operator\.excitation\.f_min: noise: no frequency"):
        make_scenario(**FLAT, **dict(NOISE, **between))
