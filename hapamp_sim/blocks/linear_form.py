"""Linear forms of the blocks: discrete state space with named states, inputs and outputs, and their composition.

A block's linear form is the exact (or linearised) discrete-time map of one of its steps:
    x_{k+1} = A x_k + B u_k,    y_k = C x_k + D u_k
with `states`, `inputs`, `outputs` naming the entries (SI units of the block's signals). Parameters may be
numpy arrays of a common shape S (a batch of points): then A has shape S + (n, n), B S + (n, m) and so on.

`compose(steps, inputs, outputs)` evaluates a list of steps in the order the kernel calls the step functions
(the same order, never a second hand-typed model of the whole): each step reads named signals produced by the
steps before it (or the composite's inputs) and names its outputs. A step's phase is
 - "step": outputs and state update at once;
 - "out": only its outputs (they may use only its state and the signals available so far);
 - "update": its state update (and any outputs it names: those that need the late inputs).
"out" ... "update" pairs give a state read at the start of the step and written at its end (the previous
current reference of an axis, the joints of the physics step). `lift(form, n)` is n steps with inputs held.

Light at import (numpy inside the functions), like every block module.
"""
from __future__ import annotations

from typing import NamedTuple


class LinearForm(NamedTuple):
    """x' = A x + B u, y = C x + D u (numpy arrays, leading batch dims allowed); names of x, u, y."""

    A: object
    B: object
    C: object
    D: object
    states: tuple
    inputs: tuple
    outputs: tuple

    @property
    def shape(self):
        """The batch shape (() for one point)."""
        return self.A.shape[:-2]


class Step(NamedTuple):
    """One step of a composition: form, prefix of its state names, wiring {form input: signal} and
    {form output: signal}, phase ("step", "out" or "update")."""

    form: LinearForm
    prefix: str
    ins: dict
    outs: dict
    phase: str = "step"


def form(states, inputs, outputs, A=None, B=None, C=None, D=None) -> LinearForm:
    """A LinearForm from sparse entries: A, B, C, D are dicts {(row name, column name): value}, values
    scalars or numpy arrays of a common (broadcast) shape; missing entries are 0."""
    import numpy as np
    states, inputs, outputs = tuple(states), tuple(inputs), tuple(outputs)
    parts = ((A or {}, states, states), (B or {}, states, inputs), (C or {}, outputs, states),
             (D or {}, outputs, inputs))
    shape = np.broadcast_shapes(*(np.shape(v) for p, _, _ in parts for v in p.values()))
    mats = []
    for entries, rows, cols in parts:
        m = np.zeros(shape + (len(rows), len(cols)))
        ri = {n: i for i, n in enumerate(rows)}
        ci = {n: i for i, n in enumerate(cols)}
        for (r, c), v in entries.items():
            m[..., ri[r], ci[c]] += v
        mats.append(m)
    return LinearForm(*mats, states, inputs, outputs)


def static(inputs, outputs, D) -> LinearForm:
    """A stateless form y = D u (a gain)."""
    return form((), inputs, outputs, D=D)


def compose(steps, inputs, outputs, state_prefix: str = "") -> LinearForm:
    """The composite LinearForm of `steps` (Step tuples) evaluated in order; inputs: names of the external
    signals; outputs: names of signals to expose. State names are prefix + the form's state names."""
    import numpy as np
    shape = np.broadcast_shapes(*(s.form.shape for s in steps))
    # every block's states once (an "out"/"update" pair shares one set: keyed by prefix)
    offsets, names = {}, []
    for s in steps:
        if s.prefix not in offsets:
            offsets[s.prefix] = len(names)
            names.extend(state_prefix + s.prefix + n for n in s.form.states)
    n, p = len(names), len(inputs)
    env = {}  # signal -> (row over states S+(n,), row over inputs S+(p,))
    for i, name in enumerate(inputs):
        rw = np.zeros(shape + (p,))
        rw[..., i] = 1.0
        env[name] = (np.zeros(shape + (n,)), rw)
    A = np.zeros(shape + (n, n))
    B = np.zeros(shape + (n, p))
    done = set()
    for s in steps:
        f, o = s.form, offsets[s.prefix]
        nb = len(f.states)
        E = np.zeros((nb, n))
        E[np.arange(nb), o + np.arange(nb)] = 1.0
        Fa = np.broadcast_to(f.A, shape + f.A.shape[-2:])
        Fb = np.broadcast_to(f.B, shape + f.B.shape[-2:])
        Fc = np.broadcast_to(f.C, shape + f.C.shape[-2:])
        Fd = np.broadcast_to(f.D, shape + f.D.shape[-2:])
        avail = [u in s.ins and s.ins[u] in env for u in f.inputs]
        Ux = np.zeros(shape + (len(f.inputs), n))
        Uw = np.zeros(shape + (len(f.inputs), p))
        for j, u in enumerate(f.inputs):
            if avail[j]:
                Ux[..., j, :], Uw[..., j, :] = env[s.ins[u]]
        if s.phase in ("step", "out") or s.outs:  # an "update" may name outputs that need its late inputs
            want = [i for i, y in enumerate(f.outputs) if y in s.outs]
            missing = [u for j, u in enumerate(f.inputs) if not avail[j] and np.any(Fd[..., want, j] != 0.0)]
            if missing:
                raise ValueError(f"{s.prefix}: outputs need signals not yet available: {missing}")
            Yx = Fc @ E + Fd @ Ux
            Yw = Fd @ Uw
            for j, y in enumerate(f.outputs):
                if y in s.outs:
                    env[s.outs[y]] = (Yx[..., j, :], Yw[..., j, :])
        if s.phase in ("step", "update"):
            missing = [u for j, u in enumerate(f.inputs) if not avail[j] and np.any(Fb[..., :, j] != 0.0)]
            if missing:
                raise ValueError(f"{s.prefix}: state update needs signals not available: {missing}")
            if s.prefix in done:
                raise ValueError(f"{s.prefix}: state updated twice")
            done.add(s.prefix)
            A[..., o:o + nb, :] = Fa @ E + Fb @ Ux
            B[..., o:o + nb, :] = Fb @ Uw
    never = [pfx for pfx in offsets if pfx not in done]
    if never:
        raise ValueError(f"states never updated: {never}")
    C = np.stack([env[y][0] for y in outputs], axis=-2) if outputs else np.zeros(shape + (0, n))
    D = np.stack([env[y][1] for y in outputs], axis=-2) if outputs else np.zeros(shape + (0, p))
    return LinearForm(A, B, C, D, tuple(names), tuple(inputs), tuple(outputs))


def lift(f: LinearForm, n: int) -> LinearForm:
    """n steps of f with the inputs held: A^n, sum_i A^i B; outputs (C, D) of the first step."""
    import numpy as np
    A, B = f.A, f.B
    An, Bn = A, B
    for _ in range(n - 1):  # x_{j+1} = A x_j + B u: after n steps A^n x + (A^{n-1} + ... + I) B u
        Bn = A @ Bn + B
        An = A @ An
    return f._replace(A=An, B=Bn)
