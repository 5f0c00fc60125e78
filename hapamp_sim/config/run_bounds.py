"""The run's size before any simulation: its step counts, arrays, travel, encoder counts and MuJoCo's body
limits (`size_checks`, exit 2 naming the key), its estimated cost (`run_cost`) and the note `hapamp run` writes
for a long one (`long_run_note`).
"""
from __future__ import annotations

import math
from typing import Any, Callable, Dict, Mapping, Optional, Tuple

from ..blocks import surface_checks
from ..errors import ScenarioError
from ..loop.layout import SIGNALS

# Limits that keep every accepted scenario runnable (checked before any simulation):
#: MuJoCo's mjMINVAL: the compiler refuses a moving body whose mass or any inertia is below it.
MJ_MINVAL = 1e-15
#: Physics steps (duration / timestep) one run may take.
MAX_PHYSICS_STEPS = 10**9
#: The run-time estimate, compiled engine on one core: seconds per control period (the controller,
#: sensors and log) and per physics step, from two runs: timestep = 1e-7 s, 2e8 steps (5.7e5 periods)
#: in 119 s, and timestep = control_period, 3.12e7 steps and periods in 104 s. (The reference engine
#: ran 4.7e4-7.6e4 steps/s on a 0.2 s run, about 5-50 times slower.)
SECONDS_PER_PERIOD = 2.7e-6
SECONDS_PER_STEP = 5.9e-7
#: MuJoCo-route hfields above this many samples are named in the note: contact on a 10^6-sample one
#: made a 0.2 s run take 34 s (review measurement), far above the per-step estimate.
HFIELD_NOTE_COLUMNS = 10**5
#: Bytes of the per-run arrays (log rows, sample times, two noise streams) a run may allocate.
MEMORY_BUDGET = 2 << 30
LOG_ROWS = len(SIGNALS) + 1  # the logged signals and the time row
#: Samples of the MuJoCo-route hfield along the travel; the platform travel velocity * duration.
MAX_HFIELD_COLUMNS = 10**6
MAX_TRAVEL = 100.0  # m
#: Largest encoder count: floats hold every integer up to 2**53 exactly.
COUNT_MAX = float(2**53)


def _hms(seconds: float) -> str:
    """A duration for a message: 3.2 s, 12 min, 5.1 h, 40 days."""
    if not math.isfinite(seconds):
        return "forever"
    if seconds < 120:
        return f"{seconds:.2g} s" if seconds < 10 else f"{seconds:.0f} s"
    if seconds < 7200:
        return f"{seconds / 60:.0f} min"
    if seconds < 172800:
        return f"{seconds / 3600:.1f} h"
    return f"{seconds / 86400:.3g} days"


def run_cost(f: Mapping[str, Any]) -> Tuple[float, float]:
    """(physics steps, estimated seconds on one core, compiled engine) of a resolved scenario's flat values."""
    steps = f["duration"] / f["timestep"]
    return steps, f["duration"] / f["control_period"] * SECONDS_PER_PERIOD + steps * SECONDS_PER_STEP


def _rate_text() -> str:
    return (f"{SECONDS_PER_PERIOD * 1e6:.2g} us a control period + {SECONDS_PER_STEP * 1e6:.2g} us a physics "
            "step, compiled engine")


def _hfield_columns(f: Mapping[str, Any]) -> float:
    return surface_checks.hfield_columns(f)


#: `hapamp run` notes on stderr a run estimated to take longer than this (s).
LONG_RUN_S = 30.0


def long_run_note(f: Mapping[str, Any]) -> Optional[str]:
    """One line for stderr when a run is estimated to take more than LONG_RUN_S, else None."""
    steps, cost = run_cost(f)
    cols = _hfield_columns(f)
    big = cols > HFIELD_NOTE_COLUMNS
    if cost <= LONG_RUN_S and not big:
        return None
    note = f"note: {steps:.3g} physics steps (duration / timestep); about {_hms(cost)} at {_rate_text()}"
    if big:
        note += (f"; the hfield has {cols:.3g} samples (contact.hfield_resolution), which can make each step "
                 f"far slower (10^6 samples: 34 s for 0.2 s)")
    return note


