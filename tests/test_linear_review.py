"""The linear loop's number definitions (hapamp_sim.linear.analysis, spec 9) on toy loops with closed-form
answers: the bandwidth search, the force phase's range, the neutral-mode rule; and the per-loop map columns,
the summary's reason for null bandwidths.

Toy loops are LinearLoop objects (the same class `build` returns) at dt = 1 ms (Nyquist 500 Hz), inputs
surface_height (u) and surface_rate (unused), outputs x_m, x_r = u, f_m_hat, f_r_hat = u.
"""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from hapamp_sim.config.scenario import load_scenario
from hapamp_sim.linear import analysis as an
from hapamp_sim.linear import outputs, stability
from hapamp_sim.linear.stability import checks
from hapamp_sim.linear.loop import LinearLoop

SBC1 = Path(__file__).resolve().parents[1] / "scenarios" / "paper" / "sbc_surface1.yaml"
DT = 1e-3
NYQ = 0.5 / DT
SX, BETA = 3.0, 3.0
OUTS = ("x_m", "x_r", "f_m_hat", "f_r_hat")


def toy(A, b, cx, dx, cf, df, neutral=()):
    """x' = A x + b u; x_m = cx x + dx u, f_m_hat = cf x + df u; x_r = f_r_hat = u."""
    A = np.atleast_2d(np.asarray(A, float))
    n = A.shape[0]
    B = np.zeros((n, 3))
    B[:, 0] = b
    C = np.zeros((4, n))
    D = np.zeros((4, 3))
    C[0], D[0, 0] = cx, dx
    D[1, 0] = 1.0
    C[2], D[2, 0] = cf, df
    D[3, 0] = 1.0
    names = tuple(f"s{i}" for i in range(n))
    return LinearLoop(A=A, B=B, C=C, D=D, dt=DT, state_names=names,
                      input_names=("surface_height", "surface_rate", "operator_force"), output_names=OUTS,
                      neutral=[{"state": s, "origin": "test"} for s in neutral])


def lag_and_delay(tau, d):
    """x_m = s_x * lag(u) (y' = a y + (1 - a) u, a = exp(-dt / tau)); f_m = -beta * u delayed d samples."""
    a = math.exp(-DT / tau)
    n = 1 + d
    A = np.zeros((n, n))
    A[0, 0] = a
    for k in range(2, n):
        A[k, k - 1] = 1.0  # shift register s1 -> s2 -> ... -> s_d
    b = np.zeros(n)
    b[0], b[1] = 1.0 - a, 1.0
    cx = np.zeros(n)
    cx[0] = SX
    cf = np.zeros(n)
    cf[n - 1] = -BETA
    return toy(A, b, cx, 0.0, cf, 0.0), a


def test_bandwidths_in_closed_form():
    """Position: |s_x (1 - a) / (z - a)| = s_x / 10^(3/20) where 1 - 2 a cos w + a^2 = (1 - a)^2 10^(6/20), so
    w = arccos((1 + a^2 - (1 - a)^2 10^0.3) / (2 a)), f = w / (2 pi dt). Force: -beta z^-d has magnitude beta
    and phase 180 - w d (deg), leaving 180 +- 20 deg at w d = 20 deg: f = (20 / 360) / (d dt). The bisection
    stops at 2^-50 of a grid step: 1e-9 relative is far above it and far below any use."""
    tau, d = 1.0 / (2 * math.pi * 20.0), 5
    loop, a = lag_and_delay(tau, d)
    w = math.acos((1 + a * a - (1 - a) ** 2 * 10 ** 0.3) / (2 * a))
    bw, fbw = an.bandwidths(loop, SX, BETA)
    assert bw == pytest.approx(w / (2 * math.pi * DT), rel=1e-9)
    assert fbw == pytest.approx((20.0 / 360.0) / (d * DT), rel=1e-9)


