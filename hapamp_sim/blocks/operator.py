"""Operator: the hand on the master (docs/contract.md, "One experiment").

impedance (default):  f_h = F_op(t) - K_h (x_m - xbar_m) - B_h xd_m
constant_force:       f_h = F_op(t)
recorded:             f_h = f_rec(t), a recorded hand force (operator.recording: a CSV t_s,f_h_N or a run's
                      signals.npz), linearly interpolated onto every physics step (recording.hand_force_table) and
                      played through the excitation's table below (F_op = 0, no impedance, no excitation)
F_op ramps linearly from 0 to the pressing force over `ramp_time`, plus, with operator.excitation.kind
multisine, a periodic excitation e(t) (docs/transparency.md), or with kind noise the hand's force noise
(docs/classification.md, "Force noise"): F_op(t) = ramp(t) + e(t). e is precomputed once
(`excitation_table`, one value per physics step over one excitation period, the multisine or the noise sampled
at each control period's start and held over it; the noise's table spans the whole run from its start, so it
never repeats) and read by index: e = table[(i - i0) mod N] for the physics step
i = round(t / h) >= i0 (the start), 0 before; so a step costs one load and no sin(). xbar_m is a
slow mean of x_m, d xbar/dt = (x_m - xbar) / tau_h, integrated exactly over each
physics step. f_h acts on the master along +x (the push direction), so the
master's reaction force is f_m^ext = -f_h. The hand is part of the plant: it
uses the true master position and velocity.

State: one float64 array of OP_SIZE (`initial_state`): OP_XBAR, xbar_m (m), set to the master's start
position by the loop. Signals it logs: SIGNALS.
Linear form: `linear_form(p)` (K_h, B_h, the mean's pole) beside `hand_force` and `mean_update`.
"""
from __future__ import annotations

import math
from typing import NamedTuple
from ..jit import jitable

#: The operator models (scenario `operator.model`), in the order the docs list them; make_params decodes them.
MODELS = ("impedance", "constant_force", "recorded")

#: Logged by the operator.
SIGNALS = (
    ("f_h", "N", "operator force on the master, +x push"),
    ("f_m_true", "N", "true master reaction force, -f_h"),
)


OP_XBAR = 0
OP_SIZE = 1


class OperatorParams(NamedTuple):
    """impedance: 1 or 0; force (N), ramp_time (s), stiffness (N/m), damping (N s/m);
    mean_gain = 1 - exp(-h / tau_h) for the physics step h."""

    impedance: int
    force: float
    ramp_time: float
    stiffness: float
    damping: float
    mean_gain: float
    # the excitation (off by default, so older callers that build the tuple by name keep working):
    # exc_on 1/0; exc_inv_h = 1 / h (1/s); exc_start i0 (physics steps); exc_table (N,) in N, one period
    exc_on: int = 0
    exc_inv_h: float = 0.0
    exc_start: int = 0
    exc_table: object = (0.0,)


#: Operator excitation kinds (scenario `operator.excitation.kind`).
EXCITATIONS = ("none", "multisine", "noise")


#: SeedSequence stream of the force noise (the surface's random kinds use 1 and 2, blocks/surface_kinds.py).
NOISE_STREAM = 3


def noise_samples(n, rms, f_min, f_max, dt, seed):
    """(n,) band-limited Gaussian noise (N), one sample per dt (s): white Gaussian samples from
    numpy.random.default_rng(SeedSequence([seed, NOISE_STREAM])) (its own stream: the encoder noise draws from
    default_rng(seed), so the same seed gives independent noises), their DFT bins outside [f_min, f_max] Hz zeroed (an ideal band-pass over
    the n-sample record, so the record is one period of a circular process), scaled to the sample rms `rms`
    exactly. Linear in Gaussian samples, so each value stays Gaussian. Raises ValueError when no DFT bin k / (n dt)
    lies in the band."""
    import numpy as np
    rng = np.random.default_rng(np.random.SeedSequence([int(seed), NOISE_STREAM]))
    w = np.fft.rfft(rng.standard_normal(n))
    f = np.fft.rfftfreq(n, dt)
    band = (f >= f_min) & (f <= f_max)
    if not band.any():
        raise ValueError(f"no frequency k / {n * dt:.9g} s lies in [{f_min:g}, {f_max:g}] Hz")
    x = np.fft.irfft(np.where(band, w, 0.0), n)
    r = math.sqrt(float(np.mean(x * x)))
    return x * (rms / r) if r > 0.0 else x


