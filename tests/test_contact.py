"""Analytic contact: closest point, force law, and agreement with MuJoCo's hfield route."""
import math

import numpy as np
import pytest

from conftest import make_scenario
from hapamp_sim import api
from hapamp_sim.blocks.surface import sine
from hapamp_sim.blocks.contact import NEWTON_TOL, closest_point, sphere_contact

A, LAM = 0.3e-3, 5e-3
K = 2 * math.pi / LAM
K1 = 2 * math.pi / 10e-3  # conftest's scenario: surface 1


@pytest.mark.parametrize("cu", [0.0, 0.4e-3, 1.25e-3, 2.9e-3, -3.3e-3])
def test_closest_point_matches_brute_force(cu):
    cz = 0.5e-3 + A * math.sin(K * cu)
    u, h, hp = closest_point(cu, cz, sine(A, K, 0.0), cu, 0.5e-3)
    assert h == pytest.approx(A * math.sin(K * u), abs=NEWTON_TOL * A * K)  # last iterate is within tol
    grid = np.linspace(cu - 2e-3, cu + 2e-3, 400001)  # 10 nm spacing
    dist = np.hypot(grid - cu, A * np.sin(K * grid) - cz)
    d_newton = math.hypot(u - cu, A * math.sin(K * u) - cz)
    assert d_newton <= dist.min() + 1e-15
    assert abs(u - grid[np.argmin(dist)]) < 2e-8
    # A warm start (the plant's previous solution) converges to the same point.
    u_warm, _, _ = closest_point(cu, cz, sine(A, K, 0.0), u + 3e-5, 0.5e-3)
    assert abs(u_warm - u) < 10 * NEWTON_TOL


def test_no_phantom_contact_from_a_cold_start_above_short_wavelengths():
    """lambda = 3 mm (R A k^2 = 0.66, accepted): a centre 0.25-0.3 mm above the flank of a
    trough makes the squared distance non-convex, and plain Newton from cu used to report
    penetrations of up to 0.19 mm (560 N) there. The penetration must be the brute-force one."""
    lam = 3e-3
    k = 2 * math.pi / lam
    R = 0.5e-3
    grid = np.linspace(-lam, lam, 60001)  # 0.1 um spacing

    def true_pen(cu, cz):
        return R - np.sqrt(grid**2 + (A * np.sin(k * (cu + grid)) - cz) ** 2).min()

    for cu in np.linspace(2.0e-3, 2.5e-3, 51):  # around the trough at 3 lambda / 4
        for gap in np.linspace(0.2e-3, 0.35e-3, 31):  # centre height above R + h(cu)
            cz = A * math.sin(k * cu) + R + gap
            _, _, _, pen, _ = sphere_contact(cu, cz, 0.0, 0.0, R, sine(A, k, 0.0), 3e6, 0.0, cu)
            if pen > 0:
                assert pen == pytest.approx(true_pen(cu, cz), abs=2e-9), (cu, gap)
    # Real contacts are still found, from a cold start, all along the profile.
    for cu in np.linspace(0.0, lam, 31):
        cz = A * math.sin(k * cu) + R - 1e-6
        _, _, _, pen, _ = sphere_contact(cu, cz, 0.0, 0.0, R, sine(A, k, 0.0), 3e6, 0.0, cu)
        assert pen == pytest.approx(true_pen(cu, cz), abs=2e-9) and pen > 0


def test_force_law_on_flat_surface():
    """Flat surface: penetration R - z, F = k delta + c d(delta)/dt along +z."""
    R = 0.5e-3
    fn, nu, nz, pen, _ = sphere_contact(0.0, R - 1e-6, 0.0, 0.0, R, sine(0.0, K, 0.0), 3e6, 150.0, 0.0)
    assert pen == pytest.approx(1e-6, rel=1e-9)
    assert fn == pytest.approx(3.0, rel=1e-9)
    assert (nu, nz) == (0.0, 1.0)
    fn, *_ = sphere_contact(0.0, R - 1e-6, 0.0, -1e-3, R, sine(0.0, K, 0.0), 3e6, 150.0, 0.0)  # moving in
    assert fn == pytest.approx(3.0 + 150.0 * 1e-3, rel=1e-9)
    fn, *_ = sphere_contact(0.0, R - 1e-6, 0.0, 1.0, R, sine(0.0, K, 0.0), 3e6, 150.0, 0.0)  # leaving fast
    assert fn == 0.0  # never adhesive
    fn, _, _, pen, _ = sphere_contact(0.0, R + 1e-6, 0.0, 0.0, R, sine(0.0, K, 0.0), 3e6, 150.0, 0.0)
    assert fn == 0.0 and pen < 0