def test_bandwidth_zero_when_outside_at_the_start_and_nyquist_when_never():
    """x_m = 2 s_x u (6 dB over) and f_m = +beta u (phase 0): both outside at 0.1 Hz -> 0. x_m = s_x u and
    f_m = -beta u are exact at every frequency -> the Nyquist frequency 1 / (2 dt) itself (documented)."""
    one = [[0.0]]
    assert an.bandwidths(toy(one, 0.0, 0.0, 2 * SX, 0.0, BETA), SX, BETA) == (0.0, 0.0)
    assert an.bandwidths(toy(one, 0.0, 0.0, SX, 0.0, -BETA), SX, BETA) == (NYQ, NYQ)


def test_a_resonance_between_grid_points_is_found():
    """x_m = s_x (u + eps G u), G a resonator with poles r e^{+-j theta}, r = 1 - 1e-4: its peak |G| is about
    1 / (2 (1 - r)) = 5000, its half-power half-width (1 - r) / (2 pi dt) = 0.016 Hz, far narrower than the
    400-point grid's 2 % step (2 Hz at f0 = 100 Hz). eps = 3 / 5000 puts |1 + eps G| >= 2 > 10^(3/20) at
    the peak whatever its phase, and within 1.05 of 1 at the grid points (|eps G| ~ 3 * 0.016 / 1 Hz).
    Reference: a scan at 1e-5 Hz steps over f0 +- 0.5 Hz (the first frequency outside); the refined answer
    is within one scan step of it, and the grid alone sees nothing (every grid point inside)."""
    f0, r = 100.0 + math.pi / 7, 1.0 - 1e-4  # f0 off any round grid value
    th = 2 * math.pi * f0 * DT
    A = r * np.array([[math.cos(th), -math.sin(th)], [math.sin(th), math.cos(th)]])
    eps = 3.0 / 5000.0
    loop = toy(A, [1.0, 0.0], [SX * eps, 0.0], SX, [0.0, 0.0], -BETA)

    def outside(ff):
        H = loop.surface_response(ff, ("x_m", "x_r"))
        ratio = np.abs(H[..., 0] / H[..., 1])
        return (ratio > SX * an.DB3) | (ratio < SX / an.DB3)

    grid = np.geomspace(an.F_LOW, NYQ, an.N_GRID)
    assert not outside(grid).any()  # the grid alone would answer "never" (Nyquist)
    scan = np.arange(f0 - 0.5, f0 + 0.5, 1e-5)
    want = scan[np.flatnonzero(outside(scan))[0]]
    bw, fbw = an.bandwidths(loop, SX, BETA)
    assert abs(bw - want) <= 1e-5
    assert fbw == NYQ


def test_force_phase_is_below_360():
    """arg of a value just below the positive real axis is -1e-15 deg; % 360 gives exactly 360.0 (round-off),
    which phase_deg maps to 0 ([0, 360) as the spec says)."""
    h = np.exp(-1j * np.radians(1e-15))
    assert np.degrees(np.angle(h)) % 360.0 == 360.0  # the bug this guards against
    assert an.phase_deg(h) == 0.0
    t = -np.geomspace(1e-17, 1e-3, 50)  # small negative angles (deg): all in [0, 360)
    ph = an.phase_deg(np.exp(1j * np.radians(t)))
    assert np.all((ph >= 0.0) & (ph < 360.0))


def test_an_unstable_mode_led_by_xbar_is_not_hidden():
    """A 2-state loop, both modes led by themselves (A diagonal): s0 the xbar-like state of loop.neutral.
    z0 = exp(-dt / tau_h) (tau_h = 10 s): neutral, the loop stable (z1 = 0.5). z0 = 1.01 (an unstable slow mode
    in the xbar state): not neutral, the loop unstable, in both the point route and the vectorised one; a
    complex pair led by xbar (0.9 e^{+-j 0.1}) is not neutral either (its damping counts)."""
    def loop_with(A):
        return toy(A, [0.0] * len(A), [0.0] * len(A), SX, [0.0] * len(A), -BETA, neutral=("s0",))

    calm = loop_with(np.diag([math.exp(-DT / 10.0), 0.5]))
    n, m = an.neutral_and_other(calm)[0], an.mode_metrics(calm)
    assert len(n) == 1 and n[0]["state"] == "s0" and bool(m["stable"])
    assert m["largest_other_modulus"] == pytest.approx(0.5, rel=1e-12)
    bad = loop_with(np.diag([1.01, 0.5]))
    assert an.neutral_and_other(bad)[0] == []
    m = an.mode_metrics(bad)
    assert not bool(m["stable"]) and m["largest_other_modulus"] == pytest.approx(1.01, rel=1e-12)
    assert m["slowest_decay_rate_per_s"] == pytest.approx(-math.log(1.01) / DT, rel=1e-9)
    c, s = 0.9 * math.cos(0.1), 0.9 * math.sin(0.1)
    pair = toy([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 0.5]], [0.0] * 3, [0.0] * 3, SX, [0.0] * 3, -BETA,
               neutral=("s0", "s1"))
    assert an.neutral_and_other(pair)[0] == [] and int(an.mode_metrics(pair)["n_neutral"]) == 0
    # the neutral integrator on the circle stays neutral by the spec's 1e-6 rule
    assert int(an.mode_metrics(loop_with(np.diag([1.0 + 1e-12, 0.5])))["n_neutral"]) == 1


