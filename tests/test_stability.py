"""`hapamp stability` (spec section 9): the grid, the vectorised map, the boundary, --check, bad input.

The boundary machinery is checked in closed form on a toy loop stood in for hapamp_sim.linear (one state,
x' = (1 - g_d C_f dt) x: stable iff 0 < g_d C_f dt < 2, a hyperbola in the (g_d, C_f) plane; its damping in
closed form); the vectorised map on the real loop is checked point by point against hapamp_sim.linear.analyse
(the same definitions by a second route: one point at a time, its own eigen-decomposition).
"""
from __future__ import annotations

import csv
import json
import math
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

from hapamp_sim import cli
from hapamp_sim.config.scenario import load_scenario
from hapamp_sim.linear import outputs, stability
from hapamp_sim.linear.stability import checks

REPO = Path(__file__).resolve().parents[1]
SBC1 = REPO / "scenarios" / "paper" / "sbc_surface1.yaml"


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


# --------------------------------------------------------------------------- a toy loop, closed form
class Toy:
    """x[k+1] = (1 - g_d C_f dt) x[k], the same loop at both operating points (contact and approach)."""

    @staticmethod
    def build_batch(points, operating_point="contact"):
        a = np.array([1.0 - p["observer.dob_cutoff"] * p["controller.cf"] * p["control_period"] for p in points])
        return SimpleNamespace(A=a[:, None, None], dt=points[0]["control_period"], state_names=("x",), neutral=[])

    @staticmethod
    def build(p, operating_point="contact"):
        one = Toy.build_batch([p])
        return SimpleNamespace(A=one.A[0], dt=one.dt, state_names=("x",), neutral=[])


@pytest.fixture
def toy(monkeypatch):
    monkeypatch.setattr(outputs, "core", lambda: Toy)


def test_toy_boundary_in_closed_form(toy, tmp_path, capsys):
    """Every point's stable flag is 0 < g C_f dt < 2 (points within 1e-9 of the boundary skipped: round-off);
    its min_damping_ratio the closed form: z = 1 - g C_f dt, zeta = 1 for 0 < z < 1, and for -1 < z < 0
    (s = (ln|z| + j pi) / dt) zeta = -ln|z| / sqrt(ln^2|z| + pi^2); spectral radius |z|."""
    out = tmp_path / "map"
    argv = ["stability", str(SBC1), "--grid", "observer.dob_cutoff=log:2e4:8e4:25",
            "--grid", "controller.cf=log:0.3:3:20", "--out", str(out)]
    assert cli.main(argv) == 0
    rows = read_csv(out / "stability.csv")
    assert len(rows) == 25 * 20
    dt = 35e-6
    n_checked = 0
    for r in rows:
        g, cf = float(r["observer.dob_cutoff"]), float(r["controller.cf"])
        if r["valid"] != "true":  # above the DOB's Nyquist rate pi / dt: the scenario's own check
            assert g >= math.pi / dt and "Nyquist" in r["error"]
            continue
        x = g * cf * dt
        if abs(x - 2.0) < 1e-9:
            continue
        z = 1.0 - x
        assert (r["stable"] == "true") == (0 < x < 2), r
        assert float(r["spectral_radius"]) == pytest.approx(abs(z), rel=1e-12)
        lz = math.log(abs(z))
        zeta = 1.0 if z > 0 else -lz / math.hypot(lz, math.pi)
        assert float(r["min_damping_ratio"]) == pytest.approx(zeta, rel=1e-9)
        n_checked += 1
    assert n_checked > 400
    doc = json.loads((out / "stability.json").read_text())
    assert 0 < doc["stable"] < doc["valid"] <= doc["points"] == 500
    assert (out / "figures" / "map.png").stat().st_size > 5_000


