"""Random channel effects named after Linux netem: `jitter` (variable delay) and `loss` (Bernoulli or
Gilbert-Elliott), each with the receiver's policy for a period that brings no new sample.

Both draw their randomness once, when the scenario is lowered, from numpy's
default_rng(SeedSequence([seed, CHANNEL_STREAM, direction, index])) (direction 0 master -> replica, 1 replica
-> master; index the item's place in its chain): the scenario's seed reproduces them, and each effect's
stream is independent of the sensor noise (default_rng(seed)), the operator's noise (stream 3) and the
surfaces' profiles (streams 1, 2). The draws cover the scenario's duration (n = round(duration / T) periods;
a loop run longer than that reuses them from the start, period k reading draw k mod n).

jitter (netem `delay TIME JITTER distribution`): the packet sent at period j has the delay
    D_j = d + J_j periods,  J_j = clip(round(X_j / T), -b, b)   (uniform, normal; Pareto: J_j in [0, b])
with d = delay / T (a whole number, as `delay`), b = floor(bound / T) (bound 0: the delay itself, so that D_j
>= 0 always; a bound beyond the delay is refused) and X_j:
    uniform  X ~ U(-jitter, jitter)            normal  X ~ N(0, jitter^2)
    pareto   X = jitter (U^(-1/3) - 1),  U ~ U(0, 1]   (a one-sided, late-only tail of shape 3: P(X > x) =
             (1 + x / jitter)^-3, mean jitter / 2; the shape is this testbed's choice, netem's table differs)
It arrives at period j + D_j. The receiver at period k (reorder):
    drop     (sequence numbers) the newest packet arrived by k, j* = max{j <= k : j + D_j <= k}; a packet
             older than one already delivered is discarded
    deliver  (no sequence check) the last packet to arrive, the highest j with j + D_j = k, even if older than
             one already delivered
and a period that brings no new packet (fill) holds the last delivered payload (`hold`) or delivers zeros
(`zero`). Before any packet arrived: zeros (the rest payload, as `delay`). jitter 0 is `delay` bit for bit.
Delivered age k - j: within [d - b, d + b] whenever a new packet arrives. State: a ring buffer of
hi + 1 payloads (hi <= d + b the greatest delay drawn; packets j in [k - hi, k]), the held payload and the
last delivered sequence number.

loss (netem `loss random P` / `loss gemodel p r 1-h 1-k`): a lost sample is replaced by the last delivered
payload (`hold`) or by zeros (`zero`).
    bernoulli         each period lost with probability p, independently: loss rate p, binomial variance.
    gilbert_elliott   a two-state Markov chain per period, good -> bad with p, bad -> good with r; a sample
                      is lost with probability loss_bad (netem's 1-h) in the bad state, loss_good (1-k) in the
                      good one. Stationary P(bad) = p / (p + r): mean loss
                          p / (p + r) loss_bad + r / (p + r) loss_good;
                      the simple Gilbert model (loss_bad 1, loss_good 0) loses exactly in the bad state, its
                      loss runs geometric of mean 1 / r. The chain starts in its stationary distribution.
State: the held payload (n floats).

Neither has a linear form (the linear model refuses them by name). Both leave every signal bit-identical
when absent: an empty chain is the ideal channel.
"""
from __future__ import annotations

import math
from typing import TYPE_CHECKING, NamedTuple

from .channel_keys import DELAY_KEY, ItemError, effect_of, whole_periods
from .declare import Effect, Param, effect

if TYPE_CHECKING:  # numpy is imported where draws are made: the block modules are light at import
    import numpy as np

#: the channel effects' random streams: SeedSequence([seed, CHANNEL_STREAM, direction, index])
CHANNEL_STREAM = 4
REORDER = ("drop", "deliver")
FILL = ("hold", "zero")
DISTRIBUTIONS = ("uniform", "normal", "pareto")
LOSS_MODELS = ("bernoulli", "gilbert_elliott")
#: the Pareto tail's shape (a finite mean and variance)
PARETO_SHAPE = 3.0