def test_map_over_contact_stiffness_is_per_loop():
    """The approach loop has no contact, so its metrics do not depend on contact.stiffness (constant columns);
    the contact loop's do (its mode set moves with sqrt(k / m)), so the plain column (the contact loop's) is not
    flat. spectral_radius is over all modes; largest_other_modulus leaves the neutral ones out and is < 1 on
    a stable contact loop."""
    sc = load_scenario(SBC1)
    axes = [stability.parse_grid("contact.stiffness=log:3e5:3e7:4"), stability.parse_grid("contact.damping=50:200:2")]
    rows = stability.compute_map(sc, axes)
    assert all(r["valid"] for r in rows)
    appr = {r["min_damping_ratio_approach"] for r in rows}
    assert max(appr) - min(appr) <= 1e-9 * max(abs(v) for v in appr)
    contact = [r["min_damping_ratio"] for r in rows]
    assert contact == [r["min_damping_ratio_contact"] for r in rows]
    assert max(contact) - min(contact) > 1e-3
    for r in rows:
        assert r["stable"] == (r["stable_contact"] and r["stable_approach"])
        if r["stable_contact"]:
            assert r["largest_other_modulus_contact"] < 1.0
            assert r["largest_other_modulus_contact"] <= r["spectral_radius_contact"]


def test_summary_says_why_the_bandwidths_are_null(monkeypatch, tmp_path):
    """A model that refuses the scenario: both bandwidth keys null and amplification.reason its error (the
    summary says why; report.md stays as it was, tests/test_metrics_outputs.py)."""
    from hapamp_sim.linear import loop as lin_loop
    from hapamp_sim.results import metrics, report_md

    def refuses(values):
        raise ValueError("not in contact at the operating point")

    monkeypatch.setattr(lin_loop, "build", refuses)

    class Run:
        scenario = load_scenario(SBC1).data

    run = Run()
    m = {x.key: x for x in metrics.registered()}
    summary = {}
    for k in ("amplification.bandwidth_hz", "amplification.force_bandwidth_hz", "amplification.reason"):
        metrics.put(summary, k, m[k].compute(run))
    assert summary["amplification"]["bandwidth_hz"] is None
    assert "not in contact" in summary["amplification"]["reason"]
    assert report_md.bandwidth_warnings(summary) == []  # report.md as before (no bandwidth, no warning)


def test_check_outcome_threshold():
    """--check: a contact lost for at most CONTACT_LOST_MAX of the window is "held"; above it "contact lost";
    the any-loss rule (threshold 0) is reported beside it."""
    lim = stability.CONTACT_LOST_MAX
    assert stability.outcome({"status": "ok", "contact_lost_fraction": 0.0}) == "held"
    assert stability.outcome({"status": "ok", "contact_lost_fraction": lim}) == "held"
    assert stability.outcome({"status": "ok", "contact_lost_fraction": 2 * lim}) == "contact lost"
    assert stability.outcome({"status": "ok", "contact_lost_fraction": lim / 2}, 0.0) == "contact lost"


