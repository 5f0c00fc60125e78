"""The review of the surface kinds' validation (issue 11): each refusal through load_scenario on a scenario
file, exit 2 naming the key of the feature at fault.

The tip rides a rise of its centre's locus L(p) only up to dL/dp = 1 (45 degrees: beyond, the contact
force, along the locus normal (-L', 1), pushes the platform back harder than it lifts the arm, which moves
only normal to the surface). Where the tip rests on a plane flank of slope s the locus is parallel to it
(L' = s); on a corner it is a circle of radius R (+ r_e): a vertical wall of height H met first at its top
gives an upward normal component c = (R - (H - r_e)) / (R + r_e) and L' = sqrt(1 - c^2) / c.
"""
import copy

import numpy as np
import pytest
import yaml

from conftest import PAPER
from hapamp_sim import load_scenario
from hapamp_sim.blocks import surface_checks, surface_input
from hapamp_sim.config import named_files
from hapamp_sim.errors import ScenarioError

R = 0.5e-3  # the paper's tip radius (m)
BASE = yaml.safe_load((PAPER / "sbc_surface1.yaml").read_text())


def write(tmp_path, surface_section, name="s.yaml", duration=4.5, **top):
    d = copy.deepcopy(BASE)
    d["surface"] = surface_section
    d.update({"duration": duration, "analysis": {"settle_time": 0.0}})
    d.setdefault("platform", {})["start_time"] = 0.1
    for k, v in top.items():
        sec, leaf = k.split("__")
        if leaf:
            d.setdefault(sec, {})[leaf] = v
    path = tmp_path / name
    path.write_text(yaml.safe_dump(d))
    return path


def refused(path, match):
    with pytest.raises(ScenarioError, match=match) as e:
        load_scenario(path)
    assert "np.float64" not in e.value.message
    return e.value


SHORT = ["duration=4.5", "platform.start_time=0.1", "analysis.settle_time=0.0"]
SINE = {"kind": "sinusoid", "amplitude": 1e-4, "wavelength": 1e-2}


# --------------------------------------------------------------------------- 1. one locus rule


def test_pit_far_wall_steeper_than_45_degrees(tmp_path):
    """A pit 1 mm deep over 2 mm: its flanks reach pi H / w = 1.57 and the 1 mm sphere's locus follows the
    far flank (a rise); 0.2 mm deep: 0.31, rides."""
    pit = {"kind": "pit", "position": 5e-3, "width": 2e-3, "height": 1e-3}
    refused(write(tmp_path, dict(SINE, defects=[pit])), r"surface\.defects\[0\]\.height: .*jams")
    load_scenario(write(tmp_path, dict(SINE, defects=[dict(pit, height=2e-4)])))


def test_scratch_far_wall(tmp_path):
    """A V-groove 1 mm deep and 1 mm wide has flanks of slope 2: the sphere (1 mm across) sits on them."""
    sc = {"kind": "scratch", "position": 5e-3, "width": 1e-3, "height": 1e-3}
    refused(write(tmp_path, dict(SINE, defects=[sc])), r"surface\.defects\[0\]\.height: .*jams")


def test_steep_triangle_grating(tmp_path):
    """A triangle of slope 4A / lambda = 2 (A = 1 mm, lambda = 2 mm) jams; 4A / lambda = 0.2 rides."""
    g = {"kind": "grating", "shape": "triangle", "amplitude": 1e-3, "wavelength": 2e-3}
    refused(write(tmp_path, g), r"surface\.amplitude: .*jams")
    load_scenario(write(tmp_path, dict(g, amplitude=1e-4)))


def test_steep_ramp_in_a_profile_file(tmp_path):
    """A profile file rising 0.5 mm over 0.1 mm (slope 5, higher than the tip rounds off) names surface.file."""
    x = np.linspace(-0.01, 0.03, 4001)
    z = np.clip((x - 0.005) / 1e-4, 0.0, 1.0) * 5e-4
    (tmp_path / "p.csv").write_text("x_m,z_m\n" + "".join(f"{float(a)!r},{float(b)!r}\n" for a, b in zip(x, z)))
    refused(write(tmp_path, {"kind": "profile", "file": "p.csv"}), r"surface\.file: .*jams")


