"""Values that validate must run (issue 8, review of the loaders): encoder counts stay exact
integers on both engines, and drawn in-range values either run a few control steps or stop with a
SimulationError, never an unexpected exception."""
from __future__ import annotations

import dataclasses
import math

import pytest

from conftest import PAPER
from hapamp_sim import cli, scenario, simulate
from hapamp_sim.scenario import COUNT_MAX, load_scenario
from hapamp_sim.sensors import encoder_count

SBC = PAPER / "sbc_surface1.yaml"


def one_error(capsys, argv, *needles):
    rc = cli.main([str(a) for a in argv])
    lines = capsys.readouterr().err.splitlines()
    assert rc == 2 and len(lines) == 1 and lines[0].startswith("error: "), (rc, lines)
    for n in needles:
        assert n in lines[0], lines[0]


def steps(sc, n=10):
    """prepare plus the first n control periods on the reference engine."""
    setup = simulate.prepare(sc)
    setup = dataclasses.replace(setup, lp=setup.lp._replace(n_steps=min(setup.lp.n_steps, n)))
    return simulate.run_reference(setup)


# --------------------------------------------------------------------------- encoder counts
@pytest.mark.parametrize("side", ["master", "replica"])
def test_encoder_resolution_bound_is_the_exact_float_count(capsys, side):
    """(travel_limit + 10 position_noise) / resolution <= 2^53: at the bound accepted, just below refused."""
    d = load_scenario(SBC).data[side]
    lim, rms = d["travel_limit"], 1e-3 * d["travel_limit"]
    bound = (lim + 10 * rms) / COUNT_MAX
    ok = bound * (1 + 1e-12)
    sc = load_scenario(SBC, {f"{side}.encoder_resolution": ok, f"{side}.position_noise": rms})
    steps(sc)
    # the largest count the loop can form is exact: one resolution more is one count more
    c = encoder_count(lim, ok, 10 * rms)
    assert c <= COUNT_MAX and encoder_count(lim + ok, ok, 10 * rms) - c in (1.0, 2.0)
    for bad in (bound * (1 - 1e-9), 1e-22, 1e-320, 5e-324):
        one_error(capsys, ["validate", SBC, "--set", f"{side}.position_noise={rms!r}",
                           "--set", f"{side}.encoder_resolution={bad!r}"], f"{side}.encoder_resolution", "2^53")


@pytest.mark.parametrize("side", ["master", "replica"])
def test_position_noise_is_at_most_the_travel_limit(capsys, side):
    lim = load_scenario(SBC).data[side]["travel_limit"]
    steps(load_scenario(SBC, {f"{side}.position_noise": lim, f"{side}.encoder_resolution": 1.0}))
    for bad in (lim * (1 + 1e-9), 1e308):
        one_error(capsys, ["validate", SBC, "--set", f"{side}.position_noise={bad!r}"],
                  f"{side}.position_noise", "travel_limit")


def test_surface_width_whose_half_is_zero_is_refused(capsys):
    steps(load_scenario(SBC, {"surface.width": 1e-320, "contact.model": "mujoco"}))
    one_error(capsys, ["validate", SBC, "--set", "surface.width=5e-324"], "surface.width", "half")
