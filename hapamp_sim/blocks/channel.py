"""The master <-> replica channel: an ordered chain of declared effects per direction (blocks/declare.py).

Each control period each side's law encodes its payload into a float64 array (the law declares its names;
the built-ins send x, v, f); the direction's chain transmits it through each effect in order, in place: the
array then holds the payload delivered to the other side, which its law decodes. The scenario gives the
chains as `channel.master_to_replica` and `channel.replica_to_master`, lists of items `{kind: ..., <the
effect's keys>}`; an empty chain (the default) is the ideal channel: this period's payload, unchanged.

Effects here:
- `delay`: a constant delay of `delay` seconds, a whole number d of control periods (a value within 1e-9
  relative of one counts as it; any other is refused naming the two nearest). A ring buffer of d + 1
  payloads: at period k the sent payload goes into slot k mod (d + 1) and the one sent d periods earlier,
  slot (k + 1) mod (d + 1), is delivered (zeros before anything arrived: the rest payload, as every joint
  starts at qpos = 0 and at rest). delay 0 is the ideal channel. State (d + 1) n floats for n payload entries.
  Linear form: a pure delay z^-d of each entry, d shift states per entry.
- `jitter` and `loss` (blocks/netem.py): a random, bounded variable delay with the receiver's reorder and fill
  policies, and Bernoulli or Gilbert-Elliott loss; seeded from the scenario's seed, no linear form.

Params: `ChannelParams(mr, rm)`, each direction's tuple of effect parameter tuples; state: a tuple of one
array per effect. Logs no signals.
"""
from __future__ import annotations

from typing import NamedTuple

from .channel_keys import DELAY_KEY, PERIOD_RTOL, ItemError, effect_of, whole_periods  # noqa: F401  (re-exported)
from .declare import EFFECTS, Effect, effect

SIGNALS = ()
#: scenario keys of the two directions' chains, as (direction, key)
DIRECTIONS = (("mr", "channel.master_to_replica"), ("rm", "channel.replica_to_master"))


class ChannelParams(NamedTuple):
    """mr, rm: the master -> replica and replica -> master chains (tuples of effect parameter tuples)."""

    mr: tuple
    rm: tuple


class Delay(NamedTuple):
    """periods: the delay in whole control periods (>= 0)."""

    periods: int


def delay_transmit(e, s, k, buf):
    """Deliver the payload sent e.periods periods ago (ring buffer s of periods + 1 payloads)."""
    if e.periods == 0:  # the ideal channel: this period's payload, unchanged
        return
    m = buf.shape[0]
    n = e.periods + 1
    w = (k % n) * m
    for i in range(m):
        s[w + i] = buf[i]
    r = ((k + 1) % n) * m
    for i in range(m):
        buf[i] = s[r + i]


def delay_linear(e, payload):
    """y_k = u_{k-d} for each payload entry: states `{entry}_{j}` = u_{k-j}, j = 1..d (zero at the start, as the
    ring buffer); inputs the payload names, outputs "out_" + each; d = 0 the identity (no state)."""
    from .linear_form import form
    d = int(e.periods)
    st = tuple(f"{u}_{j}" for u in payload for j in range(1, d + 1))
    outs = tuple("out_" + u for u in payload)
    if d == 0:
        return identity(payload)
    A, B, C = {}, {}, {}
    for u in payload:
        B[(f"{u}_1", u)] = 1.0
        for j in range(2, d + 1):
            A[(f"{u}_{j}", f"{u}_{j - 1}")] = 1.0
        C[("out_" + u, f"{u}_{d}")] = 1.0
    return form(st, payload, outs, A=A, B=B, C=C)


DELAY = effect(Effect(
    name="delay", doc="constant delay (netem `delay`): the payload sent `delay` s earlier, a whole number of "
                      "control periods",
    type=Delay, transmit=delay_transmit, linear=delay_linear,
    make=lambda item, d: Delay(periods=whole_periods(item["delay"], d["control_period"])),
    state_size=lambda e, n: (e.periods + 1) * n if e.periods else 0,
    keys=(DELAY_KEY,)))


