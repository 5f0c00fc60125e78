"""The chatter onset predicted by the linear loop against where the simulation finds it (issue 12).

    python benchmarks/chatter_onset.py [--out DIR] [--workers N]

Two parameters, each raised from the paper's SBC scenario (sbc_surface1) until the contact chatters:

- the observer cutoff, observer.dob_cutoff and observer.rfob_cutoff together (rad/s);
- the current-amplifier lag, master and replica amplifier_time_constant together (s).

Linear: the lowest value where hapamp_sim.linear.analyse calls the loop unstable (bisection on a log scale to
0.1 %). Simulation: a sweep through the batch runner (hapamp_sim.batch) over values around it; the onset is the
first value whose run does not hold (diverged, or the contact chatters and the platform never starts:
hapamp_sim.linear.stability.outcome), bracketed by the last one that holds. Prints both and their ratio
(issue 12's target: within a factor of 1.5). Not a test: it simulates ~20 runs (a few minutes on 2 cores).

The unstable mode is the approach loop's (tip in the air, ~90 Hz); the contact loop stays stable. A 7 s paper
run spends only ~0.17 s in the air before it touches, so "held / not held" is not the linear onset: the run
loses contact only once the airborne mode grows fast enough for the tip to bounce off (a nonlinear threshold).
The onset a finite run can see is the sign of the mode's growth rate: airborne runs (replica.initial_gap 1 cm,
the tip never touches: hapamp_sim.linear.onset.AIRBORNE) at values around the linear onset, the growth rate of
the envelope of i_r_ref near the mode's frequency (hapamp_sim.linear.onset.envelope_growth), the simulated onset
where it crosses zero (linear interpolation between the two values either side). Printed beside the linear
rates, with the ratio of the two onsets, and the linear growth rate at the held / not-held bracket. And the
held / not-held sweep again with a longer approach (LONG_APPROACH: the tip starts 4 mm up, ~2.5 s in the air).
"""
from __future__ import annotations

import argparse
import json
import math
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
BASE = REPO / "scenarios" / "paper" / "sbc_surface1.yaml"
DURATION = 7.0  # the scenario's shortest legal run (settle window + 2 surface periods): the chatter shows first

CASES = {
    "observer cutoff (rad/s)": (("observer.dob_cutoff", "observer.rfob_cutoff"), (100.0, 3000.0),
                                (0.8, 0.9, 1.0, 1.1, 1.2, 1.35, 1.5, 1.75)),
    "amplifier lag (s)": (("master.amplifier_time_constant", "replica.amplifier_time_constant"), (1e-6, 1e-3),
                          (0.5, 0.7, 0.85, 1.0, 1.2, 1.5, 2.0, 3.0)),
}


def linear_onset(sc, keys, lo, hi) -> float:
    """Lowest value of keys (together) where analyse() says unstable: log bisection between a stable lo and
    an unstable hi, to 0.1 %."""
    import hapamp_sim.linear as lin

    def stable(v):
        p = sc.with_overrides({k: v for k in keys})
        return lin.analyse(lin.build(p), p)["stable"]

    assert stable(lo) and not stable(hi), (keys, lo, hi)
    while hi / lo > 1.001:
        mid = math.sqrt(lo * hi)
        lo, hi = (mid, hi) if stable(mid) else (lo, mid)
    return hi


GROWTH_FACTORS = (0.8, 0.9, 1.1, 1.25)
#: a longer approach (the tip ~2.5 s in the air before it touches; the SBC pulls it down slowly from 4 mm):
#: an airborne mode growing at a few /s reaches its limit cycle before the contact, and the run loses contact
LONG_APPROACH = {"replica.initial_gap": 0.004, "duration": 12.0}  # start ~2.7 s + settle + 2 periods


def growth_onset(sc, keys, v_lin):
    """Airborne runs at v_lin * GROWTH_FACTORS: [(value, linear rate, simulated rate, linear f, simulated f)]
    and the simulated onset (the measured rate's zero crossing, NaN if it does not change sign)."""
    import hapamp_sim.linear as lin
    from hapamp_sim.api import simulate_scenario
    from hapamp_sim.linear.onset import AIRBORNE, CHATTER_MIN_HZ, envelope_growth, least_stable_mode, saturation_free_window
    rows = []
    for f in GROWTH_FACTORS:
        v = v_lin * f
        p = sc.with_overrides(dict(AIRBORNE, **{k: v for k in keys}))
        mode = least_stable_mode(lin.build(p, operating_point="approach"), CHATTER_MIN_HZ)
        sig, _ = simulate_scenario(p)
        if (sig["f_contact"] > 0).any():
            raise RuntimeError(f"the airborne run at {v:.4g} touched the surface")
        w = saturation_free_window(sig.t, sig["i_r_ref"], mode["frequency_hz"])
        rate, freq = envelope_growth(sig.t, sig["i_r_ref"], mode["frequency_hz"], w)
        rows.append((v, mode["growth_rate_per_s"], rate, mode["frequency_hz"], freq))
    onset = math.nan
    for (v0, _, r0, _, _), (v1, _, r1, _, _) in zip(rows, rows[1:]):
        if r0 < 0.0 <= r1:
            onset = v0 + (v1 - v0) * (-r0) / (r1 - r0)
            break
    return rows, onset


def _outcome(row, outcome):
    """outcome(row), and "late start" (not held) where the platform started so late that the steady window is
    too short: the contact hold (the RFOB force above threshold for platform.contact_hold_time) kept failing
    for seconds after the first touch, the chatter."""
    o = outcome(row)
    if o == "failed" and "steady window" in str(row.get("error") or ""):
        return "late start"
    return o