def test_edge_rule_is_the_locus_rule(tmp_path):
    """The old edge rule let H - r_e just under R ride (L' -> infinity); now a square wall rides only while
    its top arc lifts the tip at L' <= 1: H = 0.2 mm with r_e = 0.05 mm gives c = 0.636, L' = 1.21 (jams),
    H = 0.14 mm gives c = 0.745, L' = 0.89 (rides)."""
    g = {"kind": "grating", "shape": "square", "amplitude": 1e-4, "wavelength": 1e-2, "edge_radius": 5e-5}
    refused(write(tmp_path, g), r"surface\.amplitude: .*jams")
    load_scenario(write(tmp_path, dict(g, amplitude=7e-5)))
    assert not surface_checks.square_edge_jams(1e-4, 1e-2, 0.5, 5e-5, R)  # what the old rule accepted


# --------------------------------------------------------------------------- 2. harmonic base under overlays


def test_overlay_keeps_the_sinusoids_checks(tmp_path):
    """A sinusoid the tip cannot follow (R A k^2 = 1.97) stays refused under a bump; so does a coarse hfield."""
    bump = {"kind": "bump", "position": 5e-3, "width": 2e-3, "height": 1e-5}
    s = {"kind": "sinusoid", "amplitude": 1e-4, "wavelength": 1e-3, "defects": [bump]}
    refused(write(tmp_path, s), r"surface\.wavelength: .*cannot follow the troughs")
    s = dict(SINE, wavelength=1e-3, amplitude=1e-5, defects=[bump])
    refused(write(tmp_path, s, contact__model="mujoco", contact__hfield_resolution=2e-4),
            r"surface\.wavelength: .*hfield")


# --------------------------------------------------------------------------- 3, 4. hfield per feature


def test_hfield_resolves_defects_files_and_cutoffs(tmp_path):
    mj = {"contact__model": "mujoco", "contact__hfield_resolution": 1e-4}
    bump = {"kind": "bump", "position": 5e-3, "width": 4e-4, "height": 1e-5}  # 0.4 mm / 8 = 50 um
    refused(write(tmp_path, dict(SINE, defects=[bump]), **mj), r"surface\.defects\[0\]\.width: .*5e-05")
    load_scenario(write(tmp_path, dict(SINE, defects=[bump]), contact__model="mujoco",
                        contact__hfield_resolution=5e-5))
    x = np.arange(-0.01, 0.03, 1e-5)  # 10 um spacing: a feature of 64 x 10 um, / 8 = 80 um
    (tmp_path / "p.csv").write_text("x_m,z_m\n" + "".join(f"{float(a)!r},{float(1e-5 * np.sin(a * 600))!r}\n" for a in x))
    refused(write(tmp_path, {"kind": "profile", "file": "p.csv"}, **mj), r"surface\.file: .*8e-05")
    rnd = {"kind": "random", "rms_height": 2e-6, "hurst": 0.8, "short_cutoff": 1e-4, "long_cutoff": 1e-2}
    refused(write(tmp_path, rnd, **mj), r"surface\.short_cutoff: .*1\.25e-05")
    load_scenario(write(tmp_path, rnd, contact__model="mujoco", contact__hfield_resolution=1.25e-5))


# --------------------------------------------------------------------------- 6. lookup refusal names the feature


def test_lookup_refusal_names_the_feature(tmp_path):
    """A pit narrower than the tip is bridged by a crease of the locus; with a contact force of 1 uN the
    penetration F / k = 3e-13 m leaves the table no room: the refusal names the pit, not surface.kind."""
    pit = {"kind": "pit", "position": 5e-3, "width": 2e-4, "height": 5e-5}
    p = write(tmp_path, dict(SINE, defects=[pit]), controller__replica_force_reference=1e-6,
              operator__force=1e-6)
    e = refused(p, r"lookup error")
    assert e.key == "surface.defects[0].height", e


# --------------------------------------------------------------------------- 8. the travel the platform makes


