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

Signals it logs: TRUTH_SIGNALS, CONTACT_SIGNALS, PLATFORM_SIGNALS (their places in the log: loop/layout.py).
Linear form: `linear_form(pp)` (the contact stiffness about an operating point) goes beside `plant_forces`.
"""
from __future__ import annotations

import math
from typing import NamedTuple

from .contact import sphere_contact
from ..loop.jit import jitable
from .operator import hand_force
from . import surface as surf
from .surface import height

# Outputs of plant_forces.
PF_F_H, PF_TAU_R, PF_Q_P, PF_F_CONTACT, PF_F_R_TRUE = range(5)
PF_SIZE = 5
# The plant's state (one float64 array, `initial_state`): the contact search's warm start, the closest
# point's offset from the tip's profile coordinate (m), kept from step to step (0 at the start).
PS_U_OFFSET = 0
PS_SIZE = 1


def initial_state():
    """The plant's state at the start (PS_SIZE zeros)."""
    import numpy as np
    return np.zeros(PS_SIZE)

#: Logged from the plant's truth (never fed back): the joints, then (after the axes) the contact.
TRUTH_SIGNALS = (
    ("x_m", "m", "true master position"),
    ("x_r", "m", "true replica tip-equivalent position r*theta"),
)
CONTACT_SIGNALS = (
    ("f_r_true", "N", "true contact reaction on the replica, hinge torque / r"),
    ("f_contact", "N", "true contact normal force"),
)
PLATFORM_SIGNALS = (
    ("x_platform", "m", "platform position"),
    ("surface_height", "m", "surface height under the tip, up positive"),
)


class PlantParams(NamedTuple):
    """analytic: 1 if the analytic contact is applied; radius r (m); pivot_z, surface_z (m);
    tip_radius (m); surface: the profile (surface.SurfaceParams); k_c (N/m), c_c (N s/m);
    servo_damping (N s/m) of the platform drive."""

    analytic: int
    radius: float
    pivot_z: float
    surface_z: float
    tip_radius: float
    surface: surf.SurfaceParams
    k_c: float
    c_c: float
    servo_damping: float


def make_params(d, info) -> PlantParams:
    c = d["contact"]
    return PlantParams(
        analytic=1 if c["model"] == "analytic" else 0, radius=info.arm_radius, pivot_z=info.pivot_z,
        surface_z=info.surface_z, tip_radius=info.tip_radius,
        surface=surf.make_params(d),
        k_c=c["stiffness"], c_c=c["damping"], servo_damping=d["platform"]["servo_damping"],
    )


@jitable
def plant_forces(pp, op, t, x_m, xd_m, th, thd, x_p, xd_p, xbar, v_ref, s, out):
    """Generalised forces of one physics step, written into out (PF_* indices); s: the plant's state
    (s[PS_U_OFFSET], the contact search's warm start from the previous call, updated in place).

    pp: PlantParams; op: OperatorParams; t (s); true joint positions/velocities
    (m, m/s, rad, rad/s); xbar (m) operator mean; v_ref (m/s) platform velocity reference.
    """
    out[PF_F_H] = hand_force(op, t, x_m, xd_m, xbar)
    out[PF_Q_P] = pp.servo_damping * v_ref
    u = -x_p
    if pp.analytic:
        r = pp.radius
        cth = math.cos(th)
        cz = pp.pivot_z - r * math.sin(th) - pp.surface_z
        vz = -r * cth * thd
        fn, nu, nz, _, u_star = sphere_contact(u, cz, -xd_p, vz, pp.tip_radius, pp.surface, pp.k_c, pp.c_c,
                                               u + s[PS_U_OFFSET])
        s[PS_U_OFFSET] = u_star - u
        fz = fn * nz
        out[PF_TAU_R] = -r * cth * fz
        out[PF_Q_P] -= fn * nu
        out[PF_F_CONTACT] = fn
        out[PF_F_R_TRUE] = cth * fz
    else:
        out[PF_TAU_R] = 0.0
        out[PF_F_CONTACT] = 0.0
        out[PF_F_R_TRUE] = 0.0


@jitable
def surface_under_tip(pp, x_p):
    """Surface height (m, up positive) under the tip at platform position x_p (m)."""
    return height(pp.surface, -x_p)


@jitable
def sensor_contact(sensordata, adr, th):
    """(normal force N, f_r_true N) from MuJoCo's tip contact sensor (mujoco route).

    The sensor (model.py) reports `found` and then the net contact force in the world frame
    as exerted by its geom1, the tip, on the surface; the force on the tip is its negative.
    Contacts are frictionless (condim 1), so the magnitude is the normal force.
    """
    fx = -sensordata[adr + 1]
    fy = -sensordata[adr + 2]
    fz = -sensordata[adr + 3]
    return math.sqrt(fx * fx + fy * fy + fz * fz), math.cos(th) * fz