def test_pick_checks_nearest_on_each_side(toy, tmp_path):
    sc = load_scenario(SBC1)
    axes = [stability.parse_grid("observer.dob_cutoff=log:2e4:8e4:25"), stability.parse_grid("controller.cf=0.3:3:20")]
    rows = stability.compute_map(sc, axes)
    g = checks.stable_grid(rows, 25, 20)
    for steps in (1, 2):
        picks = checks.pick_checks(rows, 25, 20, 6, steps)
        assert sum(p["stable"] for p in picks) == 3 and sum(not p["stable"] for p in picks) == 3
        for p in picks:  # `steps` grid steps (Chebyshev) from the nearest point of the other class
            i, j = p["i"], p["j"]
            other = 0 if p["stable"] else 1
            ii, jj = np.nonzero(g == other)
            assert np.min(np.maximum(abs(ii - i), abs(jj - j))) == steps


def test_boundary_distance_by_hand():
    g = np.array([[1, 1, 1, 0], [1, 1, 0, 0], [-1, 1, 1, 0]])
    d = checks.boundary_distance(g, 2)
    assert d.tolist() == [[2, 1, 1, 1], [2, 1, 1, 1], [0, 1, 1, 1]]


# --------------------------------------------------------------------------- the real loop, vectorised
def test_map_equals_analyse_point_by_point():
    """The batched map (build_batch, eigenvalues over the stack) and analyse() one point at a time agree:
    stable the same (contact and approach loops both), each loop's metrics (``*_contact``, ``*_approach``) to 1e-7 relative (two LAPACK calls on the same matrices; the slowest modes
    are near z = 1 where ln z loses ~|1 - z|^-1 ~ 1e5 of the 1e-16 round-off)."""
    import hapamp_sim.linear as lin
    sc = load_scenario(SBC1)
    axes = [stability.parse_grid("master.amplifier_time_constant,replica.amplifier_time_constant=log:1e-5:2e-3:4"),
            stability.parse_grid("observer.dob_cutoff=200:1e5:3")]
    rows = stability.compute_map(sc, axes)
    assert [r["valid"] for r in rows].count(False) == 4  # 1e5 rad/s is above the DOB's Nyquist rate
    seen = set()
    for r in rows:
        if not r["valid"]:
            assert "Nyquist" in r["error"] and r["stable"] is None
            continue
        p = sc.with_overrides({k: r[k] for k in ("master.amplifier_time_constant",
                                                  "replica.amplifier_time_constant", "observer.dob_cutoff")})
        a = lin.analyse(lin.build(p), p)
        assert r["stable"] == a["stable"]
        assert r["stable_contact"] == a["stable_in_contact"] and r["stable_approach"] == a["approach"]["stable"]
        seen.add(a["stable"])
        for k in stability.METRICS:  # per loop; the plain column is the contact loop's
            assert r[f"{k}_contact"] == pytest.approx(a[k], rel=1e-7, abs=1e-12), k
            assert r[f"{k}_approach"] == pytest.approx(a["approach"][k], rel=1e-7, abs=1e-12), k
            assert r[k] == r[f"{k}_contact"], k
    assert seen == {True, False}  # the grid crosses the boundary (lag 2 ms is unstable, 10 us stable)


def assert_exit2(capsys, argv, *needles):
    assert cli.main(argv) == 2
    err = capsys.readouterr().err
    assert "Traceback" not in err and err.startswith("error: ") and len(err.strip().splitlines()) == 1, err
    for n in needles:
        assert n in err, (n, err)


