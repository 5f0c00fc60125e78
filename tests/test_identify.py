"""`hapamp identify` and `--overlay`: the f_error model identified as a lab would, from counts and currents.

What the identification can promise (identify.py): each value is the true one times K_fn / K_f (the lab
knows only the nominal force constant), up to its stated 1-sigma uncertainty: the least-squares
standard error from the scatter of the segment means (stiction shows there) plus the quantisation
floor of the segment means carried through the fit. So the test bound is
|identified - (K_fn/K_f) true| <= 3 sigma, and, seen from the truth,
|identified - true| <= |1 - K_fn/K_f| true + 3 sigma. Where the rig cannot follow its program it refuses.
"""
import math

import numpy as np
import pytest

from conftest import MINIMAL_YAML, REPO, make_scenario
from hapamp_sim.results import analysis
from hapamp_sim import api, identify
from hapamp_sim.config import scenario
from hapamp_sim.cli import main
from hapamp_sim.config.scenario import load_scenario, yaml_load

TRUTH = dict(replica__mass=0.15, replica__viscous_friction=1.0, replica__coulomb_friction=0.05,
             master__viscous_friction=2.0, master__coulomb_friction=0.1,
             replica__force_constant=8.87 * 1.05, master__force_constant=24.0 * 0.95)


def true_value(sc, key):
    side, leaf = key.split(".")
    if leaf == "model_gravity_force":
        return sc["replica.mass"] * sc["physics.gravity"] * sc["replica.com_distance"] / sc["replica.arm_radius"]
    return sc[f"{side}.{leaf[len('model_'):]}"]


@pytest.fixture(scope="module")
def recorded():
    sc = make_scenario(**TRUTH)
    setup, prog, arrays = identify.record(sc)
    return sc, setup, prog, arrays


def test_identify_recovers_friction_and_gravity_in_nominal_force_constant_terms(recorded):
    # identify.identify(sc) is exactly analyse(*record(sc)): the TRUTH rig's recording (a 2 s simulation on a
    # quiet machine) is shared with the tests below instead of simulated twice; identify() itself runs further on.
    sc, setup, prog, arrays = recorded
    res = identify.analyse(setup.cp, setup.period, prog, *arrays)
    assert set(res) == set(scenario.OVERLAY_KEYS)
    for key, (value, sigma) in res.items():
        side = key.split(".")[0]
        kr = sc[f"{side}.nominal_force_constant"] / sc[f"{side}.force_constant"]
        true = true_value(sc, key)
        assert sigma > 0 and math.isfinite(sigma)
        assert abs(value - kr * true) <= 3 * sigma, (key, value, kr * true, sigma)
        assert abs(value - true) <= abs(1 - kr) * true + 3 * sigma
    # the force-constant error is visible as such: the replica gravity reads 1/1.05 of the true one
    fg, sg = res["replica.model_gravity_force"]
    assert abs(fg - true_value(sc, "replica.model_gravity_force")) > 0.03 * fg


def test_identify_analysis_sees_counts_currents_and_the_controllers_parameters_only(recorded, tmp_path):
    """The analysis is a function of what the lab has: the controller's parameters (nominal values), the
    period, the program, and the logged counts and current references, here read back from a file."""
    sc, setup, prog, arrays = recorded
    np.savez(tmp_path / "log.npz", *arrays)
    with np.load(tmp_path / "log.npz") as z:
        logged = [z[f"arr_{i}"] for i in range(4)]
    res = identify.analyse(setup.cp, setup.period, prog, *logged)
    assert res == identify.analyse(setup.cp, setup.period, prog, *arrays)
    kr = sc["replica.nominal_force_constant"] / sc["replica.force_constant"]
    fg, sg = res["replica.model_gravity_force"]
    assert abs(fg - kr * true_value(sc, "replica.model_gravity_force")) <= 3 * sg
    # and it uses them: the same currents read as 10 % stronger give a 10 % larger gravity
    res2 = identify.analyse(setup.cp, setup.period, prog, logged[0], logged[1], logged[2], 1.1 * logged[3])
    assert res2["replica.model_gravity_force"][0] == pytest.approx(1.1 * fg, rel=1e-9)


def _segment(prog, axis, kind, word):
    return next((a, b) for ax, k, a, b, label in prog.segments if ax == axis and k == kind and word in label)