def held_sweep(root, keys, values, set_, tag, workers):
    """A batch over values (keys together) with set_: ({value: outcome}, last held, first not held)."""
    from hapamp_sim.batch import run_batch
    from hapamp_sim.linear.stability import outcome
    sweep = {"name": "chatter_onset_" + keys[0].split(".")[0] + tag, "base": str(BASE), "set": set_,
             "cases": [{k: v for k in keys} for v in values]}
    path = root / f"{sweep['name']}.yaml"
    path.write_text(json.dumps(sweep, indent=1) + "\n")
    res = run_batch(str(path), root / sweep["name"], workers=workers, progress="none", replace=True)
    by_value = {float(r[keys[0]]): _outcome(r, outcome) for r in res.rows}
    held = [v for v in values if by_value.get(v) == "held"]
    lost = [v for v in values if by_value.get(v) in ("diverged", "contact lost", "late start")]
    first_lost = min(lost) if lost else math.nan
    last_held = max([v for v in held if not lost or v < first_lost], default=math.nan)
    return by_value, last_held, first_lost


def linear_rate(sc, keys, v):
    import hapamp_sim.linear as lin
    from hapamp_sim.linear.onset import CHATTER_MIN_HZ, least_stable_mode
    p = sc.with_overrides({k: v for k in keys})
    return least_stable_mode(lin.build(p, operating_point="approach"), CHATTER_MIN_HZ)["growth_rate_per_s"]


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--out", help="batch folders here (default: a temporary folder)")
    p.add_argument("--workers", type=int, default=None)
    args = p.parse_args(argv)
    from hapamp_sim.config.scenario import load_scenario

    sc = load_scenario(BASE)
    root = Path(args.out) if args.out else Path(tempfile.mkdtemp(prefix="chatter_onset-"))
    root.mkdir(parents=True, exist_ok=True)
    report = {}
    for name, (keys, (lo, hi), factors) in CASES.items():
        t0 = time.perf_counter()
        v_lin = linear_onset(sc, keys, lo, hi)
        t_lin = time.perf_counter() - t0
        values = [float(f"{v_lin * f:.4g}") for f in factors]
        by_value, last_held, first_lost = held_sweep(root, keys, values, {"duration": DURATION}, "", args.workers)
        v_sim = first_lost
        ratio = v_sim / v_lin if math.isfinite(v_sim) else math.nan
        report[name] = {"keys": keys, "linear_onset": v_lin, "linear_seconds": t_lin,
                        "simulated": {str(v): by_value.get(v) for v in values},
                        "simulation_last_held": last_held, "simulation_first_not_held": first_lost,
                        "ratio_sim_over_linear": ratio,
                        "within_1.5": bool(math.isfinite(ratio) and 1 / 1.5 <= ratio <= 1.5
                                           and (not math.isfinite(last_held) or last_held / v_lin <= 1.5))}
        print(f"{name}: linear onset {v_lin:.4g} ({t_lin:.2f} s); simulation holds up to {last_held:.4g}, "
              f"does not hold from {first_lost:.4g}; ratio sim/linear {ratio:.3g}", flush=True)
        print("   " + ", ".join(f"{v:.4g}: {by_value.get(v)}" for v in values), flush=True)
        rows, g_onset = growth_onset(sc, keys, v_lin)
        g_ratio = g_onset / v_lin
        rate_bracket = [linear_rate(sc, keys, v) if math.isfinite(v) else math.nan for v in (last_held, first_lost)]
        report[name].update({
            "growth": [{"value": v, "linear_rate_per_s": rl, "simulated_rate_per_s": rs, "linear_hz": fl,
                        "simulated_hz": fs} for v, rl, rs, fl, fs in rows],
            "growth_onset": g_onset, "growth_ratio_sim_over_linear": g_ratio,
            "growth_within_1.5": bool(math.isfinite(g_ratio) and 1 / 1.5 <= g_ratio <= 1.5),
            "linear_rate_at_last_held_per_s": rate_bracket[0], "linear_rate_at_first_not_held_per_s": rate_bracket[1]})
        print(f"   growth rate (airborne runs): " + ", ".join(
            f"{v:.4g}: linear {rl:+.2f} sim {rs:+.2f} /s ({fl:.1f}/{fs:.1f} Hz)" for v, rl, rs, fl, fs in rows),
            flush=True)
        print(f"   simulated onset (growth rate = 0) {g_onset:.4g}; ratio sim/linear {g_ratio:.3g}; "
              f"linear growth rate at last held {rate_bracket[0]:.2f} /s, at first not held {rate_bracket[1]:.2f} /s",
              flush=True)
        by_long, lh, fl = held_sweep(root, keys, values, LONG_APPROACH, "_long", args.workers)
        report[name].update({"long_approach": LONG_APPROACH, "long_simulated": {str(v): by_long.get(v) for v in values},
                             "long_last_held": lh, "long_first_not_held": fl,
                             "long_ratio_sim_over_linear": [lh / v_lin, fl / v_lin]})
        print(f"   long approach {LONG_APPROACH}: holds up to {lh:.4g}, does not hold from {fl:.4g}; "
              f"ratios {lh / v_lin:.3g} - {fl / v_lin:.3g}", flush=True)
        print("   " + ", ".join(f"{v:.4g}: {by_long.get(v)}" for v in values), flush=True)
    (root / "chatter_onset.json").write_text(json.dumps(report, indent=2) + "\n")
    print(f"wrote {root / 'chatter_onset.json'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