class Jitter(NamedTuple):
    """lo, hi: the least and greatest delay drawn (periods, within [d - b, d + b]); delays: each packet's
    delay (periods, int64, one per period of the scenario); drop: 1 reorder `drop`, 0 `deliver`; zero: 1 fill
    `zero`, 0 `hold`."""

    lo: int
    hi: int
    delays: np.ndarray
    drop: int
    zero: int


class Loss(NamedTuple):
    """lost: 1 where the sample of that period is lost (uint8, one per period of the scenario); zero: 1 fill
    `zero`, 0 `hold`."""

    lost: np.ndarray
    zero: int


def rng_of(item, d):
    """The effect's own stream (module docstring): the item's `stream` (direction, index), the scenario's seed."""
    import numpy as np
    di, i = item.get("stream", (0, 0))
    return np.random.default_rng(np.random.SeedSequence([int(d.get("seed") or 0), CHANNEL_STREAM, int(di),
                                                         int(i)]))


def n_periods(d) -> int:
    """Control periods of the scenario's duration (at least 1)."""
    return max(1, int(round(d["duration"] / d["control_period"])))


def jitter_draws(dist: str, jitter: float, b: int, period: float, n: int, rng):
    """J_j (whole periods, int64) of n packets (module docstring)."""
    import numpy as np
    if jitter == 0.0 or b == 0:
        return np.zeros(n, dtype=np.int64)
    if dist == "uniform":
        x = rng.uniform(-jitter, jitter, n)
    elif dist == "normal":
        x = rng.normal(0.0, jitter, n)
    else:
        u = 1.0 - rng.random(n)  # (0, 1]
        x = jitter * (u ** (-1.0 / PARETO_SHAPE) - 1.0)
    j = np.clip(np.rint(x / period), -b, b).astype(np.int64)
    return j


def make_jitter(item, d) -> Jitter:
    period = d["control_period"]
    try:
        base = whole_periods(item["delay"], period)
    except ValueError as e:
        raise ItemError("delay", str(e)) from None
    bound = item["bound"]
    if bound > item["delay"] * (1 + 1e-9):
        raise ItemError("bound", f"{bound:.9g} s is beyond the delay {item['delay']:.9g} s (a packet would "
                        "arrive before it was sent)")
    b = base if bound == 0.0 else min(base, int(math.floor(bound / period * (1 + 1e-9))))
    dist = item["distribution"]
    j = jitter_draws(dist, float(item["jitter"]), b, period, n_periods(d), rng_of(item, d))
    # the receiver scans only the delays drawn (the ring holds hi + 1 payloads)
    lo, hi = base + int(j.min()), base + int(j.max())
    return Jitter(lo=lo, hi=hi, delays=base + j, drop=int(item["reorder"] == "drop"),
                  zero=int(item["fill"] == "zero"))


def jitter_transmit(e, s, k, buf):
    """Deliver the receiver's choice at period k (module docstring). s: ring of hi + 1 payloads, the held
    payload, the last delivered sequence number (-1 before any)."""
    m = buf.shape[0]
    ring = e.hi + 1
    held = ring * m
    last = held + m
    w = (k % ring) * m
    for i in range(m):
        s[w + i] = buf[i]
    n = e.delays.shape[0]
    best = -1
    if e.drop == 1:  # the newest packet arrived by k; every j <= k - hi has arrived
        for j in range(k - e.lo, k - e.hi - 1, -1):
            if j >= 0 and j + e.delays[j % n] <= k:
                best = j
                break
        fresh = best + 1 > s[last]
    else:  # the newest of those arriving at k
        for j in range(k - e.lo, k - e.hi - 1, -1):
            if j >= 0 and j + e.delays[j % n] == k:
                best = j
                break
        fresh = best >= 0
    if fresh:
        r = (best % ring) * m
        for i in range(m):
            s[held + i] = s[r + i]
        s[last] = best + 1
        for i in range(m):
            buf[i] = s[held + i]
    elif e.zero == 1:
        for i in range(m):
            buf[i] = 0.0
    else:
        for i in range(m):
            buf[i] = s[held + i]