def test_normal_is_the_curve_normal_at_the_closest_point():
    """On the rising flank (h' > 0) the surface pushes the tip up and back (-u), along the
    profile's normal at the closest point (the contact point of a sphere)."""
    fn, nu, nz, pen, _ = sphere_contact(0.0, 0.5e-3 - 1e-6, 0.0, 0.0, 0.5e-3, sine(A, K, 0.0), 3e6, 0.0, 0.0)
    u, _, _ = closest_point(0.0, 0.5e-3 - 1e-6, sine(A, K, 0.0), 0.0, 0.5e-3)
    hp = A * K * math.cos(K * u)
    assert nu == pytest.approx(-hp / math.hypot(1, hp), rel=1e-9)
    assert nz == pytest.approx(1 / math.hypot(1, hp), rel=1e-9)
    assert nu < 0 < nz and fn > 0


@pytest.mark.slow
def test_contact_routes_agree_on_tip_trajectory():
    """Same SBC run, analytic vs MuJoCo hfield contact: tip trajectories agree within the derived bound
    (tests/test_mujoco_route.py derives it): the faceting and its stretch, 2 A k^2 dx^2 / 8 = 0.30 um at
    dx = 0.1 mm; the larger of the two compliances at the largest contact force, F / k = 0.3 um analytic
    (MuJoCo's at solref = 2 dt: F / 1.4e9 N/m, sub-nm), times sec(phi) and 1.02 for the damper's share;
    the slope times the platform's position difference. About 0.6 um, not the 2 % of A (6 um) this
    test allowed when the contact ran at the averaged solref of 0.01 s (a 1.6 um offset).
    """
    runs = {}
    for route in ("analytic", "mujoco"):
        sc = make_scenario(duration=6.0, contact__model=route, platform__start="time", platform__start_time=0.5,
                           analysis__settle_time=1.0)
        sig, _ = api.simulate_scenario(sc)
        runs[route] = sig
    a, m = runs["analytic"], runs["mujoco"]
    np.testing.assert_array_equal(a.t, m.t)
    steady = a.t > 1.0  # after impact and settling
    diff = np.abs(a["x_r"][steady] - m["x_r"][steady])
    assert diff.max() < 0.02 * A
    dx = make_scenario()["contact.hfield_resolution"]
    f_max = max(a["f_contact"][steady].max(), m["f_contact"][steady].max())
    dxp = np.abs(a["x_platform"][steady] - m["x_platform"][steady]).max()
    bound = (2 * A * K1**2 * dx**2 / 8 + 1.02 * f_max / make_scenario()["contact.stiffness"] * math.hypot(1.0, A * K1) + A * K1 * dxp
             + 2 * A * 2.0**-23)
    assert diff.max() <= bound
    # Both actually followed the surface (this is not two runs that never touched).
    assert np.ptp(a["x_r"][a.t > 1.5]) > 1.8 * A
    assert np.all(m["f_contact"][steady] > 0) and np.all(a["f_contact"][steady] > 0)


@pytest.mark.parametrize("x_platform", [0.0, -1.3e-3, 2.1e-3])
def test_mujoco_contact_sensor_matches_mj_contact_force(x_platform):
    """The mujoco route logs contact from a MuJoCo contact sensor (net force in the world frame);
    here it is checked against mj_contactForce of every tip contact, an independent route."""
    import mujoco

    from conftest import make_scenario
    from hapamp_sim.blocks import model as model_mod
    from hapamp_sim.blocks.plant import sensor_contact

    _, m, info = model_mod.build(make_scenario(contact__model="mujoco", surface__wavelength=5e-3))
    d = mujoco.MjData(m)
    d.qpos[info.qadr_p] = x_platform
    h = A * math.sin(K * -x_platform)
    # Tip centre 2 um into the profile under it: pivot_z - r sin(theta) = z_s + h + R - 2 um.
    d.qpos[info.qadr_r] = math.asin((info.pivot_z - (info.surface_z + h + info.tip_radius - 2e-6))
                                    / info.arm_radius)
    mujoco.mj_forward(m, d)
    assert d.ncon > 0
    f6 = np.zeros(6)
    force_on_tip = np.zeros(3)
    for i in range(d.ncon):
        con = d.contact[i]
        mujoco.mj_contactForce(m, d, i, f6)
        world = con.frame.reshape(3, 3).T @ f6[:3]  # contact frame -> world; acts on geom2
        force_on_tip += world if con.geom2 == info.tip_geom else -world
    fn, frt = sensor_contact(d.sensordata, info.sens_adr, d.qpos[info.qadr_r])
    assert force_on_tip[2] > 0  # the surface pushes the tip up
    assert fn == pytest.approx(np.linalg.norm(force_on_tip), rel=1e-9)
    assert frt == pytest.approx(math.cos(d.qpos[info.qadr_r]) * force_on_tip[2], rel=1e-9)