def test_defect_beyond_the_travel_after_start_time(tmp_path):
    """duration 8 s, start_time 4 s, 5 mm/s: the platform travels 20 mm, not 40 mm (start: time, and
    start: contact, whose start_time is the earliest start)."""
    bump = {"kind": "bump", "position": 30e-3, "width": 1e-3, "height": 1e-5}
    for start in ("time", "contact"):
        p = write(tmp_path, dict(SINE, defects=[bump]), duration=8.0, platform__start_time=4.0,
                  platform__start=start)
        refused(p, r"surface\.defects\[0\]\.position: .*\[0, 0\.02\] m.*start_time")
    load_scenario(write(tmp_path, dict(SINE, defects=[dict(bump, position=15e-3)]), duration=8.0,
                        platform__start_time=4.0))


# --------------------------------------------------------------------------- 9. one file-size owner


def test_one_profile_file_size_limit():
    assert named_files.MAX_SURFACE_FILE_BYTES == surface_input.MAX_FILE_BYTES == 64 * 2**20


# --------------------------------------------------------------------------- 11. keys of other kinds


def test_keys_of_another_kind_are_warned_about_and_dropped(tmp_path):
    """The decision (issue 24): a key of another surface kind is a one-line warning naming its kind, not a
    refusal, and the resolved scenario holds the default instead; defaults and a switched base's keys: no word."""
    import warnings
    from hapamp_sim.config.scenario import KeyOfAnotherKind
    with pytest.warns(KeyOfAnotherKind, match=r"surface\.rms_height: is a key of surface\.kind random.*"
                                              r"surface\.roughness\.rms_height"):
        sc = load_scenario(write(tmp_path, dict(SINE, rms_height=5e-6)))
    assert sc["surface.rms_height"] is None
    with pytest.warns(KeyOfAnotherKind, match=r"surface\.shape: is a key of surface\.kind grating"):
        assert load_scenario(write(tmp_path, dict(SINE, shape="triangle")))["surface.shape"] == "square"
    rnd = {"kind": "random", "rms_height": 2e-6, "hurst": 0.8, "short_cutoff": 1e-4, "long_cutoff": 1e-2}
    with pytest.warns(KeyOfAnotherKind, match=r"surface\.amplitude: .*not of random"):
        load_scenario(write(tmp_path, dict(rnd, amplitude=1e-4)))
    with warnings.catch_warnings():
        warnings.simplefilter("error", KeyOfAnotherKind)
        # a schema default changes nothing (a resolved scenario.yaml records them all)
        load_scenario(write(tmp_path, dict(SINE, length=0.2, shape="square")))
        # switching the kind by an override leaves the file's keys behind: not the user's mistake
        load_scenario(PAPER / "sbc_surface1.yaml", overrides=SHORT + [
            "surface.kind=random", "surface.rms_height=2e-6", "surface.hurst=0.8", "surface.short_cutoff=1e-4",
            "surface.long_cutoff=1e-2"])
    # but a foreign key given as an override, the kind not switched, is
    with pytest.warns(KeyOfAnotherKind, match=r"surface\.rms_height"):
        load_scenario(PAPER / "sbc_surface1.yaml", overrides=SHORT + ["surface.rms_height=5e-6"])


def test_lookup_bound_uses_the_chosen_laws_declared_steady_force():
    """surface_checks.lookup_penetration: F / k with F the law's declared steady force (the SBC's F_op / beta,
    where controller.replica_force_reference does not exist), operator.force only for a law declaring none."""
    from conftest import make_scenario
    from hapamp_sim.dotted import flatten
    sbc = flatten(make_scenario(controller__kind="sbc", operator__force=0.6, controller__force_scale=3.0).data)
    assert "controller.replica_force_reference" not in sbc
    assert surface_checks.lookup_penetration(sbc) == 0.6 / 3.0 / sbc["contact.stiffness"]
    force = flatten(make_scenario(controller__kind="force", operator__force=0.6,
                                  controller__replica_force_reference=0.5).data)
    assert surface_checks.lookup_penetration(force) == 0.5 / force["contact.stiffness"]
    none = dict(sbc, **{"controller.kind": "a law declaring no steady force"})
    assert surface_checks.lookup_penetration(none) == 0.6 / sbc["contact.stiffness"]