def test_analysis_refuses_a_sweep_or_hold_the_axis_did_not_follow(recorded):
    sc, setup, prog, (cm, cr, im, ir) = recorded
    a, b = _segment(prog, "master", "sweep", "+0.03")
    stuck = cm.copy()
    stuck[a:b] = cm[a]  # the axis stood still through its sweep
    with pytest.raises(identify.IdentificationError, match="master sweep .* did not follow"):
        identify.analyse(setup.cp, setup.period, prog, stuck, cr, im, ir)
    a, b = _segment(prog, "replica", "hold", "+0.15")
    off = cr.copy()
    off[a:b] += int(round(0.2 * identify.APPROACH / setup.cp.replica.res))  # stood 20 % of the approach away
    with pytest.raises(identify.IdentificationError, match="replica hold .* did not reach"):
        identify.analyse(setup.cp, setup.period, prog, cm, off, im, ir)
    sat = im.copy()
    a, b = _segment(prog, "master", "sweep", "-0.01")
    sat[b - 2] = -setup.cp.master.i_limit  # one period at the limit in the steady part
    with pytest.raises(identify.IdentificationError, match="master sweep .* reached its limit"):
        identify.analyse(setup.cp, setup.period, prog, cm, cr, sat, ir)


def test_analysis_refuses_values_the_overlay_would_refuse(recorded):
    sc, setup, prog, (cm, cr, im, ir) = recorded
    cp = setup.cp._replace(master=setup.cp.master._replace(i_limit=1e300))
    with pytest.raises(identify.IdentificationError, match="master.model_viscous_friction: .*must be <= 1e"):
        identify.analyse(cp, setup.period, prog, cm, cr, 1e8 * im, ir)
    nan = ir.copy()
    nan[:] = np.nan
    with pytest.raises(identify.IdentificationError):
        identify.analyse(setup.cp, setup.period, prog, cm, cr, im, nan)


@pytest.mark.parametrize("sets", [["master.coulomb_friction=500"],  # the motor gives at most 5 A * 24 = 120 N
                                  ["master.coulomb_friction=100", "master.current_limit=1e-4"],
                                  ["master.coulomb_friction=1", "master.current_limit=1e-3"]])
def test_identify_cli_refuses_an_axis_that_cannot_follow(tmp_path, capsys, sets):
    scen = tmp_path / "s.yaml"
    scen.write_text(MINIMAL_YAML)
    out = tmp_path / "m.yaml"
    args = [x for s in sets for x in ("--set", s)]
    # --quiet: a loaded machine makes the rig's run long enough for progress lines (not what is checked here)
    assert main(["identify", str(scen), *args, "--out", str(out), "--quiet"]) == 1
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "master sweep" in err and "limit" in err, err
    assert not out.exists() and list(tmp_path.iterdir()) == [scen]


def test_identify_without_coulomb_friction_is_bounded_by_quantisation():
    """With no stiction the holds' pair means scatter only by quantisation: the gravity bound comes down to
    the floor, so a 0.1 % gravity error would fail it."""
    sc = make_scenario(**dict(TRUTH, replica__coulomb_friction=0.0, master__coulomb_friction=0.0))
    res = identify.identify(sc)
    for key, (value, sigma) in res.items():
        side = key.split(".")[0]
        kr = sc[f"{side}.nominal_force_constant"] / sc[f"{side}.force_constant"]
        assert abs(value - kr * true_value(sc, key)) <= 3 * sigma, (key, value, kr * true_value(sc, key), sigma)
    fg, sg = res["replica.model_gravity_force"]
    assert 3 * sg < 1e-3 * fg


def test_identify_cli_overlay_then_run_has_small_force_bias(tmp_path, capsys):
    scen = tmp_path / "s.yaml"
    scen.write_text(MINIMAL_YAML)
    sets = ["replica.mass=0.15", "replica.viscous_friction=1.0", "replica.coulomb_friction=0.05",
            "master.viscous_friction=2.0"]
    out = tmp_path / "model.yaml"
    args = []
    for s in sets:
        args += ["--set", s]
    assert main(["identify", str(scen), *args, "--out", str(out)]) == 0
    overlay = yaml_load(out.read_text())
    assert set(overlay) == {"master", "replica"}
    sigma_of, section = {}, None
    for line in out.read_text().splitlines():
        if line.endswith(":") and not line.startswith(" "):
            section = line[:-1]
        if "# +-" in line:
            sigma_of.setdefault(section, {})[line.split(":")[0].strip()] = float(line.split("# +-")[1].split()[0])
    run_sets = sets + ["duration=5", "platform.start=time", "platform.start_time=0.5", "analysis.settle_time=1",
                       "surface.wavelength=3e-3"]
    plain = load_scenario(scen, run_sets)
    ident = load_scenario(scen, run_sets, overlays=[out])
    assert ident["replica.model_gravity_force"] == overlay["replica"]["model_gravity_force"]
    fg_true = true_value(plain, "replica.model_gravity_force")
    exact = load_scenario(scen, run_sets + [f"replica.model_gravity_force={fg_true!r}",
                                            "replica.model_viscous_friction=1.0", "replica.model_coulomb_friction=0.05",
                                            "master.model_viscous_friction=2.0"])
    res_plain = api.run(plain).summary
    run_ident, run_exact = api.run(ident), api.run(exact)
    # nominal model: the replica under-reads by the heavier arm, (0.15 - 0.106) g l_c / r = 0.216 N
    assert res_plain["force_bias"]["replica"] == pytest.approx(-0.044 * 9.81 * 0.5, abs=0.01)
    # identified model: against the run with the exact model (kr = 1 here), what is left is the
    # identification error, <= 3 sigma of each term: gravity at |cos theta| <= 1, viscous at the
    # observer's speed in the window, Coulomb at |tanh| <= 1.
    for side, s in (("master", "m"), ("replica", "r")):
        sig = run_ident.signals.window(run_ident.signals.meta["t_steady_start"])
        vmax = float(np.max(np.abs(sig["v_" + s])))
        sg = sigma_of[side]
        bound = 3 * (sg.get("model_gravity_force", 0.0) + sg["model_viscous_friction"] * vmax
                     + sg["model_coulomb_friction"])
        diff = run_ident.summary["force_bias"][side] - run_exact.summary["force_bias"][side]
        print(side, "bias identified - exact", diff, "bound", bound)
        assert abs(diff) <= bound, (side, diff, bound)
    assert abs(run_ident.summary["force_bias"]["replica"]) < 0.1 * abs(res_plain["force_bias"]["replica"])