def gilbert_elliott(p: float, r: float, loss_bad: float, loss_good: float, n: int, rng):
    """Lost flags (uint8) of n periods of the Gilbert-Elliott chain (module docstring), started stationary."""
    import numpy as np
    u = rng.random((3, n))
    bad = np.empty(n, dtype=bool)
    state = u[0, 0] < p / (p + r)
    flip = u[1]
    for k in range(n):  # the chain, vectorised per run would be faster; n is at most a few million
        if k > 0:
            state = (flip[k] >= r) if state else (flip[k] < p)
        bad[k] = state
    return (u[2] < np.where(bad, loss_bad, loss_good)).astype(np.uint8)


def make_loss(item, d) -> Loss:
    import numpy as np
    n = n_periods(d)
    rng = rng_of(item, d)
    p = float(item["p"])
    if item["model"] == "bernoulli":
        lost = (rng.random(n) < p).astype(np.uint8)
    else:
        r = float(item["r"])
        if p + r == 0.0:
            raise ItemError("r", "gilbert_elliott: p + r must be > 0 (the chain would never leave its state)")
        lost = gilbert_elliott(p, r, float(item["loss_bad"]), float(item["loss_good"]), n, rng)
    return Loss(lost=lost, zero=int(item["fill"] == "zero"))


def loss_transmit(e, s, k, buf):
    """A lost sample: the held payload s (hold) or zeros (zero); a kept one is delivered and held."""
    m = buf.shape[0]
    if e.lost[k % e.lost.shape[0]] == 1:
        for i in range(m):
            buf[i] = 0.0 if e.zero == 1 else s[i]
    else:
        for i in range(m):
            s[i] = buf[i]


def mean_loss(p: float, r: float, loss_bad: float, loss_good: float) -> float:
    """The Gilbert-Elliott chain's stationary loss rate p/(p+r) loss_bad + r/(p+r) loss_good."""
    return (p * loss_bad + r * loss_good) / (p + r)


FILL_KEY = Param("fill", "choice", "hold", "", "jitter, loss: a period without a new sample holds the last "
                 "delivered payload (hold) or delivers zeros (zero)", choices=FILL)
JITTER_KEYS = (
    DELAY_KEY,
    Param("jitter", "float", 0.0, "s", "jitter: the spread (uniform: half-width, normal: standard deviation, "
          "pareto: scale)", ge=0.0, le=60.0),
    Param("distribution", "choice", "uniform", "", "jitter: the delay variation's distribution",
          choices=DISTRIBUTIONS),
    Param("bound", "float", 0.0, "s", "jitter: the largest deviation from `delay` (0: the delay itself; at "
          "most the delay)", ge=0.0, le=60.0),
    Param("reorder", "choice", "drop", "", "jitter: a packet older than one delivered is dropped by sequence "
          "number (drop) or delivered (deliver)", choices=REORDER),
    FILL_KEY,
)
LOSS_KEYS = (
    Param("model", "choice", "bernoulli", "", "loss: bernoulli (netem loss random) or gilbert_elliott (netem "
          "loss gemodel)", choices=LOSS_MODELS),
    Param("p", "float", 0.0, "1", "loss: bernoulli: the loss probability per period; gilbert_elliott: good -> "
          "bad per period (netem's p)", ge=0.0, le=1.0),
    Param("r", "float", 1.0, "1", "loss: gilbert_elliott: bad -> good per period (netem's r)", ge=0.0, le=1.0),
    Param("loss_bad", "float", 1.0, "1", "loss: gilbert_elliott: loss probability in the bad state (netem's "
          "1-h)", ge=0.0, le=1.0),
    Param("loss_good", "float", 0.0, "1", "loss: gilbert_elliott: loss probability in the good state (netem's "
          "1-k)", ge=0.0, le=1.0),
    FILL_KEY,
)

