"""The compiled loop against the plain-Python reference loop: the same source, so every
logged signal must agree to the last bit (MuJoCo, libm and IEEE arithmetic are shared;
numba compiles without fast-math), for each controller, both contact routes, and with
every non-ideality switched on."""
import numpy as np
import pytest

from conftest import make_scenario
from hapamp_sim import api, fastloop, simulate
from hapamp_sim.errors import SimulationDiverged

pytestmark = pytest.mark.skipif(not fastloop.available(), reason="numba not installed")

SHORT = dict(duration=1.7, platform__start="time", platform__start_time=0.4, analysis__settle_time=0.0,
             surface__wavelength=3e-3)
NONIDEAL = dict(master__position_noise=2e-7, replica__position_noise=3e-6, controller__computation_delay=True,
                master__amplifier_time_constant=1e-4, replica__amplifier_time_constant=1e-4,
                master__viscous_friction=2.0, master__coulomb_friction=0.05, replica__viscous_friction=0.5,
                master__mass=0.643 * 1.2, replica__force_constant=8.0, seed=3)
GAINS = {"sbc": {}, "position": dict(controller__kp=1210.0, controller__kd=900.0),
         "force": dict(controller__kp=0.0, controller__kd=0.0)}


def _both(sc):
    setup = simulate.prepare(sc)
    ref = simulate.run_reference(setup)
    fast = fastloop.run_compiled(setup)
    return ref, fast


@pytest.mark.parametrize("route", ["analytic", "mujoco"])
@pytest.mark.parametrize("kind", ["sbc", "position", "force"])
def test_compiled_matches_reference_bit_exact(kind, route):
    sc = make_scenario(controller__kind=kind, contact__model=route, **GAINS[kind], **SHORT)
    ref, fast = _both(sc)
    np.testing.assert_array_equal(fast.t, ref.t)
    for i, (name, _, _) in enumerate(simulate.SIGNALS):
        np.testing.assert_array_equal(fast.log[i], ref.log[i], err_msg=name)
    assert fast.t_platform_start == ref.t_platform_start
    assert np.max(ref.log[simulate.SIGNAL_INDEX["f_contact"]]) > 0  # the runs did touch the surface


@pytest.mark.parametrize("route", ["analytic", "mujoco"])
def test_compiled_matches_reference_with_noise_delay_lag_friction_and_errors(route):
    sc = make_scenario(contact__model=route, **NONIDEAL, **SHORT)
    ref, fast = _both(sc)
    for i, (name, _, _) in enumerate(simulate.SIGNALS):
        np.testing.assert_array_equal(fast.log[i], ref.log[i], err_msg=name)
    # the non-idealities are really on: noisy encoders, lagging current
    i_m, i_m_ref = (ref.log[simulate.SIGNAL_INDEX[n]] for n in ("i_m", "i_m_ref"))
    assert not np.array_equal(i_m, i_m_ref)


def test_contact_start_and_full_rate_logging_match():
    sc = make_scenario(duration=6.5, log__decimation=1, platform__start_time=0.0, analysis__settle_time=0.5)
    ref, fast = _both(sc)
    assert np.isfinite(ref.t_platform_start) and fast.t_platform_start == ref.t_platform_start
    np.testing.assert_array_equal(fast.log, ref.log)


def test_compiled_divergence_reports_like_the_reference():
    sc = make_scenario(**dict(SHORT, controller__kind="force", controller__cf=2000.0))
    setup = simulate.prepare(sc)
    with pytest.raises(SimulationDiverged) as ref_err:
        simulate.run_reference(setup)
    with pytest.raises(SimulationDiverged) as fast_err:
        fastloop.run_compiled(setup)
    assert str(fast_err.value) == str(ref_err.value)


def test_api_engines_agree_and_are_recorded():
    sc = make_scenario(**SHORT)
    a, _ = api.simulate_scenario(sc, engine="compiled")
    b, _ = api.simulate_scenario(sc, engine="reference")
    assert a.meta["engine"] == "compiled" and b.meta["engine"] == "reference"
    for name in a.names:
        np.testing.assert_array_equal(a[name], b[name], err_msg=name)
    with pytest.raises(ValueError, match="engine must be one of"):
        api.simulate_scenario(sc, engine="gpu")


def test_kernel_cache_is_stamped_with_its_sources():
    """The on-disk cache is tied to a digest of every compiled module's source."""
    path = fastloop._kernel._cache._cache_path
    stamp = (fastloop.Path(path) / "hapamp_kernel.sha256")
    assert stamp.read_text() == fastloop._sources_digest()
