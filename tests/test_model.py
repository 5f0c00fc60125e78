"""Model build: the composed MJCF carries the scenario's parameters and the documented geometry."""
import math

import mujoco
import numpy as np
import pytest

from conftest import make_scenario
from hapamp_sim.blocks import model as model_mod
from hapamp_sim.cli import main


def test_parameters_reach_the_compiled_model():
    sc = make_scenario(master__mass=0.7, replica__mass=0.12, replica__force_constant=9.5,
                       master__force_constant=20.0, master__current_limit=4.0, replica__viscous_friction=0.2)
    _, m, info = model_mod.build(sc)
    r = sc["replica.arm_radius"]
    assert m.body_mass[m.body("master/carriage").id] == 0.7
    # Inertia about the hinge is J = M_r r^2: COM inertia plus the parallel-axis term.
    arm = m.body("replica/arm").id
    lc = sc["replica.com_distance"]
    assert m.body_inertia[arm][0] + 0.12 * lc**2 == pytest.approx(0.12 * r**2, rel=1e-12)
    assert m.actuator_gear[info.act_m][0] == 20.0
    assert m.actuator_gear[info.act_r][0] == pytest.approx(9.5 * r, rel=1e-15)  # K_t = K_f,r * r
    np.testing.assert_allclose(m.actuator_ctrlrange[info.act_m], [-4.0, 4.0])
    assert m.dof_damping[info.dadr_r] == pytest.approx(0.2 * r * r)  # tip-equivalent -> hinge
    assert m.opt.timestep == sc["timestep"]
    assert m.opt.disableflags & mujoco.mjtDisableBit.mjDSBL_CONTACT  # analytic route: MuJoCo contact off


def test_tip_kinematics_match_the_plant_formula():
    """MuJoCo's tip site against (0, pivot_y + r cos th, pivot_z - r sin th) used by plant.py."""
    sc = make_scenario()
    _, m, info = model_mod.build(sc)
    d = mujoco.MjData(m)
    r = info.arm_radius
    for th in (-0.05, 0.0, 0.01, 0.2):
        d.qpos[info.qadr_r] = th
        mujoco.mj_kinematics(m, d)
        tip = d.site_xpos[m.site("replica/tip").id]
        np.testing.assert_allclose(tip, [0.0, info.pivot_y + r * math.cos(th), info.pivot_z - r * math.sin(th)],
                                   atol=1e-15)
    # +theta moves the tip down, toward the surface (spec section 2).
    d.qpos[info.qadr_r] = 0.0
    mujoco.mj_kinematics(m, d)
    z0 = d.site_xpos[m.site("replica/tip").id][2]
    d.qpos[info.qadr_r] = 0.01
    mujoco.mj_kinematics(m, d)
    assert d.site_xpos[m.site("replica/tip").id][2] < z0


@pytest.mark.parametrize("wavelength", [10e-3, 5e-3])
def test_hfield_heights_follow_the_profile(wavelength):
    """Ray casts onto the hfield against z_s + A sin(k u + phi): the error is the chord (faceting)
    error of the piecewise-linear hfield, at most A k^2 dx^2 / 8."""
    sc = make_scenario(surface__wavelength=wavelength, surface__phase=0.4, contact__model="mujoco")
    _, m, info = model_mod.build(sc)
    d = mujoco.MjData(m)
    mujoco.mj_forward(m, d)
    A, k, dx = 0.3e-3, 2 * math.pi / wavelength, sc["contact.hfield_resolution"]
    bound = A * k * k * dx * dx / 8 + 1e-9  # + float32 storage of the elevation samples
    geomid = np.zeros(1, dtype=np.int32)
    arm = m.body("replica/arm").id
    for u in np.linspace(-0.04, 0.004, 37):
        dist = mujoco.mj_ray(m, d, np.array([u, 1.3e-3, 0.2]), np.array([0.0, 0.0, -1.0]), None, 1, arm,
                             geomid)  # y off the row grid line, where mj_ray can miss
        assert geomid[0] == info.surface_geom
        z = 0.2 - dist - info.surface_z
        assert abs(z - A * math.sin(k * u + 0.4)) <= bound


def test_initial_gap_under_the_tip():
    sc = make_scenario(replica__initial_gap=2e-3, surface__phase=1.0)
    _, _, info = model_mod.build(sc)
    h0 = 0.3e-3 * math.sin(1.0)
    assert info.pivot_z - info.tip_radius - (info.surface_z + h0) == pytest.approx(2e-3, abs=1e-15)


def test_model_command_writes_loadable_mjcf(tmp_path):
    import yaml
    from conftest import MINIMAL
    src = tmp_path / "s.yaml"
    src.write_text(yaml.safe_dump(MINIMAL))
    out = tmp_path / "model.xml"
    assert main(["model", str(src), "--out", str(out)]) == 0
    m = mujoco.MjModel.from_xml_path(str(out))
    _, ref, _ = model_mod.build(make_scenario())
    assert (m.nq, m.nu, m.nbody, m.ngeom) == (ref.nq, ref.nu, ref.nbody, ref.ngeom)
    np.testing.assert_array_equal(m.body_mass, ref.body_mass)