JITTER = effect(Effect(
    name="jitter", doc="variable delay (netem `delay TIME JITTER`): `delay` plus a bounded random variation, "
                       "with the receiver's reorder and fill policies",
    type=Jitter, transmit=jitter_transmit, make=make_jitter,
    state_size=lambda e, n: (e.hi + 1) * n + n + 1, keys=JITTER_KEYS))

LOSS = effect(Effect(
    name="loss", doc="packet loss (netem `loss random` / `loss gemodel`), a lost sample held or zero-filled",
    type=Loss, transmit=loss_transmit, make=make_loss, state_size=lambda e, n: n, keys=LOSS_KEYS))


# --- what each period delivered (Python, after or beside a run) -----------------------------------------------

def delivered(chain, n: int):
    """The sequence number (the sending period) of the sample each of periods 0..n-1 receives through a
    chain of built-in effects (delay, jitter, loss), -1 where it receives zeros (nothing arrived yet, or
    zero-fill). Vectorised from the effects' draws, an independent route to their transmit steps (which give
    the same when the payload is the sequence number: tests/test_netem.py). ValueError for another effect."""
    import numpy as np
    k = np.arange(n)
    seq = k.copy()

    def carried(idx):  # the input's sample at the periods idx (-1: none)
        return np.where(idx >= 0, seq[np.maximum(idx, 0)], -1)

    def last_true(cond):  # the latest period <= k where cond held (-1: none)
        return np.maximum.accumulate(np.where(cond, k, -1))

    for e in chain:
        if effect_of(e).name == "delay":
            seq = carried(k - e.periods)
        elif isinstance(e, Jitter):
            arrive = k + e.delays[k % e.delays.shape[0]]
            at = np.full(n, -1)
            ok = arrive < n
            np.maximum.at(at, arrive[ok], k[ok])  # the newest packet arriving at each period
            if e.drop:
                newest = np.maximum.accumulate(at)  # the newest arrived by each period
                fresh = newest > np.concatenate(([-1], newest[:-1]))
                seq = carried(np.where(fresh | (e.zero == 0), newest, -1))
            else:
                fresh = at >= 0
                held = np.maximum.accumulate(np.where(fresh, k, -1))  # the last period with an arrival
                src = np.where(held >= 0, at[np.maximum(held, 0)], -1)
                seq = carried(np.where(fresh, at, -1 if e.zero else src))
        elif isinstance(e, Loss):
            kept = e.lost[k % e.lost.shape[0]] == 0
            seq = carried(np.where(kept, k, -1 if e.zero else last_true(kept)))
        else:
            raise ValueError(f"the channel effect {effect_of(e).name!r} is not one delivered() follows")
    return seq


def delivery(seq, period: float) -> dict:
    """Per period and in summary, what a chain delivered (seq: `delivered`'s sequence numbers):
    age_s: the delivered sample's age k - seq (s; NaN where zeros are delivered);
    lost: 1 where the period brought no new sample (zeros, or the previous period's sample again: a loss, a
    late or a dropped packet);
    and, from the first period that delivered a sample on: mean_delay_s, max_delay_s (of the delivered
    samples' ages), loss_rate (the mean of lost), longest_burst (the longest run of lost, periods)."""
    import numpy as np
    n = seq.shape[0]
    k = np.arange(n)
    age = np.where(seq >= 0, (k - seq) * period, np.nan)
    lost = ((seq < 0) | (seq == np.concatenate(([-2], seq[:-1])))).astype(np.uint8)
    got = np.flatnonzero(seq >= 0)
    out = {"age_s": age, "lost": lost, "mean_delay_s": math.nan, "max_delay_s": math.nan,
           "loss_rate": math.nan, "longest_burst": 0}
    if got.size:
        tail = lost[got[0]:]
        x = np.concatenate(([0], tail.astype(np.int8), [0]))
        edges = np.flatnonzero(np.diff(x))
        out.update(mean_delay_s=float(np.nanmean(age)), max_delay_s=float(np.nanmax(age)),
                   loss_rate=float(tail.mean()),
                   longest_burst=int((edges[1::2] - edges[0::2]).max()) if edges.size else 0)
    return out
