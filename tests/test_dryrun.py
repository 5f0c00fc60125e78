"""Dry runs and expansion at well under 1 ms a case (issue 27), with every case id and every resolved scenario as
before: a case id is the SHA-256 of the resolved YAML and the resume key of existing batch folders, so the fast
`resolved_yaml` (its layout remembered per set of keys) is checked against the version that built every line
afresh, kept here as the reference; `dotted.nest` (one compiled dict display per set of keys) against the step by
step nest. A sweep's case count comes from its shape: a sweep above `sweep.MAX_CASES` is refused before any case
is resolved, exit 2, one line naming the count and the cap."""
from __future__ import annotations

import hashlib
import random
import shutil
import subprocess
import sys
import warnings
from typing import Any, List, Mapping

import pytest
import yaml

from conftest import PAPER, REPO
from hapamp_sim import cli
from hapamp_sim.config import plugins, sweep
from hapamp_sim.config.scenario import Scenario, YamlDumper, load_scenario, yaml_load
from hapamp_sim.config.schema import KEY_BY_PATH
from hapamp_sim.dotted import _nest_slow, nest
from hapamp_sim.errors import ScenarioError

BASE = PAPER / "sbc_surface1.yaml"


# --------------------------------------------------------------------------- the reference: the text as it was
# resolved_yaml and its helpers as on the base commit (2b71eba): every line built afresh, PyYAML's dump for each
# string and None, the step by step nest.

def reference_yaml(values: Mapping[str, Any], derived: frozenset) -> str:
    lines = ["# hapamp-sim scenario, fully resolved: every default and derived (auto) value is written out.",
             "# Units are SI (see scenarios/README.md)."]
    width = max(len(p.rsplit(".", 1)[-1]) for p in values) + 2

    def line(indent: str, path: str) -> List[str]:
        key = KEY_BY_PATH[path]
        leaf = path.rsplit(".", 1)[-1]
        value = values[path]
        notes = [key.unit] if key.unit else []
        if path in derived:
            notes.append(f"auto: {key.auto}")
        comment = f"  # {'; '.join(notes)}" if notes else ""
        if key.type == "list":
            if not value:
                return [f"{indent}{(leaf + ':').ljust(width)} []{comment}"]
            return [f"{indent}{leaf}:{comment}"] + [f"{indent}  - {_reference_item(item)}" for item in value]
        return [f"{indent}{(leaf + ':').ljust(width)} {_reference_scalar(value)}{comment}"]

    def emit(node: Mapping[str, Any], indent: str) -> None:
        for name, sub in node.items():
            if isinstance(sub, dict):
                lines.append(f"{indent}{name}:")
                emit(sub, indent + "  ")
            else:
                lines.extend(line(indent, sub))

    emit(_nest_slow({p: p for p in values}), "")
    return "\n".join(lines) + "\n"


def _reference_item(item: Mapping[str, Any]) -> str:
    import json
    import re
    parts = []
    for k, v in item.items():
        if isinstance(v, str) and not re.fullmatch(r"[A-Za-z_][A-Za-z0-9_.-]*", v):
            text = json.dumps(v)
        else:
            text = _reference_scalar(v)
        parts.append(f"{k}: {text}")
    return "{" + ", ".join(parts) + "}"


def _reference_scalar(value: Any) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        text = repr(value)
        assert yaml_load(text) == value
        return text
    text = yaml.dump(value, Dumper=YamlDumper, width=float("inf"), allow_unicode=True)
    text = text[:-len("\n...\n")] if text.endswith("\n...\n") else text.rstrip("\n")
    if "\n" in text:
        text = yaml.dump(value, Dumper=YamlDumper, width=float("inf"), allow_unicode=True,
                         default_style='"').rstrip("\n")
    return text


def reference_id(sc: Scenario) -> str:
    return hashlib.sha256(reference_yaml(sc._values, sc._derived).encode("utf-8")).hexdigest()[:sweep.ID_LENGTH]


def assert_as_before(sc: Scenario) -> None:
    text = sc.to_yaml()
    assert text == reference_yaml(sc._values, sc._derived)
    assert sweep.case_id(sc) == reference_id(sc)
    assert load_scenario_text(text) == sc  # and it still loads back to the same values


def load_scenario_text(text: str) -> Scenario:
    return Scenario.from_dict(yaml_load(text))


# --------------------------------------------------------------------------- ids and scenarios unchanged

SWEEPS = sorted((REPO / "scenarios" / "sweeps").glob("*.yaml"))


@pytest.mark.parametrize("path", SWEEPS, ids=[p.stem for p in SWEEPS])
def test_the_shipped_sweeps_keep_their_case_ids(path):
    for c in sweep.iter_cases(sweep.load_sweep(path)):
        assert c.valid, c.error
        assert c.id == reference_id(c.scenario)
        assert c.scenario.to_yaml() == reference_yaml(c.scenario._values, c.scenario._derived)


