"""The closed loop and the experiment sequence, and the plain-Python reference path.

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

Everything per step, the loop included (`closed_loop`), is a plain function over
explicit numeric state (named tuples of parameters, float arrays), marked
`jitable`: `run_reference` calls it from Python with MuJoCo's Python bindings,
`fastloop.run_compiled` runs the very same source compiled by numba, calling
libmujoco's mj_step directly. Both fill the same preallocated log.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import NamedTuple

import mujoco
import numpy as np

from ..blocks import controllers as ctl
from . import mjlog
from ..blocks import model as model_mod
from ..blocks import operator as opr
from ..blocks import plant as plt
from ..blocks.actuators import amplifier_input, applied_current
from ..errors import SimulationDiverged, SimulationError
from .jit import JITABLE_MODULES, jitable, physics_step
from .layout import SIGNALS  # the logged rows; scenario.py sizes the log from them
from ..blocks.sensors import encoder_count

SIGNAL_INDEX = {name: i for i, (name, _, _) in enumerate(SIGNALS)}



class LoopParams(NamedTuple):
    """Integers and scalars of the loop itself (SI units).

    MuJoCo addresses: qadr_*/dadr_* (qpos/qvel of master, replica, platform), act_* (actuators),
    actadr_m/r (actuator state of the amplifier lag, -1 if none), sens_adr (sensordata of the
    MuJoCo tip contact sensor, -1 for the analytic route). Steps: n_steps control periods of
    `period`, n_sub physics steps of h, log every `decimation`. Sensors: res_m (m/count),
    res_r (rad/count); amplifier limits lim_m, lim_r (A); delayed (0/1). Divergence limits
    xlim_m (m), thlim (rad). Experiment: start_on_contact (0/1), t_min_start (s), f_thr (N),
    hold_steps, v_plat (m/s). radius r (m).
    """

    qadr_m: int
    qadr_r: int
    qadr_p: int
    dadr_m: int
    dadr_r: int
    dadr_p: int
    act_m: int
    act_r: int
    act_p: int
    actadr_m: int
    actadr_r: int
    sens_adr: int
    n_steps: int
    n_sub: int
    decimation: int
    period: float
    h: float
    res_m: float
    res_r: float
    lim_m: float
    lim_r: float
    delayed: int
    xlim_m: float
    thlim: float
    start_on_contact: int
    t_min_start: float
    f_thr: float
    hold_steps: int
    v_plat: float
    radius: float


@dataclass(frozen=True)
class LoopSetup:
    """Everything a loop needs, derived once from a scenario.

    noise_m, noise_r: per-period sensor noise (m, rad) from the scenario's seed.
    """

    d: dict
    model: mujoco.MjModel
    info: model_mod.ModelInfo
    cp: ctl.ControllerParams
    pp: plt.PlantParams
    op: opr.OperatorParams
    lp: LoopParams
    noise_m: np.ndarray
    noise_r: np.ndarray

    @property
    def period(self) -> float:
        return self.lp.period

    @property
    def decimation(self) -> int:
        return self.lp.decimation

    @property
    def n_steps(self) -> int:
        return self.lp.n_steps

    @property
    def n_sub(self) -> int:
        return self.lp.n_sub

    @property
    def n_log(self) -> int:
        return (self.lp.n_steps + self.lp.decimation - 1) // self.lp.decimation


def _hold_steps(hold_time: float, period: float, n_steps: int) -> int:
    """Control periods the contact must hold: ceil(hold_time / period), at most n_steps + 1.

    The hold counter rises by at most one a period, so it never passes n_steps: any count above
    n_steps means "never starts", as n_steps + 1 does (no signal changes), and stays an int64
    (contact_hold_time is unused and unbounded with platform.start: time).
    """
    steps = hold_time / period - 1e-9
    return int(math.ceil(steps)) if steps <= n_steps else n_steps + 1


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
    plat = d["platform"]
    lp = LoopParams(
        qadr_m=info.qadr_m, qadr_r=info.qadr_r, qadr_p=info.qadr_p,
        dadr_m=info.dadr_m, dadr_r=info.dadr_r, dadr_p=info.dadr_p,
        act_m=info.act_m, act_r=info.act_r, act_p=info.act_p,
        actadr_m=int(model.actuator_actadr[info.act_m]), actadr_r=int(model.actuator_actadr[info.act_r]),
        sens_adr=info.sens_adr, n_steps=n_steps, n_sub=n_sub, decimation=int(d["log"]["decimation"]),
        period=period, h=d["timestep"],
        res_m=d["master"]["encoder_resolution"], res_r=d["replica"]["encoder_resolution"],
        lim_m=d["master"]["current_limit"], lim_r=d["replica"]["current_limit"],
        delayed=1 if d["controller"]["computation_delay"] else 0,
        xlim_m=d["master"]["travel_limit"], thlim=d["replica"]["travel_limit"],
        start_on_contact=1 if plat["start"] == "contact" else 0, t_min_start=plat["start_time"],
        f_thr=plat["contact_force_threshold"],
        hold_steps=_hold_steps(plat["contact_hold_time"], period, n_steps), v_plat=plat["velocity"],
        radius=info.arm_radius,
    )
    return LoopSetup(d=d, model=model, info=info, cp=ctl.make_params(d), pp=plt.make_params(d, info),
                     op=opr.make_params(d), lp=lp, noise_m=noise_m, noise_r=noise_r)


@dataclass
class LoopResult:
    """Raw loop output: log (len(SIGNALS) x n_log, a row per signal), sample times, platform start (s, NaN if never)."""

    t: np.ndarray
    log: np.ndarray
    t_platform_start: float


# status vector written by closed_loop
ST_CODE, ST_TIME, ST_VALUE, ST_T_START = 0, 1, 2, 3
ST_SIZE = 4
CODE_OK, CODE_X_M, CODE_THETA = 0, 1, 2


@jitable
def closed_loop(mh, dh, qpos, qvel, ctrl, qfrc, act, sensordata, cp, pp, op, lp, noise_m, noise_r, cs, co, pf,
                log, t_log, status):
    """Run the whole experiment; the same source for the reference and the compiled path.

    mh, dh: MjModel/MjData (Python) or their addresses (compiled), passed to physics_step;
    qpos..sensordata: views of the MjData arrays; cp/pp/op/lp: parameter tuples;
    noise_m/r: per-period sensor noise; cs, co, pf: controller state/output and plant-force
    scratch arrays; log (len(SIGNALS) x n_log), t_log: filled in place; status (ST_SIZE):
    code (CODE_*), time and value of a divergence, platform start time.
    """
    r = lp.radius
    xbar = qpos[lp.qadr_m]
    i_prev_m = 0.0
    i_prev_r = 0.0
    started = False
    t_start = math.nan
    hold = 0
    row = 0
    s_xm = s_th = s_xp = s_fh = s_fn = s_frt = s_surf = s_im = s_ir = 0.0
    for k in range(lp.n_steps):
        t = k * lp.period
        x_m = qpos[lp.qadr_m]
        th = qpos[lp.qadr_r]
        if not (abs(x_m) <= lp.xlim_m):
            status[ST_CODE], status[ST_TIME], status[ST_VALUE] = CODE_X_M, t, x_m
            break
        if not (abs(th) <= lp.thlim):
            status[ST_CODE], status[ST_TIME], status[ST_VALUE] = CODE_THETA, t, th
            break
        # 1-2. sensors and controller
        c_m = encoder_count(x_m, lp.res_m, noise_m[k])
        c_r = encoder_count(th, lp.res_r, noise_r[k])
        ctl.controller_step(cp, cs, c_m, c_r, co)
        # 3. actuators
        i_m = co[ctl.CO_I_M]
        i_r = co[ctl.CO_I_R]
        u_m = amplifier_input(i_m, i_prev_m, lp.delayed)
        u_r = amplifier_input(i_r, i_prev_r, lp.delayed)
        i_prev_m = i_m
        i_prev_r = i_r
        ctrl[lp.act_m] = u_m
        ctrl[lp.act_r] = u_r
        # 4. experiment sequencer (on what the rig knows: the RFOB estimate)
        if not started:
            if lp.start_on_contact:
                hold = hold + 1 if co[ctl.CO_F_R] > lp.f_thr else 0
                if t >= lp.t_min_start and hold >= lp.hold_steps:
                    started = True
                    t_start = t
            elif t >= lp.t_min_start:
                started = True
                t_start = t
        v_ref = lp.v_plat if started else 0.0
        logging = k % lp.decimation == 0
        # 5. physics
        for j in range(lp.n_sub):
            ts = t + j * lp.h
            x_m = qpos[lp.qadr_m]
            x_p = qpos[lp.qadr_p]
            th = qpos[lp.qadr_r]
            plt.plant_forces(pp, op, ts, x_m, qvel[lp.dadr_m], th, qvel[lp.dadr_r], x_p,
                             qvel[lp.dadr_p], xbar, v_ref, pf)
            if j == 0 and logging:
                s_xm, s_th, s_xp = x_m, th, x_p
                s_fh, s_fn, s_frt = pf[plt.PF_F_H], pf[plt.PF_F_CONTACT], pf[plt.PF_F_R_TRUE]
                s_surf = plt.surface_under_tip(pp, x_p)
                s_im = applied_current(u_m, act[lp.actadr_m] if lp.actadr_m >= 0 else 0.0, lp.actadr_m >= 0,
                                       lp.lim_m)
                s_ir = applied_current(u_r, act[lp.actadr_r] if lp.actadr_r >= 0 else 0.0, lp.actadr_r >= 0,
                                       lp.lim_r)
            qfrc[lp.dadr_m] = pf[plt.PF_F_H]
            qfrc[lp.dadr_r] = pf[plt.PF_TAU_R]
            qfrc[lp.dadr_p] = pf[plt.PF_Q_P]
            ctrl[lp.act_p] = (ts - t_start) * lp.v_plat if started else 0.0
            xbar = opr.mean_update(op, xbar, x_m)
            physics_step(mh, dh)
            if j == 0 and logging and lp.sens_adr >= 0:
                # MuJoCo route: the contact sensor holds the step's contact force on the tip.
                s_fn, s_frt = plt.sensor_contact(sensordata, lp.sens_adr, s_th)
        # 6. log
        if logging:
            log[0, row], log[1, row], log[2, row] = s_xm, r * s_th, co[ctl.CO_X_M]
            log[3, row], log[4, row], log[5, row] = co[ctl.CO_X_R], co[ctl.CO_V_M], co[ctl.CO_V_R]
            log[6, row], log[7, row], log[8, row] = co[ctl.CO_F_M], co[ctl.CO_F_R], co[ctl.CO_FDIS_M]
            log[9, row], log[10, row], log[11, row] = co[ctl.CO_FDIS_R], s_frt, s_fn
            log[12, row], log[13, row], log[14, row], log[15, row] = s_fh, -s_fh, i_m, i_r
            log[16, row], log[17, row], log[18, row], log[19, row] = s_im, s_ir, s_xp, s_surf
            log[20, row], log[21, row] = co[ctl.CO_A_M], co[ctl.CO_A_R]
            t_log[row] = t
            row += 1
    status[ST_T_START] = t_start
    return row


_DIVERGED = {CODE_X_M: "x_m (master position, m)", CODE_THETA: "theta (replica angle, rad)"}


def new_buffers(setup: LoopSetup):
    """Preallocated state, scratch and log arrays of one run (both paths call it just before the loop:
    MuJoCo's warnings are collected from here to finish())."""
    mjlog.begin()
    return (ctl.initial_state(), np.zeros(ctl.CO_SIZE), np.zeros(plt.PF_SIZE),
            np.empty((len(SIGNALS), setup.n_log)), np.empty(setup.n_log), np.zeros(ST_SIZE))


mjlog.install()  # no MUJOCO_LOG.TXT, no console lines: warnings go into the run's error message

_MUJOCO_WARNINGS = (
    (mujoco.mjtWarning.mjWARN_BADQACC, "non-finite or huge accelerations"),
    (mujoco.mjtWarning.mjWARN_BADQPOS, "non-finite or huge positions"),
    (mujoco.mjtWarning.mjWARN_BADQVEL, "non-finite or huge velocities"),
    (mujoco.mjtWarning.mjWARN_BADCTRL, "non-finite or huge current references (MuJoCo zeroed them)"),
)


def finish(setup: LoopSetup, data, log, t_log, status) -> LoopResult:
    """Turn a loop's status into a LoopResult, or a SimulationDiverged / SimulationError."""
    code = int(status[ST_CODE])
    said = mjlog.describe(mjlog.end())  # MuJoCo's own words, part of the one error line (never printed)
    if code != CODE_OK:
        limit = setup.lp.xlim_m if code == CODE_X_M else setup.lp.thlim
        err = SimulationDiverged(float(status[ST_TIME]), _DIVERGED[code], float(status[ST_VALUE]), limit)
        err.args = (err.args[0] + said,)
        raise err
    for warning, what in _MUJOCO_WARNINGS:
        count = int(data.warning[warning].number)
        if count:
            raise SimulationError(f"simulation diverged: MuJoCo reported {what} {count} time(s) "
                                  f"({warning.name}){said}")
    mjlog.warn(said)  # a run that completed: any other MuJoCo warning as one Python warning
    return LoopResult(t=t_log, log=log, t_platform_start=float(status[ST_T_START]))


def run_reference(setup: LoopSetup) -> LoopResult:
    """The plain-Python closed loop (reference path)."""
    data = mujoco.MjData(setup.model)
    cs, co, pf, log, t_log, status = new_buffers(setup)
    try:
        closed_loop(setup.model, data, data.qpos, data.qvel, data.ctrl, data.qfrc_applied, data.act,
                    data.sensordata, setup.cp, setup.pp, setup.op, setup.lp, setup.noise_m, setup.noise_r, cs, co, pf,
                    log, t_log, status)
    except BaseException:  # Ctrl-C inside the loop: stop collecting, or later warnings would vanish into it
        mjlog.end()
        raise
    return finish(setup, data, log, t_log, status)


#: The modules compiled into the closed loop: every module with a `jitable` function that this module's imports
#: brought in, itself included (recorded by the decorator; taken now, so a module imported later, such as
#: identify, which keys its own kernel, does not change the closed loop's cache key).
KERNEL_MODULES = tuple(sorted(JITABLE_MODULES))
