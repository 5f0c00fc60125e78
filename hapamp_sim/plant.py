"""Plant: the forces MuJoCo does not compute itself, per physics step.

MuJoCo integrates the three joints (master slide, replica hinge, platform
slide) with the motor currents as actuator inputs. Added here as generalised
forces (qfrc_applied) before each mj_step:
- the operator's hand force on the master (operator.py);
- the analytic contact (contact.py) between the tip sphere and the profile,
  on the hinge through the tip Jacobian and, as reaction, on the platform;
- the platform drive's velocity feed-forward (servo_damping * v_ref), so the
  stiff position servo tracks x = v (t - t_start) without lag.

Geometry: hinge at (0, pivot_y, pivot_z), arm along +y, axis -x; tip centre
(0, pivot_y + r cos th, pivot_z - r sin th), d(tip)/d(th) = (0, -r sin th, -r cos th).
The tip is at profile coordinate u = -x_p. Replica force quantities are
tip-equivalent: f_r_true = -tau_contact / r = cos(th) F_z.
"""
from __future__ import annotations

import math
from typing import NamedTuple

import mujoco
import numpy as np

from .contact import sphere_contact
from .operator import hand_force
from .surface import height

# Outputs of plant_forces.
PF_F_H, PF_TAU_R, PF_Q_P, PF_F_CONTACT, PF_F_R_TRUE, PF_SURFACE = range(6)
PF_SIZE = 6


class PlantParams(NamedTuple):
    """analytic: 1 if the analytic contact is applied; radius r (m); pivot_z, surface_z (m);
    tip_radius (m); amp (m), wavenumber (rad/m), phase (rad); k_c (N/m), c_c (N s/m);
    servo_damping (N s/m) of the platform drive."""

    analytic: int
    radius: float
    pivot_z: float
    surface_z: float
    tip_radius: float
    amp: float
    wavenumber: float
    phase: float
    k_c: float
    c_c: float
    servo_damping: float


def make_params(d, info) -> PlantParams:
    s, c = d["surface"], d["contact"]
    return PlantParams(
        analytic=1 if c["model"] == "analytic" else 0, radius=info.arm_radius, pivot_z=info.pivot_z,
        surface_z=info.surface_z, tip_radius=info.tip_radius,
        amp=s["amplitude"] if s["kind"] == "sinusoid" else 0.0,
        wavenumber=2.0 * math.pi / s["wavelength"], phase=s["phase"],
        k_c=c["stiffness"], c_c=c["damping"], servo_damping=d["platform"]["servo_damping"],
    )


def plant_forces(pp, op, t, x_m, xd_m, th, thd, x_p, xd_p, xbar, v_ref, out):
    """Generalised forces of one physics step, written into out (PF_* indices).

    pp: PlantParams; op: OperatorParams; t (s); true joint positions/velocities
    (m, m/s, rad, rad/s); xbar (m) operator mean; v_ref (m/s) platform velocity reference.
    """
    out[PF_F_H] = hand_force(op, t, x_m, xd_m, xbar)
    out[PF_Q_P] = pp.servo_damping * v_ref
    u = -x_p
    out[PF_SURFACE] = height(u, pp.amp, pp.wavenumber, pp.phase)
    if pp.analytic:
        r = pp.radius
        cth = math.cos(th)
        cz = pp.pivot_z - r * math.sin(th) - pp.surface_z
        vz = -r * cth * thd
        fn, nu, nz, _ = sphere_contact(u, cz, -xd_p, vz, pp.tip_radius, pp.amp, pp.wavenumber, pp.phase,
                                       pp.k_c, pp.c_c)
        fz = fn * nz
        out[PF_TAU_R] = -r * cth * fz
        out[PF_Q_P] -= fn * nu
        out[PF_F_CONTACT] = fn
        out[PF_F_R_TRUE] = cth * fz
    else:
        out[PF_TAU_R] = 0.0
        out[PF_F_CONTACT] = 0.0
        out[PF_F_R_TRUE] = 0.0


def mujoco_contact(model, data, info):
    """(normal force N, f_r_true N) of MuJoCo's tip contacts in the last mj_step (mujoco route)."""
    fn_total = 0.0
    fz_total = 0.0
    f6 = np.zeros(6)
    for i in range(data.ncon):
        con = data.contact[i]
        if info.tip_geom not in (con.geom1, con.geom2):
            continue
        mujoco.mj_contactForce(model, data, i, f6)
        normal = con.frame[:3]
        # The force in the contact frame acts on geom2 along +normal (geom1 -> geom2).
        sign = 1.0 if con.geom2 == info.tip_geom else -1.0
        fn_total += f6[0]
        fz_total += sign * f6[0] * normal[2]
    th = data.qpos[info.qadr_r]
    return fn_total, math.cos(th) * fz_total