@pytest.mark.parametrize("text, what", [
    ("replica:\n  mass: 0.2\n", "replica.mass: an overlay holds model keys only"),
    ("duration: 3\n", "duration: an overlay holds model keys only"),
    ("replica:\n  model_gravity_force: -1\n", "must be >= 0"),
    ("replica:\n  model_gravity_force: 1e308\n", "must be <= 1e+06"),
    ("master:\n  model_viscous_friction: abc\n", "expected a number"),
    ("- 1\n", "expected"),
])
def test_bad_overlay_exits_2_naming_key_and_file(tmp_path, capsys, text, what):
    scen = tmp_path / "s.yaml"
    scen.write_text(MINIMAL_YAML)
    ov = tmp_path / "ov.yaml"
    ov.write_text(text)
    for cmd in ("validate", "run"):
        assert main([cmd, str(scen), "--overlay", str(ov)]) == 2
        err = capsys.readouterr().err.strip()
        assert len(err.splitlines()) == 1 and what in err and "ov.yaml" in err, err


def test_overlay_order_file_then_overlay_then_set(tmp_path):
    scen = tmp_path / "s.yaml"
    scen.write_text(MINIMAL_YAML)
    ov = tmp_path / "ov.yaml"
    ov.write_text("replica:\n  model_coulomb_friction: 0.02\n  model_gravity_force: 0.4\n")
    sc = load_scenario(scen, ["replica.model_gravity_force=0.3"], overlays=[ov])
    assert sc["replica.model_coulomb_friction"] == 0.02  # overlay over the file's default
    assert sc["replica.model_gravity_force"] == 0.3  # --set over the overlay


def test_identify_out_errors_exit_2(tmp_path, capsys):
    scen = tmp_path / "s.yaml"
    scen.write_text(MINIMAL_YAML)
    assert main(["identify", str(scen), "--out", str(tmp_path)]) == 2
    assert main(["identify", str(scen), "--out", str(tmp_path / "no" / "x.yaml")]) == 2
    assert main(["identify", str(scen), "--set", "replica.mass=-1", "--out", str(tmp_path / "x.yaml")]) == 2
    capsys.readouterr()
    assert main(["identify", str(scen), "--out", "/proc/x.yaml"]) == 2  # refused before simulating
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "/proc/x.yaml" in err and "cannot write" in err, err
    assert not (tmp_path / "x.yaml").exists()