def run_bytes(f) -> int:
    """Bytes of the run's own arrays: the two sensor noises per control period and the log (flat values f)."""
    n_steps = round(f["duration"] / f["control_period"])
    n_log = -(-n_steps // max(int(f["log.decimation"]), 1))
    return 8 * (2 * n_steps + LOG_ROWS * n_log)


def size_checks(f: Dict[str, Any], err: Callable[[str, str], ScenarioError]) -> None:
    """Step counts, array sizes and MuJoCo's body limits: what would crash or never end after the build."""
    dt, h, dur = f["control_period"], f["timestep"], f["duration"]
    per_period = dt / h
    if per_period > MAX_PHYSICS_STEPS:
        raise err("timestep", f"{h!r} s gives {per_period:.3g} physics steps per control period "
                              f"(control_period / timestep); the limit for a whole run is {MAX_PHYSICS_STEPS:.0e}")
    periods = dur / dt
    steps, cost = run_cost(f)
    if steps > MAX_PHYSICS_STEPS:
        key = "duration" if periods > MAX_PHYSICS_STEPS else "timestep"
        raise err(key, f"the run would take {steps:.3g} physics steps (duration / timestep = {dur!r} / {h!r}), "
                       f"about {_hms(cost)} at {_rate_text()}; the limit is "
                       f"{MAX_PHYSICS_STEPS:.0e} (shorten duration or lengthen timestep)")
    n_steps = round(periods)
    dec = f["log.decimation"]
    if dec > max(n_steps, 1):
        raise err("log.decimation", f"{dec:.6g} control periods per logged sample is more than the run has "
                                    f"({n_steps}: duration / control_period)")
    n_log = -(-n_steps // dec)
    nbytes = run_bytes(f)
    if nbytes > MEMORY_BUDGET:
        key = "duration" if 16 * n_steps > MEMORY_BUDGET // 2 else "log.decimation"
        raise err(key, f"the run's arrays would take {nbytes / 2**30:.3g} GiB ({n_steps} control periods, "
                       f"{n_log} logged samples of {LOG_ROWS} rows) and the memory budget is "
                       f"{MEMORY_BUDGET / 2**30:g} GiB; shorten duration or raise log.decimation")
    fs = 1.0 / (dt * dec)
    if f["analysis.min_peak_frequency"] >= 0.5 * fs:
        raise err("analysis.min_peak_frequency",
                  f"{f['analysis.min_peak_frequency']!r} Hz is not below the log's Nyquist frequency "
                  f"1 / (2 control_period log.decimation) = {0.5 * fs:.6g} Hz")
    if f["platform.start"] == "contact" and f["platform.contact_hold_time"] > dur:
        # (unused with platform.start: time; simulate.prepare bounds its step count)
        raise err("platform.contact_hold_time", f"{f['platform.contact_hold_time']!r} s is longer than the run "
                                                f"(duration = {dur!r} s): the platform could never start")
    travel = f["platform.velocity"] * dur
    if not travel <= MAX_TRAVEL:
        raise err("platform.velocity", f"the platform would travel {travel:.3g} m (platform.velocity * duration); the model's "
                       f"surface is built along the travel, at most {MAX_TRAVEL:g} m")
    # Encoder counts floor((x + n) / resolution): the loop stops before |x| passes travel_limit, and
    # |n| < 10 rms (P = 1.5e-23 a sample). Up to 2**53 the float count is exact and the compiled
    # path's int64 (2**63) cannot overflow, so both paths count alike; past it they do not.
    for side in ("master", "replica"):
        lim, res, rms = (f[f"{side}.travel_limit"], f[f"{side}.encoder_resolution"],
                         f[f"{side}.position_noise"])
        if rms > lim:
            raise err(f"{side}.position_noise", f"{rms!r} is more than the travel limit "
                                                f"({side}.travel_limit = {lim!r}): the counts would be noise")
        counts = (lim + 10.0 * rms) / res
        if not counts <= COUNT_MAX:
            raise err(f"{side}.encoder_resolution",
                      f"{res!r} gives up to {counts:.3g} counts over travel_limit + 10 position_noise = "
                      f"{lim + 10.0 * rms:.6g}; counts are exact only up to 2^53 = {COUNT_MAX:.3g} (at least "
                      f"{(lim + 10.0 * rms) / COUNT_MAX:.3g})")
    if not 0.5 * f["surface.width"] > 0.0:  # MuJoCo refuses an hfield or box half-size that rounds to 0
        raise err("surface.width", f"{f['surface.width']!r} m: half of it rounds to 0, a size MuJoCo refuses")
    surface_checks.check_extent(f, err, MAX_HFIELD_COLUMNS)  # the hfield over the travel and its margins
    # MuJoCo refuses a moving body whose mass or principal inertia is below mjMINVAL, and a
    # diagonal inertia that breaks A + B >= C. model.py builds the arm as mass m with
    # J = m r^2 about the hinge, I_com = J - m l_c^2 about x and z and 0.01 J about y (the arm's
    # axis): I_com + I_com >= 0.01 J holds while l_c <= r sqrt(0.995).
    for key in ("master.mass", "replica.mass", "platform.mass"):
        if f[key] < MJ_MINVAL:
            raise err(key, f"{f[key]!r} kg is below MuJoCo's minimum body mass (mjMINVAL = {MJ_MINVAL:g} kg)")
    m, r, lc = f["replica.mass"], f["replica.arm_radius"], f["replica.com_distance"]
    inertia = m * r * r
    i_com = inertia - m * lc * lc
    if 0.01 * inertia < MJ_MINVAL:
        raise err("replica.arm_radius", f"the arm's inertia 0.01 replica.mass arm_radius^2 = {0.01 * inertia:.3g} "
                                        f"kg m^2 is below MuJoCo's minimum (mjMINVAL = {MJ_MINVAL:g})")
    if lc < r and (i_com < MJ_MINVAL or i_com + i_com < 0.01 * inertia):
        raise err("replica.com_distance",
                  f"{lc!r} m leaves the arm an inertia about its centre of mass (J - mass com_distance^2 = "
                  f"{i_com:.3g} kg m^2) that MuJoCo refuses (A + B >= C with 0.01 J about the arm's axis); "
                  f"com_distance must be at most arm_radius * sqrt(0.995) = {r * math.sqrt(0.995):.6g} m")
    if not math.isfinite(f["replica.model_gravity_force"]):
        raise err("replica.model_gravity_force", "replica.mass * physics.gravity * replica.com_distance / "
                                                 "replica.arm_radius is not a finite number; give it, or smaller "
                                                 "values")
