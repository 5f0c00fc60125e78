"""The closed loop and the experiment sequence (plain-Python reference path).

Per control period T (= n_sub physics steps h):
 1. sensors: true joint positions -> encoder counts (seeded noise, quantisation);
 2. controller_step: counts -> velocities -> DOB/RFOB -> control law -> I_ref;
 3. actuators: optional one-sample delay -> amplifier input (MuJoCo ctrl);
 4. experiment sequencer: platform start once the RFOB replica force has held
    above the threshold (or at a fixed time), drive reference x = v (t - t_start);
 5. n_sub times: plant forces (operator, analytic contact, drive feed-forward)
    -> qfrc_applied -> mj_step;
 6. every `log.decimation` periods a row of signals at the period's start time.

The sequencer reads only what the rig knows (the RFOB estimate). The truth
(MuJoCo state, contact force) is logged, never fed back.

Everything per step is a plain function over explicit numeric state
(`ControllerParams`/`PlantParams` named tuples, float arrays), so the same
functions can be compiled; this module keeps the plain version as the reference.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import mujoco
import numpy as np

from . import controllers as ctl
from . import model as model_mod
from . import operator as opr
from . import plant as plt
from .actuators import amplifier_input, applied_current
from .errors import SimulationDiverged
from .sensors import encoder_count

# Logged signals: (name, unit, description). Order = columns of the log array.
SIGNALS = (
    ("x_m", "m", "true master position"),
    ("x_r", "m", "true replica tip-equivalent position r*theta"),
    ("x_m_enc", "m", "master encoder position (what the controller sees)"),
    ("x_r_enc", "m", "replica encoder position r*theta_enc"),
    ("v_m", "m/s", "master pseudo-derivative velocity"),
    ("v_r", "m/s", "replica pseudo-derivative velocity"),
    ("f_m", "N", "master RFOB reaction force estimate"),
    ("f_r", "N", "replica RFOB reaction force estimate"),
    ("f_dis_m", "N", "master DOB disturbance estimate"),
    ("f_dis_r", "N", "replica DOB disturbance estimate"),
    ("f_r_true", "N", "true contact reaction on the replica, hinge torque / r"),
    ("f_contact", "N", "true contact normal force"),
    ("f_h", "N", "operator force on the master, +x push"),
    ("f_m_true", "N", "true master reaction force, -f_h"),
    ("i_m_ref", "A", "master current reference"),
    ("i_r_ref", "A", "replica current reference"),
    ("i_m", "A", "master current applied"),
    ("i_r", "A", "replica current applied"),
    ("x_platform", "m", "platform position"),
    ("surface_height", "m", "surface height under the tip, up positive"),
    ("xdd_m_ref", "m/s^2", "master acceleration reference"),
    ("xdd_r_ref", "m/s^2", "replica acceleration reference"),
)
SIGNAL_INDEX = {name: i for i, (name, _, _) in enumerate(SIGNALS)}


@dataclass(frozen=True)
class LoopSetup:
    """Everything a loop needs, derived once from a scenario.

    n_steps control periods of `period` s, n_sub physics steps each; decimation;
    noise_m, noise_r: per-period sensor noise (m, rad) from the scenario's seed.
    """

    d: dict
    model: mujoco.MjModel
    info: model_mod.ModelInfo
    cp: ctl.ControllerParams
    pp: plt.PlantParams
    op: opr.OperatorParams
    period: float
    n_steps: int
    n_sub: int
    decimation: int
    noise_m: np.ndarray
    noise_r: np.ndarray


def prepare(scenario) -> LoopSetup:
    """Build the model and parameter tuples of a (resolved) scenario."""
    d = scenario.data if hasattr(scenario, "data") else scenario
    _, model, info = model_mod.build(d)
    period = d["control_period"]
    n_sub = int(round(period / d["timestep"]))
    n_steps = int(round(d["duration"] / period))
    rng = np.random.default_rng(d["seed"])
    # Two independent streams in a fixed order, so the same seed gives the same noise.
    noise_m = rng.normal(0.0, d["master"]["position_noise"], n_steps) if d["master"]["position_noise"] > 0 \
        else np.zeros(n_steps)
    noise_r = rng.normal(0.0, d["replica"]["position_noise"], n_steps) if d["replica"]["position_noise"] > 0 \
        else np.zeros(n_steps)
    return LoopSetup(d=d, model=model, info=info, cp=ctl.make_params(d), pp=plt.make_params(d, info),
                     op=opr.make_params(d), period=period, n_steps=n_steps, n_sub=n_sub,
                     decimation=d["log"]["decimation"], noise_m=noise_m, noise_r=noise_r)


@dataclass
class LoopResult:
    """Raw loop output: log rows (n_log x len(SIGNALS)), their times, platform start time (s, NaN if never)."""

    t: np.ndarray
    log: np.ndarray
    t_platform_start: float


def run_reference(setup: LoopSetup) -> LoopResult:
    """The plain-Python closed loop (reference path)."""
    d, model, info, cp, pp, op = setup.d, setup.model, setup.info, setup.cp, setup.pp, setup.op
    data = mujoco.MjData(model)
    qpos, qvel, ctrl, qfrc, act = data.qpos, data.qvel, data.ctrl, data.qfrc_applied, data.act
    qm, qr, qp = info.qadr_m, info.qadr_r, info.qadr_p
    dm, dr, dp = info.dadr_m, info.dadr_r, info.dadr_p
    am, ar, ap = info.act_m, info.act_r, info.act_p
    actadr_m, actadr_r = int(model.actuator_actadr[am]), int(model.actuator_actadr[ar])
    lag_m, lag_r = actadr_m >= 0, actadr_r >= 0
    res_m, res_r = d["master"]["encoder_resolution"], d["replica"]["encoder_resolution"]
    lim_m, lim_r = d["master"]["current_limit"], d["replica"]["current_limit"]
    xlim_m, thlim = d["master"]["travel_limit"], d["replica"]["travel_limit"]
    delayed = bool(d["controller"]["computation_delay"])
    plat = d["platform"]
    start_on_contact = plat["start"] == "contact"
    t_min_start, f_thr = plat["start_time"], plat["contact_force_threshold"]
    hold_steps = int(math.ceil(plat["contact_hold_time"] / setup.period - 1e-9))
    v_plat = plat["velocity"]
    h = d["timestep"]
    mujoco_route = not pp.analytic

    n_steps, n_sub, dec = setup.n_steps, setup.n_sub, setup.decimation
    n_log = (n_steps + dec - 1) // dec
    log = np.empty((n_log, len(SIGNALS)))
    t_log = np.empty(n_log)
    cs = ctl.initial_state()
    co = np.zeros(ctl.CO_SIZE)
    pf = np.zeros(plt.PF_SIZE)
    xbar = float(qpos[qm])
    i_prev_m = i_prev_r = 0.0
    started = False
    t_start = math.nan
    hold = 0
    row = 0
    for k in range(n_steps):
        t = k * setup.period
        x_m, th, x_p = float(qpos[qm]), float(qpos[qr]), float(qpos[qp])
        if not (abs(x_m) <= xlim_m):
            raise SimulationDiverged(t, "x_m (master position, m)", x_m, xlim_m)
        if not (abs(th) <= thlim):
            raise SimulationDiverged(t, "theta (replica angle, rad)", th, thlim)
        # 1-2. sensors and controller
        c_m = encoder_count(x_m, res_m, setup.noise_m[k])
        c_r = encoder_count(th, res_r, setup.noise_r[k])
        ctl.controller_step(cp, cs, c_m, c_r, co)
        # 3. actuators
        u_m = amplifier_input(co[ctl.CO_I_M], i_prev_m, delayed)
        u_r = amplifier_input(co[ctl.CO_I_R], i_prev_r, delayed)
        i_prev_m, i_prev_r = co[ctl.CO_I_M], co[ctl.CO_I_R]
        ctrl[am] = u_m
        ctrl[ar] = u_r
        # 4. experiment sequencer
        if not started:
            if start_on_contact:
                hold = hold + 1 if co[ctl.CO_F_R] > f_thr else 0
                if t >= t_min_start and hold >= hold_steps:
                    started, t_start = True, t
            elif t >= t_min_start:
                started, t_start = True, t
        v_ref = v_plat if started else 0.0
        logging = k % dec == 0
        # 5. physics
        for j in range(n_sub):
            ts = t + j * h
            x_m, xd_m = float(qpos[qm]), float(qvel[dm])
            th, thd = float(qpos[qr]), float(qvel[dr])
            x_p, xd_p = float(qpos[qp]), float(qvel[dp])
            plt.plant_forces(pp, op, ts, x_m, xd_m, th, thd, x_p, xd_p, xbar, v_ref, pf)
            if j == 0 and logging:
                snap = (x_m, th, x_p, pf[plt.PF_F_H], pf[plt.PF_F_CONTACT], pf[plt.PF_F_R_TRUE],
                        pf[plt.PF_SURFACE],
                        applied_current(u_m, act[actadr_m] if lag_m else 0.0, lag_m, lim_m),
                        applied_current(u_r, act[actadr_r] if lag_r else 0.0, lag_r, lim_r))
            qfrc[dm] = pf[plt.PF_F_H]
            qfrc[dr] = pf[plt.PF_TAU_R]
            qfrc[dp] = pf[plt.PF_Q_P]
            ctrl[ap] = (t - t_start) * v_plat if started else 0.0
            xbar = opr.mean_update(op, xbar, x_m)
            mujoco.mj_step(model, data)
            if j == 0 and logging and mujoco_route:
                fn, frt = plt.mujoco_contact(model, data, info)
                snap = snap[:4] + (fn, frt) + snap[6:]
        # 6. log
        if logging:
            sx_m, sth, sx_p, sfh, sfn, sfrt, ssurf, si_m, si_r = snap
            log[row] = (sx_m, pp.radius * sth, co[ctl.CO_X_M], co[ctl.CO_X_R], co[ctl.CO_V_M], co[ctl.CO_V_R],
                        co[ctl.CO_F_M], co[ctl.CO_F_R], co[ctl.CO_FDIS_M], co[ctl.CO_FDIS_R], sfrt, sfn,
                        sfh, -sfh, co[ctl.CO_I_M], co[ctl.CO_I_R], si_m, si_r, sx_p, ssurf,
                        co[ctl.CO_A_M], co[ctl.CO_A_R])
            t_log[row] = t
            row += 1
    return LoopResult(t=t_log, log=log, t_platform_start=t_start)