def test_batch_overlay_applies_to_the_base_and_is_checked(tmp_path, capsys):
    scen = tmp_path / "s.yaml"
    scen.write_text(MINIMAL_YAML)
    sweep = tmp_path / "sw.yaml"
    sweep.write_text("base: s.yaml\ngrid:\n  replica.mass: [0.106, 0.15]\n")
    ov = tmp_path / "ov.yaml"
    ov.write_text("replica:\n  model_gravity_force: 0.7\n")
    from hapamp_sim import batch
    from hapamp_sim.config.sweep import expand, load_sweep
    cases = expand(load_sweep(sweep, [ov]))
    assert [c.scenario["replica.model_gravity_force"] for c in cases] == [0.7, 0.7]
    assert main(["batch", str(sweep), "--dry-run", "--overlay", str(ov)]) == 0
    capsys.readouterr()
    ov.write_text("replica:\n  mass: 0.2\n")
    assert main(["batch", str(sweep), "--dry-run", "--overlay", str(ov)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "ov.yaml" in err and "replica.mass" in err
    assert batch  # imported for the CLI path


def test_identification_compiled_and_reference_paths_agree_bit_for_bit():
    sc = make_scenario(replica__coulomb_friction=0.05, master__viscous_friction=2.0, replica__position_noise=4e-6,
                       master__position_noise=2e-7, seed=3)
    _, _, a = identify.record(sc, "compiled", periods=3000)
    _, _, b = identify.record(sc, "reference", periods=3000)
    for x, y in zip(a, b):
        np.testing.assert_array_equal(x, y)
    assert np.any(a[3] != 0.0)


def test_identify_with_coarse_encoders_stays_within_its_quantisation_floor():
    """Encoders 30-50x coarser than the defaults: the quantisation floors grow with the resolution (identify._segment)
    and still hold the error (the replica gravity is off by 5e-4 N here, 0.8 sigma)."""
    sc = make_scenario(**dict(TRUTH, replica__encoder_resolution=3e-4, master__encoder_resolution=3e-6))
    for key, (value, sigma) in identify.identify(sc).items():
        side = key.split(".")[0]
        kr = sc[f"{side}.nominal_force_constant"] / sc[f"{side}.force_constant"]
        assert abs(value - kr * true_value(sc, key)) <= 3 * sigma, (key, value, kr * true_value(sc, key), sigma)


def test_identify_with_sensor_noise_stays_within_its_bound():
    kw = dict(TRUTH, replica__position_noise=4e-6, master__position_noise=2e-7, seed=5)
    sc = make_scenario(**kw)
    for key, (value, sigma) in identify.identify(sc).items():
        side = key.split(".")[0]
        kr = sc[f"{side}.nominal_force_constant"] / sc[f"{side}.force_constant"]
        assert abs(value - kr * true_value(sc, key)) <= 3 * sigma, (key, value, kr * true_value(sc, key), sigma)


def test_a_symlinked_out_is_refused_and_written_files_get_the_umask_mode(tmp_path, capsys):
    """The link policy (results/outguard.py): identify --out, model --out and keys --update never write through a
    link nor replace one (exit 2, the link and its target as they were); cli._write_atomic's file is 0666 minus
    the umask, not mkstemp's private 0600."""
    import os
    import stat

    from conftest import MINIMAL_YAML
    from hapamp_sim import cli
    target = tmp_path / "real.yaml"
    target.write_text("old\n")
    link = tmp_path / "link.yaml"
    link.symlink_to(target)
    scen = tmp_path / "s.yaml"
    scen.write_text(MINIMAL_YAML)
    for argv in (["identify", str(scen), "--out", str(link)], ["model", str(scen), "--out", str(link)],
                 ["keys", "--update", str(link)]):
        assert cli.main(argv) == 2, argv
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and "symbolic link" in err and str(link) in err, err
        assert link.is_symlink() and target.read_text() == "old\n"
    fresh = tmp_path / "fresh.yaml"
    cli._write_atomic(fresh, "new\n")
    umask = os.umask(0)
    os.umask(umask)
    assert stat.S_IMODE(fresh.stat().st_mode) == 0o666 & ~umask
    assert sorted(p.name for p in tmp_path.iterdir()) == ["fresh.yaml", "link.yaml", "real.yaml", "s.yaml"]


# ----------------------------------------------------------------------------- any surface kind (issue 31)
MEASURED = "scenarios/surfaces/measured_profile.yaml"


def test_the_rig_replaces_every_surface_kind_by_the_flat_one():
    """The rig never touches the surface, so any kind gives way to the flat one: a profile scenario's rig has
    the very surface of a sinusoid scenario's rig (the flat one, its extent the default margin)."""
    from hapamp_sim.blocks import surface
    for path in sorted((REPO / "scenarios" / "surfaces").glob("*.yaml")):
        s = identify.rig_scenario(load_scenario(path)).data["surface"]
        assert s["kind"] == "flat" and s["roughness"]["rms_height"] == 0 and s["defects"] == (), path
    prof = load_scenario(MEASURED)
    assert prof.data["surface"]["kind"] == "profile"
    sine = prof.with_overrides({"surface.kind": "sinusoid", "surface.amplitude": 1e-4,
                                "surface.wavelength": surface.SURFACE_MARGIN})
    assert surface.params(identify.rig_scenario(prof).data) == surface.params(identify.rig_scenario(sine).data)


def test_identify_command_on_the_shipped_profile_scenario(tmp_path, capsys):
    out = tmp_path / "m.yaml"
    assert main(["identify", MEASURED, "--out", str(out)]) == 0, capsys.readouterr().err
    overlay = yaml_load(out.read_text())
    assert set(overlay) == {"master", "replica"} and overlay["replica"]["model_gravity_force"] > 0
    assert main(["validate", MEASURED, "--overlay", str(out)]) == 0