@pytest.fixture
def fresh():
    """Plug-ins loaded by the test are unloaded after it."""
    before = set(plugins._BY_PATH)
    yield
    for path in [p for p in plugins._BY_PATH if p not in before]:
        plugins.unload(path)


def test_every_shipped_scenario_writes_the_same_yaml(fresh):
    files = [p for p in sorted((REPO / "scenarios").rglob("*.yaml")) if "sweeps" not in p.parts]
    files += sorted((REPO / "examples" / "plugins").glob("*.yaml"))
    assert len(files) >= 16
    for p in files:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            assert_as_before(load_scenario(p))


def test_odd_values_write_the_same_yaml():
    """Strings that need quoting or escaping, unicode, list items with strings, every auto key given: the
    remembered texts and layouts are the reference's."""
    base = load_scenario(BASE)
    odd = [{"description": "a: b # not a comment"}, {"description": "two\nlines"}, {"description": "ünïcödé ✓"},
           {"description": "yes"}, {"description": "null"}, {"description": "1e-3"}, {"description": ""},
           {"name": "x" * 2000},
           {"surface.defects": [{"kind": "bump", "position": 0.04, "width": 0.002, "height": 2e-5}]},
           {"contact.solref_timeconst": 1e-4, "surface.seed": 3, "replica.model_gravity_force": -0.0},
           {"seed": 7, "timestep": 1.75e-05, "control_period": 3.5e-05}]
    for ov in odd:
        sc = base.with_overrides(ov)
        assert_as_before(sc)
        assert_as_before(sc.with_overrides({}))  # the layout remembered, the same text again


def test_a_plugin_reloaded_with_another_unit_changes_the_comment(tmp_path, fresh):
    """A plug-in's keys rebuild the schema's Keys (schema.refresh): the layout is not reused across them."""
    src = REPO / "examples" / "plugins"
    shutil.copy(src / "integral_force.yaml", tmp_path / "s.yaml")
    law = (src / "integral_force.py").read_text()
    assert '"m/(s^3 N)"' in law
    (tmp_path / "integral_force.py").write_text(law)
    first = load_scenario(tmp_path / "s.yaml").to_yaml()
    assert "# m/(s^3 N)" in first
    (tmp_path / "integral_force.py").write_text(law.replace('"m/(s^3 N)"', '"m/(s^3 N) edited"'))
    sc = load_scenario(tmp_path / "s.yaml")
    assert "# m/(s^3 N) edited" in sc.to_yaml()
    assert_as_before(sc)


def _same(a, b) -> bool:
    """Equal and in the same key order at every level; leaves identical."""
    if isinstance(a, dict):
        return isinstance(b, dict) and list(a) == list(b) and all(_same(a[k], b[k]) for k in a)
    return a is b


def test_nest_is_the_step_by_step_nest():
    sc = load_scenario(BASE)
    assert _same(nest(sc.flat), _nest_slow(sc.flat))
    assert _same(nest(sc._values), _nest_slow(sc._values))
    rng = random.Random(27)
    parts = ["a", "b", "c", "d"]
    for _ in range(3000):
        flat = {}
        for _ in range(rng.randint(0, 6)):
            flat[".".join(rng.choice(parts) for _ in range(rng.randint(1, 3)))] = rng.random()
        try:
            want, werr = _nest_slow(flat), None
        except Exception as e:  # noqa: BLE001 - a key that is also a section: the same error either way
            want, werr = None, type(e)
        try:
            got, gerr = nest(flat), None
        except Exception as e:  # noqa: BLE001
            got, gerr = None, type(e)
        assert gerr is werr and (werr is not None or _same(got, want)), flat
    assert nest({"a.b": {"x": 1}, "a.b.c": 2}) == {"a": {"b": {"x": 1, "c": 2}}}  # as _nest_slow: into the dict
    quoted = {"k'\"\\": 1, "s.\n": 2, "u.\u00fc": 3}  # keys written into the compiled display: repr'd
    assert _same(nest(quoted), _nest_slow(quoted))
    with pytest.raises(TypeError):
        nest({1: 2})
    fresh = nest(sc.flat)
    fresh["controller"]["kp"] = -1.0
    assert nest(sc.flat)["controller"]["kp"] == 1500.0  # new dicts every call


# --------------------------------------------------------------------------- the count and the cap

def write_sweep(tmp_path, body: str, name="sweep.yaml"):
    p = tmp_path / name
    p.write_text(f"base: {BASE}\n" + body)
    return p


def axis(key: str, v0: float, n: int) -> str:
    return f"  {key}: [{', '.join(repr(v0 * (1 + i / 1000)) for i in range(n))}]\n"


HUGE = "grid:\n" + axis("controller.kp", 1500.0, 100) + axis("controller.kd", 1000.0, 100) + \
    axis("controller.cf", 1.0, 100) + axis("observer.dob_cutoff", 300.0, 100)