def identity(payload):
    """The ideal channel's linear form: out_u = u for each payload entry (no state)."""
    from .linear_form import form
    return form((), payload, tuple("out_" + u for u in payload), D={("out_" + u, u): 1.0 for u in payload})


def with_stream(item, direction: int, index: int) -> dict:
    """The item as its effect's make gets it: its fields and `stream` = (direction: 0 master -> replica, 1
    replica -> master; index: its place in the chain), which names the effect's random stream (netem.py)."""
    return {**dict(item), "stream": (direction, index)}


def make_chain(items, d, direction: int = 0) -> tuple:
    """One direction's chain of effect parameter tuples from its resolved items (mappings with `kind`)."""
    return tuple(EFFECTS[it["kind"]].make(with_stream(it, direction, i), d) for i, it in enumerate(items))


def make_params(d) -> ChannelParams:
    """ChannelParams of a resolved nested scenario (its `channel` section; ideal when it has none)."""
    c = d.get("channel") or {}
    return ChannelParams(mr=make_chain(c.get("master_to_replica", ()), d, 0),
                         rm=make_chain(c.get("replica_to_master", ()), d, 1))


def check(f, err) -> None:
    """Each chain item of flat scenario values f makes its effect's parameters (a delay of no whole number of
    periods is refused here, before anything simulates): raise err(dotted key, message). Returns (bytes the
    chains hold in a run, the dotted key of the largest item): config's memory budget checks them."""
    d = None
    total, largest = 0, (0, None)
    for di, (_, key) in enumerate(DIRECTIONS):
        for i, item in enumerate(f.get(key) or ()):
            decl = EFFECTS[item["kind"]]
            if d is None:
                from ..dotted import nest
                d = nest(f)
            try:
                e = decl.make(with_stream(item, di, i), d)
            except ValueError as e:
                field = getattr(e, "field", None) or (decl.keys[0].name if len(decl.keys) == 1 else None)
                where = f"{key}[{i}]" + (f".{field}" if field else "")
                raise err(where, f"{decl.name}: {e}") from None
            nb = footprint(e, _payload_size(f, di))
            total += nb
            if nb > largest[0]:
                largest = (nb, f"{key}[{i}]" + (".delay" if "delay" in item else ""))
    return total, largest[1]


def _payload_size(f, direction: int) -> int:
    """Floats of the payload a direction carries: the sending side's law's payload (3 when unknown)."""
    from .declare import LAWS
    law = LAWS.get(f.get("controller.kind"))
    if law is None:
        return 3
    return len((law.master if direction == 0 else law.replica).payload)


def footprint(e, n_payload: int) -> int:
    """Bytes an effect holds in a run: its state (float64) and the arrays among its parameters (draws)."""
    size = 8 * effect_of(e).state_size(e, n_payload)
    return size + sum(int(getattr(v, "nbytes", 0)) for v in e if hasattr(v, "nbytes") and hasattr(v, "shape"))


def initial_state(chain, n_payload: int) -> tuple:
    """One array per effect of a chain, zero, sized for a payload of n_payload floats."""
    import numpy as np
    return tuple(np.zeros(effect_of(e).state_size(e, n_payload)) for e in chain)


def structure_of(chain) -> tuple:
    """A hashable stand-in of a chain for the linear model's structure key: each effect with a linear form as
    it is, one without (its parameters may hold arrays of draws; the model refuses it anyway) by its name."""
    return tuple(e if effect_of(e).linear is not None else effect_of(e).name for e in chain)


def linear_forms(chain, payload):
    """(name, LinearForm) of each effect of a chain in order, or ValueError naming one without a linear form;
    an empty chain: the ideal channel's identity."""
    if not chain:
        return [("ideal", identity(payload))]
    out = []
    for e in chain:
        decl = effect_of(e)
        if decl.linear is None:
            raise ValueError(f"the channel effect {decl.name!r} declares no linear form")
        out.append((decl.name, decl.linear(e, payload)))
    return out


from . import netem as _netem  # noqa: E402,F401  (registers jitter and loss, after delay)