def noise_length(d):
    """(control periods the noise table holds, start step i0): from operator.excitation.start (rounded to a
    control period) to the end of the run, plus one, so the table never wraps within the run."""
    cp = d["control_period"]
    n_sub = int(round(cp / d["timestep"]))
    j0 = int(round(d["operator"]["excitation"]["start"] / cp))
    n = max(2, int(math.ceil(d["duration"] / cp)) - j0 + 1)
    return n, j0 * n_sub


def excitation_table(d):
    """(table (N,) in N over one period at the physics step, start step i0): the multisine of
    operator.excitation.* (frf.design.operator_multisine), or with kind noise `noise_samples` over the run
    (`noise_length`), sampled at each control period's start and held
    over its n_sub physics steps."""
    import numpy as np
    n_sub = int(round(d["control_period"] / d["timestep"]))
    x = d["operator"]["excitation"]
    if x["kind"] == "noise":
        n, i0 = noise_length(d)
        seed = x["seed"] if x.get("seed") is not None else d["seed"]
        e = noise_samples(n, x["rms"], x["f_min"], x["f_max"], d["control_period"], seed)
        return np.repeat(e, n_sub), i0
    from ..frf import design
    ms = design.operator_multisine(d)
    e = ms.one_period(d["control_period"])
    i0 = int(round(d["operator"]["excitation"]["start"] / d["control_period"])) * n_sub
    return np.repeat(e, n_sub), i0


#: the most physics steps one period of the operator excitation's table may hold (8 bytes each: 80 MB)
MAX_EXCITATION_TABLE = 10_000_000


def check(f, err, max_lines: int) -> None:
    """Raise err(key, message) for operator.excitation.* that cannot run (the scenario's flat values f):
    lines between f_min and f_max, below the logged Nyquist rate, a table of a bounded size, at most max_lines
    lines (docs/transparency.md)."""
    if f["operator.excitation.kind"] == "none":
        return
    pre = "operator.excitation."
    fmin, fmax, per = f[pre + "f_min"], f[pre + "f_max"], f[pre + "period"]
    if fmin > fmax:
        raise err(pre + "f_min", f"{fmin!r} Hz is above {pre}f_max = {fmax!r} Hz")
    ts = f["control_period"] * f["log.decimation"]
    if fmax >= 0.5 / ts:
        raise err(pre + "f_max", f"{fmax!r} Hz must be below the logged samples' Nyquist rate "
                                 f"1 / (2 control_period log.decimation) = {0.5 / ts:.6g} Hz")
    if f[pre + "kind"] == "noise":
        _check_noise(f, err)
        return
    if per / f["timestep"] > MAX_EXCITATION_TABLE:
        raise err(pre + "period", f"{per!r} s is {per / f['timestep']:.3g} physics steps, more than the "
                                  f"{MAX_EXCITATION_TABLE:.0e} the excitation's table may hold")
    from ..frf.design import harmonics
    n = max(1, int(round(per / ts)))
    lines = harmonics(fmin, fmax, n * ts, f[pre + "lines"], f[pre + "lines_per_decade"], max_lines + 1)
    if not lines and 1.0 / (n * ts) > fmax:  # the period is too short: even the first line is above the band
        raise err(pre + "period", f"{per!r} s puts the first line 1 / P = {1.0 / (n * ts):.6g} Hz above {pre}f_max = "
                                  f"{fmax!r} Hz: lengthen the period")
    if not lines:
        raise err(pre + "f_min", f"no {f[pre + 'lines']} line k / P lies in [{fmin!r}, {fmax!r}] Hz for the "
                                 f"period P = {n * ts:.9g} s (lines at multiples of 1 / P)")
    if len(lines) > max_lines:
        raise err(pre + "f_max", f"more than {max_lines} lines between f_min and f_max for the period "
                                 f"P = {n * ts:.9g} s (`hapamp frf`'s surface takes at most {max_lines} components): "
                                 f"narrow the band, shorten the period or set lines_per_decade")