def test_a_map_with_no_valid_point_exits_2(capsys, tmp_path):
    """Every DOB cutoff above its Nyquist rate pi / dt (9e4 rad/s at 35 us): exit 2, one line naming the key
    and the first point's error; nothing written."""
    from hapamp_sim import cli
    out = tmp_path / "m"
    argv = ["stability", str(SBC1), "--grid", "observer.dob_cutoff=2e5:3e5:2", "--grid",
            "contact.stiffness=1e6:3e6:2", "--out", str(out)]
    assert cli.main(argv) == 2
    err = capsys.readouterr().err
    assert "Traceback" not in err and len(err.strip().splitlines()) == 1, err
    assert "no valid point" in err and "observer.dob_cutoff" in err and "Nyquist" in err
    assert list(tmp_path.iterdir()) == []


def test_check_sweep_file_is_written_in_the_staging_folder(monkeypatch, tmp_path):
    """run_checks writes its sweep file in the folder being written (staging), never beside `out`, and removes
    it; the checks rows carry both the thresholded outcome and the any-loss one."""
    import hapamp_sim.batch as batch
    seen = {}

    def fake_run_batch(sweep, out, **kw):
        seen["sweep"] = Path(sweep)
        seen["existed"] = Path(sweep).is_file()
        return type("R", (), {"rows": [{"observer.dob_cutoff": 300.0, "contact.stiffness": 1e6, "status": "ok",
                                        "contact_lost_fraction": 0.005, "case": "c0"}]})()

    monkeypatch.setattr(batch, "run_batch", fake_run_batch)
    axes = [stability.parse_grid("observer.dob_cutoff=300:400:2"), stability.parse_grid("contact.stiffness=1e6:2e6:2")]
    staging = tmp_path / ".stage"
    staging.mkdir()
    picks = [{"observer.dob_cutoff": 300.0, "contact.stiffness": 1e6, "stable": True}]
    rows = checks.run_checks(str(SBC1), (), (), axes, picks, staging / "checks", 1, staging=staging)
    assert seen["existed"] and seen["sweep"].parent == staging
    assert list(staging.iterdir()) == [] and sorted(p.name for p in tmp_path.iterdir()) == [".stage"]
    assert rows[0]["simulated"] == "held" and rows[0]["agree"] is True
    assert rows[0]["simulated_any_loss"] == "contact lost" and rows[0]["agree_any_loss"] is False


def test_linear_json_has_both_moduli_per_loop():
    """analyse (linear.json): spectral_radius over all modes, largest_other_modulus over the non-neutral ones
    (<= it; < 1 on the stable paper SBC loop), for the contact loop and under `approach`; the mode numbers
    are mode_metrics's (one definition, two routes: one point's eig against the batch's)."""
    import hapamp_sim.linear as lin
    sc = load_scenario(SBC1)
    loop = lin.build(sc)
    a = lin.analyse(loop, sc)
    for d in (a, a["approach"]):
        assert d["largest_other_modulus"] <= d["spectral_radius"]
    assert a["stable"] and a["largest_other_modulus"] < 1.0
    m = an.mode_metrics(loop)
    for k in ("spectral_radius", "largest_other_modulus", "min_damping_ratio", "slowest_decay_rate_per_s"):
        assert float(m[k]) == pytest.approx(a[k], rel=1e-7), k


@pytest.mark.parametrize("metric, loop", [("spectral_radius", "contact"), ("min_damping_ratio", "approach")])
def test_map_cli_loop_and_metric(tmp_path, metric, loop):
    """`hapamp stability --metric M --loop L`: the folder written, stability.json records the loop, the csv
    has every metric per loop."""
    import csv
    import json
    from hapamp_sim import cli
    out = tmp_path / "m"
    argv = ["stability", str(SBC1), "--grid", "contact.stiffness=log:1e6:1e7:3", "--grid",
            "observer.dob_cutoff=200:400:3", "--metric", metric, "--loop", loop, "--out", str(out)]
    assert cli.main(argv) == 0
    doc = json.loads((out / "stability.json").read_text())
    assert doc["loop"] == loop and doc["metric"] == metric and (out / "figures" / "map.png").is_file()
    with open(out / "stability.csv", newline="") as f:
        head = next(csv.reader(f))
    assert all(f"{m}_{op}" in head for m in stability.METRICS for op in stability.LOOPS)
