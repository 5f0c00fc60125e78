"""exact vs as_printed SBC inverse in closed loop (spec section 3).

At gamma = 1 eq. (16) as printed is the exact inverse of S2, so the two runs coincide.
At the paper's gamma = M_nr / M_nm = 0.165 the printed inverse amplifies the common mode
by (alpha + beta) / mu = 3.5 and leaks -alpha (1 - gamma) / mu of it into the differential
mode; with the paper's gains the loop does not settle into contact at all.
"""
import numpy as np
import pytest

from conftest import make_scenario
from hapamp_sim import api

SHORT = dict(duration=1.7, platform__start="time", platform__start_time=0.4, analysis__settle_time=0.0,
             surface__wavelength=3e-3)


def test_variants_coincide_at_gamma_one():
    kw = dict(SHORT, replica__nominal_mass=0.643, replica__mass=0.643)
    runs = [api.simulate_scenario(make_scenario(controller__sbc_inverse=inv, **kw))[0]
            for inv in ("exact", "as_printed")]
    assert runs[0].meta["gamma"] == 1.0
    # The two matrices agree to round-off (numpy's inverse vs the printed fractions).
    np.testing.assert_allclose(runs[0]["x_m"], runs[1]["x_m"], rtol=0, atol=1e-12)
    np.testing.assert_allclose(runs[0]["f_m"], runs[1]["f_m"], rtol=0, atol=1e-9)


@pytest.mark.slow
def test_as_printed_fails_where_exact_holds_at_paper_gamma():
    kw = dict(duration=7.0)
    exact, _ = api.simulate_scenario(make_scenario(controller__sbc_inverse="exact", **kw))
    printed, _ = api.simulate_scenario(make_scenario(controller__sbc_inverse="as_printed", **kw))
    assert np.isfinite(exact.meta["t_platform_start"])
    assert exact.meta["t_platform_start"] < 1.0
    steady = exact.t > 2.0
    assert np.all(exact["f_contact"][steady] > 0)
    # As printed: contact never holds long enough for the platform to start, and the
    # replica force estimate swings far beyond anything the 2.4 N hand could cause.
    assert np.isnan(printed.meta["t_platform_start"])
    assert np.max(np.abs(printed["f_r"])) > 10 * 2.4 / 3