@pytest.fixture
def no_resolving(monkeypatch):
    def refuse(*_):
        raise AssertionError("a case was resolved")
    monkeypatch.setattr(sweep, "_resolve", refuse)


def test_a_sweeps_count_comes_from_its_shape_without_resolving(tmp_path, no_resolving):
    body = ("grid:\n" + axis("controller.kp", 1500.0, 7) + "  controller: [{kd: 900, cf: 1}, {kd: 1000, cf: 2}]\n"
            "  seed: [1, 2, 3]\ncases:\n  - {duration: 12}\n  - {}\n")
    assert sweep.load_sweep(write_sweep(tmp_path, body)).n_cases == 7 * 2 * 3 + 2  # paired values: one axis
    assert sweep.load_sweep(write_sweep(tmp_path, "cases:\n  - {duration: 12}\n  - {duration: 13}\n")).n_cases == 2
    assert sweep.load_sweep(write_sweep(tmp_path, "set: {duration: 12}\n")).n_cases == 1
    assert sweep.load_sweep(write_sweep(tmp_path, HUGE.replace("  observer", "#"))).n_cases == 10**6  # at the cap


def test_a_sweep_above_the_cap_is_refused_naming_the_count_and_the_cap(tmp_path, no_resolving, monkeypatch):
    with pytest.raises(ScenarioError) as e:
        sweep.load_sweep(write_sweep(tmp_path, HUGE + "cases:\n  - {duration: 12}\n"))
    assert e.value.key == "grid"
    assert str(e.value).endswith("grid: 100000001 cases (a 100 x 100 x 100 x 100 grid and 1 entry in cases), more "
                                 "than the most a sweep may have (1000000 cases); split it into smaller sweeps")
    monkeypatch.setattr(sweep, "MAX_CASES", 6)
    assert sweep.load_sweep(write_sweep(tmp_path, "grid: {seed: [1]}\ncases: [{}, {}, {}, {}, {}]\n")).n_cases == 6
    with pytest.raises(ScenarioError, match=r"cases: 7 cases \(7 entries in cases\), more than the most a sweep "
                                            r"may have \(6 cases\)"):
        sweep.load_sweep(write_sweep(tmp_path, "cases: [{}, {}, {}, {}, {}, {}, {}]\n"))


def test_the_cli_refuses_a_sweep_above_the_cap_in_one_line(tmp_path, capsys):
    p = write_sweep(tmp_path, HUGE)
    assert cli.main(["batch", str(p), "--dry-run"]) == 2
    out, err = capsys.readouterr()
    assert out == ""
    assert err.splitlines() == [f"error: {p}: grid: 100000000 cases (a 100 x 100 x 100 x 100 grid), more than the "
                                "most a sweep may have (1000000 cases); split it into smaller sweeps"]
    assert cli.main(["batch", str(p), "--out", str(tmp_path / "out")]) == 2
    assert not (tmp_path / "out").exists()


def test_the_cap_holds_in_a_fresh_process(tmp_path):
    """`hapamp batch` of a 10^8-case grid: exit 2, one line, at once (the time is the benchmark's)."""
    p = write_sweep(tmp_path, HUGE)
    proc = subprocess.run([sys.executable, "-m", "hapamp_sim.cli", "batch", str(p), "--dry-run"], cwd=REPO,
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 2 and proc.stdout == ""
    assert len(proc.stderr.splitlines()) == 1 and "100000000 cases" in proc.stderr and "1000000 cases" in proc.stderr


def test_the_cross_checks_lower_the_surface_once(monkeypatch):
    """surface_checks.lowering_once: the checks of one cross_checks call share one lowering of f; outside it,
    or for another mapping, every call lowers afresh."""
    from hapamp_sim.blocks import surface_checks
    from hapamp_sim.config.cross_checks import cross_checks
    f = dict(load_scenario(BASE).flat)
    calls = []
    real = surface_checks.params
    monkeypatch.setattr(surface_checks, "params", lambda d: calls.append(1) or real(d))

    def err(key, msg):
        return ScenarioError(None, key, msg)
    cross_checks(f, err)
    assert len(calls) == 1  # check_profile, check_sampling, check_lookup: one lowering
    assert getattr(surface_checks._ONCE, "slot", None) is None
    calls.clear()
    surface_checks.check_profile(f, err)
    surface_checks.check_sampling(f, err)
    assert len(calls) == 2
    calls.clear()
    with surface_checks.lowering_once(f):
        g = dict(f, **{"surface.wavelength": 5e-3})
        assert surface_checks.lowered(g) == real(nest(g)) != surface_checks.lowered(f) == real(nest(f))
        assert surface_checks.lowered(f) is surface_checks.lowered(f)
    assert len(calls) == 2  # g once, f once
    bad = dict(f, duration=0.1)
    with pytest.raises(ScenarioError, match="duration"):
        cross_checks(bad, err)
    assert getattr(surface_checks._ONCE, "slot", None) is None