@pytest.mark.parametrize("grid, needle", [
    ("observer.dob_cutof=1:2:3", "not a scenario key"),
    ("controller.kind=1:2:3", "not numeric"),
    ("observer.dob_cutoff=100:200:1", "N must be at least 2"),
    ("observer.dob_cutoff=log:0:200:5", "log spacing needs START > 0"),
    ("observer.dob_cutoff=log:-1:200:5", "log spacing needs START > 0"),
    ("observer.dob_cutoff=100:200", "expected START:STOP:N"),
    ("observer.dob_cutoff=a:200:4", "must be numbers"),
    ("observer.dob_cutoff=100:200:4.5", "N must be an integer"),
    ("observer.dob_cutoff", "expected KEY=START:STOP:N"),
    ("observer.dob_cutoff=100:100:4", "are equal"),
])
def test_bad_grid_exit_2(capsys, tmp_path, grid, needle):
    out = tmp_path / "m"
    assert_exit2(capsys, ["stability", str(SBC1), "--grid", grid, "--grid", "contact.stiffness=1e6:3e6:3",
                          "--out", str(out)], "--grid", needle)
    assert not out.exists() and list(tmp_path.iterdir()) == []


def test_bad_options_exit_2(capsys, tmp_path):
    out = str(tmp_path / "m")
    base = ["stability", str(SBC1), "--out", out]
    assert_exit2(capsys, base + ["--grid", "contact.stiffness=1e6:3e6:300", "--grid", "observer.dob_cutoff=1:9:300"],
                 "--grid", "above the limit")
    assert_exit2(capsys, base + ["--grid", "contact.stiffness=1e6:3e6:3"], "--grid", "exactly two")
    assert_exit2(capsys, base + ["--grid", "contact.stiffness=1e6:3e6:3", "--grid", "contact.stiffness=1:2:3"],
                 "--grid", "on both axes")
    two = ["--grid", "contact.stiffness=1e6:3e6:3", "--grid", "observer.dob_cutoff=100:300:3"]
    assert_exit2(capsys, base + two + ["--check", "-2"], "--check")
    assert_exit2(capsys, base + two + ["--check-steps", "0"], "--check-steps")
    assert_exit2(capsys, base + two + ["--set", "contact.stiffnes=3"], "contact.stiffnes")
    assert cli.main(base + two + ["--metric", "bogus"]) == 2  # argparse's own: exit 2 naming the option
    assert "--metric" in capsys.readouterr().err
    mine = tmp_path / "mine"
    mine.mkdir()
    (mine / "notes.txt").write_text("keep")
    assert_exit2(capsys, ["stability", str(SBC1), *two, "--out", str(mine)], "not a complete hapamp stability")
    assert (mine / "notes.txt").read_text() == "keep"


# --------------------------------------------------------------------------- --check
@pytest.mark.slow
def test_check_two_runs_on_both_sides(tmp_path, capsys):
    """--check 2 on a 2 x 2 grid across the amplifier-lag boundary (10 us: stable, the simulation holds;
    1 ms: unstable, the contact chatters and the platform never starts): one run each side, through the
    batch runner, both agree with the prediction. Short runs (7 s, the scenario's minimum 6.5 s)."""
    out = tmp_path / "chk"
    argv = ["stability", str(SBC1), "--set", "duration=7",
            "--grid", "master.amplifier_time_constant,replica.amplifier_time_constant=log:1e-5:1e-3:2",
            "--grid", "operator.stiffness=250:350:2", "--check", "2", "--workers", "2", "--out", str(out)]
    assert cli.main(argv) == 0
    text = capsys.readouterr().out
    assert "checks 2: 2 agree" in text
    rows = read_csv(out / "checks.csv")
    assert len(rows) == 2
    assert {r["predicted_stable"] for r in rows} == {"true", "false"}
    for r in rows:
        assert r["simulated"] in ("held", "diverged", "contact lost")
        assert r["agree"] == "true"
        assert float(r["master.amplifier_time_constant"]) == float(r["replica.amplifier_time_constant"])
    assert (out / "checks" / ".hapamp-batch").is_file() and (out / "checks" / "results.csv").is_file()
    doc = json.loads((out / "stability.json").read_text())
    assert doc["checks"]["agree"] == 2 and doc["checks"]["stable_side"] == 1
    # a complete stability folder (with its checks batch) is replaced by a rerun
    assert cli.main(argv[:-6] + ["--out", str(out)]) == 0
    assert not (out / "checks").exists()