def _check_noise(f, err) -> None:
    """operator.excitation.kind noise: a table spanning the run (bounded), and a band holding at least one DFT
    bin of that record (noise_samples)."""
    pre = "operator.excitation."
    cp, h = f["control_period"], f["timestep"]
    j0 = int(round(f[pre + "start"] / cp))
    n = max(2, int(math.ceil(f["duration"] / cp)) - j0 + 1)
    steps = n * int(round(cp / h))
    if steps > MAX_EXCITATION_TABLE:
        raise err(pre + "kind", f"noise: the table spans the run from {pre}start to duration, {steps:.3g} "
                                f"physics steps, more than the {MAX_EXCITATION_TABLE:.0e} it may hold: shorten "
                                f"duration or start the noise later")
    df = 1.0 / (n * cp)  # numpy.fft.rfftfreq's bins are k * df, computed so: the same test as noise_samples'
    fmin, fmax = f[pre + "f_min"], f[pre + "f_max"]
    k = max(0, math.ceil(fmin / df))
    while k > 0 and (k - 1) * df >= fmin:
        k -= 1
    while k * df < fmin:
        k += 1
    if k * df > fmax or k > n // 2:
        raise err(pre + "f_min", f"noise: no frequency k / {n * cp:.9g} s (the record from {pre}start to "
                                 f"duration) lies in [{fmin!r}, {fmax!r}] Hz: widen the band")


def make_params(d) -> OperatorParams:
    o = d["operator"]
    if o["model"] not in MODELS:
        raise ValueError(f"unknown operator model {o['model']!r}")
    import numpy as np
    exc = o.get("excitation") or {"kind": "none"}
    if o["model"] == "recorded":  # the recorded force through the table from step 0; F_op 0 (resolve checks it)
        from .recording_file import hand_force_table
        table = hand_force_table(d)
        return OperatorParams(impedance=0, force=0.0, ramp_time=0.0, stiffness=0.0, damping=0.0,
                              mean_gain=1.0 - math.exp(-d["timestep"] / o["mean_time_constant"]), exc_on=1,
                              exc_inv_h=1.0 / d["timestep"], exc_start=0,
                              exc_table=np.ascontiguousarray(table, float))
    if exc["kind"] in ("multisine", "noise"):
        table, i0 = excitation_table(d)
        on = 1
    else:
        table, i0, on = np.zeros(1), 0, 0
    return OperatorParams(
        impedance=1 if o["model"] == "impedance" else 0, force=o["force"], ramp_time=o["ramp_time"],
        stiffness=o["stiffness"], damping=o["damping"],
        mean_gain=1.0 - math.exp(-d["timestep"] / o["mean_time_constant"]),
        exc_on=on, exc_inv_h=1.0 / d["timestep"], exc_start=i0, exc_table=np.ascontiguousarray(table, float),
    )


def initial_state():
    """The operator's state (OP_SIZE): the loop sets xbar to the master's start position."""
    import numpy as np
    return np.zeros(OP_SIZE)


@jitable
def pressing_force(t, force, ramp_time):
    """F_op(t) in N."""
    if ramp_time <= 0.0 or t >= ramp_time:
        return force
    return force * t / ramp_time


@jitable
def excitation_force(p, t):
    """e(t) (N): the excitation table's value at the physics step round(t / h), 0 before its start."""
    i = int(t * p.exc_inv_h + 0.5) - p.exc_start
    if i < 0:
        return 0.0
    return p.exc_table[i % len(p.exc_table)]


@jitable
def hand_force(p, t, x_m, xd_m, xbar):
    """f_h (N) on the master at time t (s), true position x_m (m), velocity xd_m (m/s)."""
    f = pressing_force(t, p.force, p.ramp_time)
    if p.exc_on:
        f += excitation_force(p, t)
    if p.impedance:
        f -= p.stiffness * (x_m - xbar) + p.damping * xd_m
    return f


@jitable
def mean_update(p, s, x_m):
    """Advance xbar_m = s[OP_XBAR] over one physics step (exact for x_m held over the step)."""
    xbar = s[OP_XBAR]
    s[OP_XBAR] = xbar + p.mean_gain * (x_m - xbar)


def linear_form(p):
    """Linear form of hand_force and mean_update over one physics step (exact: both are linear).

    State xbar (m); inputs x_m (m), v_m (m/s), f_op (N, the pressing force's deviation); output f_h (N):
    f_h = f_op - K_h (x_m - xbar) - B_h v_m (impedance; f_op alone for constant_force), with xbar before the
    update; xbar' = xbar + g (x_m - xbar), g = 1 - exp(-h / tau_h) (mean_gain).
    """
    import numpy as np
    from .linear_form import form
    imp = np.asarray(p.impedance, dtype=float)
    return form(("xbar",), ("x_m", "v_m", "f_op"), ("f_h",),
                A={("xbar", "xbar"): 1.0 - p.mean_gain}, B={("xbar", "x_m"): p.mean_gain},
                C={("f_h", "xbar"): imp * p.stiffness},
                D={("f_h", "f_op"): 1.0, ("f_h", "x_m"): -imp * p.stiffness, ("f_h", "v_m"): -imp * p.damping})
