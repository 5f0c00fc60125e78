"""Plug-in files (config/plugins.py): laws from the user's own file, named by a scenario or --plugin.

- a plug-in law runs on both engines bit for bit like its built-in twin (the position law written again), from
  a scenario's `plugins` and from --plugin, and its run folder reproduces it from the folder alone;
- its keys are keys like any other (the key table, validation with its bounds);
- each way a plug-in can be broken is exit 2, one line naming the file (and line), nothing written;
- a pickled scenario carries the plug-in's content: a process that never saw the file runs it;
- the kernel of an unchanged plug-in loads from disk, an edited one recompiles (slow: two compiles).
"""
from __future__ import annotations

import json
import os
import pickle
import subprocess
import sys
from pathlib import Path
from typing import NamedTuple

import numpy as np
import pytest

from conftest import PAPER
from hapamp_sim.config import plugins

# The position law (5) again, under keys of its own (a plug-in as docs/plugins.md writes one).
LAW = '''\
"""position control (5), as a plug-in"""
from typing import NamedTuple

from hapamp_sim.blocks.declare import Law, Param, Side, law

KP = Param("pkp", "float", None, "1/s^2", "position gain K_p", ge=0.0)
KD = Param("pkd", "float", None, "1/s", "velocity gain K_d", ge=0.0)
CF = Param("pcf", "float", None, "m/(s^2 N)", "force gain C_f", ge=0.0)
FREF = Param("pf_ref", "float", 0.8, "N", "replica force reference F_r^ref", ge=0.0)


class {name}Master(NamedTuple):
    kp: float
    kd: float
    alpha: float


class {name}Replica(NamedTuple):
    cf: float
    f_ref: float


def send(p, s, local, payload):
    payload[0], payload[1], payload[2] = local


def master_decode(p, s, local, remote):
    x, v, f = local
    return {master_expr}


def replica_decode(p, s, local, remote):
    return p.cf * (p.f_ref - local[2])


def _c(d):
    return d["controller"]


law(Law(name="{name}", doc="position control (5), a plug-in", keys=(KP, KD, CF, FREF),
        master=Side({name}Master, lambda d: {name}Master(_c(d)["pkp"], _c(d)["pkd"], _c(d)["position_scale"]),
                    send, master_decode),
        replica=Side({name}Replica, lambda d: {name}Replica(_c(d)["pcf"], _c(d)["pf_ref"]), send, replica_decode),
        steady_force=lambda d: _c(d)["pf_ref"]))
'''
POSITION = "p.kp * (p.alpha * remote[0] - x) + p.kd * (p.alpha * remote[1] - v)"


def law_text(name="plugpos", master_expr=POSITION):
    return LAW.format(name=name, master_expr=master_expr)


def scenario_text(kind="plugpos", plugin="law.py"):
    """position_surface1 switched to the plug-in's kind and keys."""
    text = (PAPER / "position_surface1.yaml").read_text()
    text = text.replace("kind: position", f"kind: {kind}").replace("  kp: 1210.0", "  pkp: 1210.0")
    text = text.replace("  kd: 900.0", "  pkd: 900.0").replace("  cf: 1.0", "  pcf: 1.0")
    text = "\n".join(ln for ln in text.splitlines() if "replica_force_reference" not in ln) + "\n"
    return (f"plugins: [{plugin}]\n" if plugin else "") + text


@pytest.fixture
def fresh():
    """Plug-ins loaded by the test are unloaded after it."""
    before = {p.path for p in plugins._BY_PATH.values()}
    yield
    for path in [p for p in plugins._BY_PATH if p not in before]:
        plugins.unload(path)


@pytest.fixture
def lab(tmp_path, fresh):
    """A folder with the plug-in law.py and the scenario s.yaml naming it."""
    (tmp_path / "law.py").write_text(law_text())
    (tmp_path / "s.yaml").write_text(scenario_text())
    return tmp_path


N_STEPS = 20000  # 0.7 s of the 35 us loop: the approach and the first contact


def _engines():
    from hapamp_sim.loop import fastloop
    return ("reference", "compiled") if fastloop.available() else ("reference",)


def _log(sc, engine):
    from hapamp_sim.loop import engines, simulate
    return engines.run_loop(simulate.prepare(sc).with_loop(n_steps=N_STEPS), engine).log


def test_a_plugin_law_is_its_builtin_twin_bit_for_bit_on_both_engines(lab):
    from hapamp_sim import load_scenario
    sc = load_scenario(lab / "s.yaml")
    builtin = load_scenario(PAPER / "position_surface1.yaml")
    assert sc["controller.kind"] == "plugpos" and sc["plugins"][0]["file"] == str(lab / "law.py")
    for engine in _engines():
        a, b = _log(builtin, engine), _log(sc, engine)
        np.testing.assert_array_equal(a, b)
    assert np.ptp(a[0]) > 0  # the run moved


def test_plugin_keys_are_keys_like_any_other(lab, capsys):
    from hapamp_sim import cli, load_scenario
    from hapamp_sim.errors import ScenarioError
    assert cli.main(["keys", "--plugin", str(lab / "law.py")]) == 0
    table = capsys.readouterr().out
    assert "`controller.pkp`" in table and "plugpos" in table
    with pytest.raises(ScenarioError, match=r"controller\.pkp: .*>= 0"):
        load_scenario(lab / "s.yaml", overrides={"controller.pkp": -1.0})
    with pytest.raises(ScenarioError, match="plugins: plug-ins are named in the scenario file"):
        load_scenario(lab / "s.yaml", overrides=[f"plugins=[{lab / 'law.py'}]"])


def test_plugin_from_the_command_line_and_its_run_folder_reproduces_it(lab, capsys):
    from hapamp_sim import cli
    (lab / "s.yaml").write_text(scenario_text(plugin=None))
    out = lab / "run"
    short = [a for kv in SHORT_ARGS for a in ("--set", kv)]
    assert cli.main(["run", str(lab / "s.yaml"), "--plugin", str(lab / "law.py"), *short,
                     "--figures", "none", "--engine", "reference", "--out", str(out)]) == 0
    assert (out / "plugins" / "law.py").read_text() == law_text()
    import yaml
    sha = plugins.read(str(lab / "law.py"))[1]
    assert yaml.safe_load((out / "scenario.yaml").read_text())["plugins"] == [{"file": "plugins/law.py",
                                                                               "sha256": sha}]
    # the folder alone: the original plug-in gone, the run again from its scenario.yaml
    plugins.unload(lab / "law.py")
    (lab / "law.py").unlink()
    again = lab / "again"
    assert cli.main(["run", str(out / "scenario.yaml"), "--figures", "none", "--engine", "reference",
                     "--out", str(again)]) == 0
    a, b = np.load(out / "signals.npz"), np.load(again / "signals.npz")
    assert all(np.array_equal(a[k], b[k]) for k in a.files if k != "__meta__")
    # a tampered copy is refused by its recorded SHA-256
    capsys.readouterr()
    (out / "plugins" / "law.py").write_text(law_text() + "# edited\n")
    plugins.unload(out / "plugins" / "law.py")
    assert cli.main(["validate", str(out / "scenario.yaml")]) == 2
    assert "but the scenario records" in capsys.readouterr().err


def test_a_pickled_scenario_carries_the_plugin_to_a_process_that_never_saw_it(lab, tmp_path):
    from hapamp_sim import load_scenario
    sc = load_scenario(lab / "s.yaml")
    blob = tmp_path / "sc.pickle"
    blob.write_bytes(pickle.dumps(sc))
    (lab / "law.py").unlink()  # the worker cannot read the path
    code = ("import pickle, sys; sc = pickle.loads(open(sys.argv[1], 'rb').read());"
            "from hapamp_sim.config import plugins; from hapamp_sim.blocks import declare;"
            "(p,) = plugins.loaded(); print(sc['controller.kind'], sc['controller.kind'] in declare.LAWS, "
            "p.path != sys.argv[2])")
    out = subprocess.run([sys.executable, "-c", code, str(blob), str(lab / "law.py")], capture_output=True,
                         text=True)
    assert out.returncode == 0, out.stderr[-2000:]
    assert out.stdout.split() == ["plugpos", "True", "True"]
    with pytest.raises(plugins.PluginError, match="does not match its SHA-256"):
        plugins.ensure([("x.py", "0" * 64, law_text())])


BROKEN = {
    "missing": (None, r"law\.py: no such plug-in file"),
    "syntax": ("def (:\n", r"law\.py:1: syntax error"),
    "import": ("import no_such_module_here\n", r"law\.py:1: an import fails: No module named 'no_such_module_here'"),
    "nothing": ("X = 1\n", r"law\.py: registers no law or channel effect"),
    "builtin clash": (law_text(name="sbc"), r"law\.py:\d+: a law named 'sbc' is already registered \(a built-in\)"),
    "signature": (law_text().replace("def master_decode(p, s, local, remote):", "def master_decode(p, s, local):"),
                  r"law\.py:\d+: law plugpos: master decode must take \(p, s, local, remote\), got "
                  r"master_decode\(p, s, local\)"),
    "no unit": (law_text().replace('"1/s^2", "position gain', '"", "position gain'),
                r"law\.py: law plugpos: key 'pkp' has no unit"),
    "no bound": (law_text().replace('"1/s", "velocity gain K_d", ge=0.0', '"1/s", "velocity gain K_d"'),
                 r"law\.py: law plugpos: key 'pkd' has no bound"),
    "raises": ("raise RuntimeError('boom')\n", r"law\.py:1: RuntimeError while loading: boom"),
}


@pytest.mark.parametrize("case", sorted(BROKEN))
def test_a_broken_plugin_is_one_line_exit_2_and_nothing_is_written(case, tmp_path, fresh, capsys):
    from hapamp_sim import cli
    from hapamp_sim.blocks import declare
    text, message = BROKEN[case]
    if text is not None:
        (tmp_path / "law.py").write_text(text)
    (tmp_path / "s.yaml").write_text(scenario_text())
    laws = dict(declare.LAWS)
    out = tmp_path / "run"
    assert cli.main(["run", str(tmp_path / "s.yaml"), "--out", str(out), "--engine", "reference"]) == 2
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1 and "Traceback" not in err, err
    assert str(tmp_path / "law.py") in err
    import re
    assert re.search(message, err), err
    assert not out.exists() and dict(declare.LAWS) == laws  # nothing written, nothing left registered


def test_two_plugins_of_one_law_name_clash_naming_the_first(tmp_path, fresh, capsys):
    from hapamp_sim import cli
    (tmp_path / "a.py").write_text(law_text())
    (tmp_path / "b.py").write_text(law_text() + "# another file\n")
    (tmp_path / "s.yaml").write_text(scenario_text(plugin="a.py"))
    assert cli.main(["validate", str(tmp_path / "s.yaml"), "--plugin", str(tmp_path / "b.py")]) == 2
    err = capsys.readouterr().err
    assert f"{tmp_path / 'b.py'}:" in err and f"already registered (declared in {tmp_path / 'a.py'})" in err


def test_an_edited_plugin_replaces_its_earlier_version(lab):
    from hapamp_sim import load_scenario
    from hapamp_sim.blocks import declare
    load_scenario(lab / "s.yaml")
    first = declare.LAWS["plugpos"]
    (lab / "law.py").write_text(law_text(master_expr="0.5 * (" + POSITION + ")"))
    load_scenario(lab / "s.yaml")
    assert declare.LAWS["plugpos"] is not first and len([p for p in plugins.loaded() if "plugpos" in p.laws]) == 1


@pytest.mark.skipif(not _engines()[-1] == "compiled", reason="needs the compiled path")
def test_a_step_numba_cannot_compile_names_the_plugin_line(tmp_path, fresh, capsys):
    from hapamp_sim import cli
    text = law_text(name="plugbad", master_expr="p.no_such_gain * x")
    (tmp_path / "law.py").write_text(text)
    (tmp_path / "s.yaml").write_text(scenario_text(kind="plugbad"))
    out = tmp_path / "run"
    assert cli.main(["run", str(tmp_path / "s.yaml"), "--out", str(out), "--set", "duration=7"]) == 2
    err = capsys.readouterr().err
    line = text.splitlines().index("    return p.no_such_gain * x") + 1
    assert err.startswith(f"error: {tmp_path / 'law.py'}:{line}: numba cannot compile it: "), err
    assert "no_such_gain" in err and len(err.strip().splitlines()) == 1 and not out.exists()


def test_a_law_giving_nan_stops_with_the_divergence_line_naming_it(tmp_path, fresh):
    from hapamp_sim import api, load_scenario
    from hapamp_sim.errors import SimulationError
    (tmp_path / "law.py").write_text(law_text(name="plugnan", master_expr="1e308 * 1e308 * (1.0 + x)"))
    (tmp_path / "s.yaml").write_text(scenario_text(kind="plugnan"))
    sc = load_scenario(tmp_path / "s.yaml", overrides={"duration": 7})
    with pytest.raises(SimulationError, match=r"diverged.*\(controller\.kind plugnan, a plug-in law from .*law\.py\)"):
        api.run(sc, engine="reference")


CACHE_PROBE = """
import json, sys
from hapamp_sim import load_scenario
from hapamp_sim.loop import fastloop, simulate
setup = simulate.prepare(load_scenario(sys.argv[1], overrides={"duration": 7}))
fastloop.load(setup)
st = fastloop._kernel.stats
print(json.dumps({"hits": sum(st.cache_hits.values()), "misses": sum(st.cache_misses.values())}))
"""


@pytest.mark.slow
def test_an_unchanged_plugin_loads_its_kernel_from_disk_and_an_edited_one_recompiles(lab, tmp_path):
    """Each probe a fresh process with a private numba cache: (hits, misses) of the closed loop's kernel."""
    pytest.importorskip("numba")
    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path / "numba")}

    def probe():
        out = subprocess.run([sys.executable, "-c", CACHE_PROBE, str(lab / "s.yaml")], capture_output=True,
                             text=True, env=env)
        assert out.returncode == 0, out.stderr[-2000:]
        p = json.loads(out.stdout.strip().splitlines()[-1])
        return p["hits"], p["misses"]

    assert probe() == (0, 1)
    assert probe() == (1, 0)  # unchanged: loaded
    (lab / "law.py").write_text(law_text() + "# edited\n")
    assert probe() == (0, 1)  # edited: compiled again
    assert probe() == (1, 0)
    files = sorted(p.name for p in (tmp_path / "numba").rglob("*.nbi"))
    assert len(files) == 1, files  # one index for this plug-in's every version: an edit replaces its entry


def test_unloading_a_plugin_that_reuses_a_builtin_side_leaves_the_builtins_working(tmp_path, fresh):
    from hapamp_sim.blocks import declare, laws
    (tmp_path / "law.py").write_text(law_text() + (
        "from hapamp_sim.blocks import laws\n"
        "law(Law(name='plugforce', doc='a master of its own, the built-in force-tracking replica', keys=(CF,),\n"
        "        master=Side(plugposMaster, lambda d: plugposMaster(0.0, 0.0, 1.0), send, master_decode),\n"
        "        replica=laws.FORCE_TRACKING_REPLICA))\n"))
    plugins.load(tmp_path / "law.py")
    plugins.unload(tmp_path / "law.py")
    assert "plugforce" not in declare.LAWS
    assert declare.decode.table[laws.ForceTrackingReplica] is laws.force_tracking_decode


# The shortest run the scenario checks accept (conftest.shortest_run_json's values), for batches and --set.
SHORT_ARGS = ("duration=0.4", "platform.velocity=20.0e-3", "platform.start=time", "platform.start_time=0.05",
              "analysis.settle_time=0.0", "surface.wavelength=3.0e-3")
SHORT_SET = ("set: {duration: 0.4, platform.velocity: 20.0e-3, platform.start: time, platform.start_time: 0.05,\n"
             "      analysis.settle_time: 0.0, surface.wavelength: 3.0e-3}\n")


def _sweep_without_the_file(lab):
    """A loaded sweep gridding over the plug-in's key, with the plug-in file then deleted: the workers can only
    have its content."""
    from hapamp_sim.config.sweep import load_sweep
    (lab / "sweep.yaml").write_text("base: s.yaml\n" + SHORT_SET + "grid: {controller.pkp: [1000.0, 1210.0]}\n")
    sw = load_sweep(lab / "sweep.yaml")
    (lab / "law.py").unlink()
    return sw


def _check_batch(res, out):
    import csv
    assert res.exit_code == 0 and [r["status"] for r in res.rows] == ["ok", "ok"], res.rows
    rows = list(csv.DictReader(open(out / "results.csv")))
    assert sorted(float(r["controller.pkp"]) for r in rows) == [1000.0, 1210.0]
    for case in (out / "cases").iterdir():  # each case folder keeps the plug-in and the run's pid is a worker's
        assert (case / "plugins" / "law.py").read_text() == law_text()
        assert json.loads((case / "batch_case.json").read_text())["pid"] != os.getpid()


def test_a_batch_on_two_workers_gets_the_plugins_content_not_its_path(lab):
    from hapamp_sim import batch
    out = lab / "out"
    res = batch.run_batch(_sweep_without_the_file(lab), out, workers=2, engine="reference", progress="none")
    _check_batch(res, out)


def test_a_batch_on_a_loopback_dask_cluster_gets_the_plugins_content(lab):
    pytest.importorskip("distributed", reason="the [dask] extra (dask[distributed]) is not installed")
    from distributed import Client, LocalCluster
    from hapamp_sim import batch
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1", dashboard_address=None,
                      memory_limit=0) as cluster, Client(cluster, set_as_default=False):
        out = lab / "out"
        res = batch.run_batch(_sweep_without_the_file(lab), out, scheduler=cluster.scheduler_address,
                              engine="reference", progress="none")
    _check_batch(res, out)


# --- fuzz: a mangled plug-in is a PluginError (one line naming the file), never another exception ---------------

def _mangle(text, edits):
    lines = text.split("\n")
    for op, i, token in edits:
        j = i % max(1, len(lines))
        if op == 0:
            del lines[j]
        elif op == 1:
            lines[j] = lines[j][: i % (len(lines[j]) + 1)] + token + lines[j][i % (len(lines[j]) + 1):]
        else:
            lines.insert(j, lines[(i * 7) % len(lines)])
    return "\n".join(lines)


FUZZ_TOKENS = ["(", ")", ":", "None", "0", "-1.0", "'x'", "lambda d: None", "p.", "[0]", ",", "law(", "Param(",
               "\x00", "é", "import nope", "raise", "yield", "=", " ", "\t"]


def test_fuzz_a_mangled_plugin_loads_or_is_one_plugin_error(tmp_path, fresh):
    from hypothesis import HealthCheck, given, settings
    from hypothesis import strategies as st
    from hapamp_sim.blocks import declare
    laws_before = dict(declare.LAWS)
    edits = st.lists(st.tuples(st.integers(0, 2), st.integers(0, 10**4), st.sampled_from(FUZZ_TOKENS)),
                     min_size=1, max_size=4)

    @settings(max_examples=int(os.environ.get("HAPAMP_FUZZ_EXAMPLES", "150")), deadline=None, database=None,
              derandomize=not os.environ.get("HAPAMP_FUZZ_RANDOM"),
              suppress_health_check=[HealthCheck.function_scoped_fixture])
    @given(edits=edits)
    def one(edits):
        path = tmp_path / "law.py"
        path.write_text(_mangle(law_text(), edits), encoding="utf-8")
        try:
            plugins.load(path)
        except plugins.PluginError as e:
            assert str(e).startswith(str(path)) and "\n" not in str(e).strip()
        finally:
            plugins.unload(path)
        assert dict(declare.LAWS) == laws_before  # nothing left registered either way

    one()


def test_linear_and_a_stability_map_over_a_plugins_own_keys(lab, capsys):
    """Its linear form derived from its steps (none declared): the built-in twin's model to rounding; a map over
    its keys given with --plugin (the grid keys are read after the plug-in)."""
    from hapamp_sim import cli, linear, load_scenario
    a = linear.build(load_scenario(lab / "s.yaml"))
    b = linear.build(load_scenario(PAPER / "position_surface1.yaml"))
    assert a.state_names == b.state_names
    for m in ("A", "B", "C", "D"):
        np.testing.assert_allclose(getattr(a, m), getattr(b, m), rtol=0, atol=1e-8 * np.abs(getattr(b, m)).max())
    (lab / "s.yaml").write_text(scenario_text(plugin=None))
    out = lab / "map"
    assert cli.main(["stability", str(lab / "s.yaml"), "--plugin", str(lab / "law.py"), "--grid",
                     "controller.pkp=1000:1500:2", "--grid", "controller.pkd=500:900:2", "--out", str(out)]) == 0
    assert (out / "stability.csv").is_file()


@pytest.mark.parametrize("expr, value", [("1e308 * 1e308 * (1.0 + x)", "inf"), ("math.nan * (1.0 + x)", "nan")])
def test_a_non_finite_reference_stops_the_run_at_once_on_both_engines(tmp_path, fresh, expr, value):
    """Before the current's clip hides it (an alternating +-inf would otherwise run on at the current limit)."""
    from hapamp_sim import load_scenario
    from hapamp_sim.errors import SimulationDiverged
    from hapamp_sim.loop import engines, simulate
    name = f"plugnf_{value}"
    (tmp_path / "law.py").write_text("import math\n" + law_text(name=name, master_expr=expr))
    (tmp_path / "s.yaml").write_text(scenario_text(kind=name))
    sc = load_scenario(tmp_path / "s.yaml", overrides={"duration": 7})
    for engine in _engines():
        with pytest.raises(SimulationDiverged, match=r"diverged at t = 0\.000000 s: xdd_m_ref \(master acceleration "
                                                     rf"reference, m/s\^2\) = {value} "
                                                     r"\(before the platform start: in the approach\) "
                                                     rf"\(controller\.kind {name}, a "
                                                     "plug-in law from "):
            engines.run_loop(simulate.prepare(sc), engine)


def test_a_step_that_raises_on_the_reference_engine_is_one_line_at_its_line(tmp_path, fresh, capsys):
    from hapamp_sim import cli
    text = law_text(name="plugraise", master_expr="p.no_such_gain * x")
    (tmp_path / "law.py").write_text(text)
    (tmp_path / "s.yaml").write_text(scenario_text(kind="plugraise"))
    out = tmp_path / "run"
    assert cli.main(["run", str(tmp_path / "s.yaml"), "--out", str(out), "--set", "duration=7",
                     "--engine", "reference"]) == 2
    err = capsys.readouterr().err
    line = text.splitlines().index("    return p.no_such_gain * x") + 1
    assert err.startswith(f"error: {tmp_path / 'law.py'}:{line}: AttributeError in a step (reference engine): "), err
    assert len(err.strip().splitlines()) == 1 and not out.exists()


def test_a_scenario_using_a_loaded_plugins_law_names_the_plugin(lab, tmp_path):
    """Loaded in this process by another scenario (or plugins.load), a plug-in's law is usable by a scenario that
    does not name it; the resolved scenario names it then, so that its run folder keeps it."""
    from hapamp_sim import load_scenario
    plugins.load(lab / "law.py")
    (tmp_path / "bare.yaml").write_text(scenario_text(plugin=None))
    sc = load_scenario(tmp_path / "bare.yaml")
    assert [it["file"] for it in sc["plugins"]] == [str(lab / "law.py")]
    (lab / "twin.py").write_text(law_text())  # the same content in two files: both named
    (tmp_path / "two.yaml").write_text(scenario_text(plugin=None).replace(
        "name:", f"plugins: [{lab / 'law.py'}, {lab / 'twin.py'}]\nname:", 1))
    assert len(load_scenario(tmp_path / "two.yaml")["plugins"]) == 2


def test_a_derived_linear_form_is_listed_among_the_models_approximations(lab):
    from hapamp_sim import linear, load_scenario
    approx = linear.build(load_scenario(lab / "s.yaml")).approximations
    assert sum("derived from its steps" in a for a in approx) == 2  # both sides
    assert not any("derived" in a for a in linear.build(load_scenario(PAPER / "sbc_surface1.yaml")).approximations)


# --- declarations: what registration refuses (blocks/declare.py), as a plug-in would meet it -------------------

def _decl_law(**change):
    from hapamp_sim.blocks import declare
    master = declare.Side(TwinM, lambda d: TwinM(1.0), _enc, _dec)
    replica = declare.Side(TwinR, lambda d: TwinR(1.0), _enc, _dec)
    side_change = {k[2:]: v for k, v in change.items() if k.startswith("m_")}
    law_change = {"name": "decl_probe", **{k: v for k, v in change.items() if not k.startswith("m_")}}
    return declare.Law(doc="a probe", master=master._replace(**side_change), replica=replica, **law_change)


class TwinM(NamedTuple):
    g: float


class TwinR(NamedTuple):
    g: float


class NotNamed(tuple):
    pass


def _enc(p, s, local, payload):
    payload[0] = local[0]


def _dec(p, s, local, remote):
    return p.g * local[0]


DECLARATIONS = {
    "name not an identifier": ({"name": "not a name"}, "law name 'not a name' is not an identifier"),
    "name not a string": ({"name": 3}, "law name 3 is not an identifier"),
    "type a dict": ({"m_type": dict}, "master type must be a NamedTuple class"),
    "type a plain tuple": ({"m_type": NotNamed}, "master type must be a NamedTuple class"),
    "state_size negative": ({"m_state_size": -1}, "master state_size must be an integer >= 0"),
    "state_size fractional": ({"m_state_size": 1.5}, "master state_size must be an integer >= 0"),
    "scales' signature": ({"scales": lambda d, e: None}, r"law decl_probe: scales must take \(d\)"),
    "steady_force not a function": ({"steady_force": 0.8}, "steady_force must be a function"),
    "make's signature": ({"m_make": lambda: None}, r"master make must take \(d\)"),
    "linear's signature": ({"m_linear": lambda p, q: None}, r"master linear must take \(p\)"),
}


@pytest.mark.parametrize("case", sorted(DECLARATIONS))
def test_a_declaration_is_refused_naming_what_is_wrong(case):
    from hapamp_sim.blocks import declare
    change, message = DECLARATIONS[case]
    before = dict(declare.LAWS)
    with pytest.raises(declare.DeclarationError, match=message):
        declare.law(_decl_law(**change))
    assert dict(declare.LAWS) == before


def test_an_effect_name_must_be_an_identifier_and_a_builtin_step_is_left_to_numba():
    from hapamp_sim.blocks import declare
    ef = declare.Effect(name="a-b", doc="x", type=TwinR, make=lambda item, d: TwinR(1.0),
                        transmit=lambda e, s, k, buf: None, state_size=lambda e, n: 0)
    with pytest.raises(declare.DeclarationError, match="effect name 'a-b' is not an identifier"):
        declare.effect(ef)
    # a callable without a signature to read (a C builtin) is not refused here: numba judges it at compile time
    lw = declare.law(_decl_law(m_encode=max))
    try:
        assert declare.LAWS["decl_probe"] is lw
    finally:
        declare.unregister("decl_probe")


def test_the_origin_of_a_declaration_from_a_module_without_a_file_is_its_name(monkeypatch):
    import types
    from hapamp_sim.blocks import declare
    monkeypatch.setitem(sys.modules, "fileless_probe", types.ModuleType("fileless_probe"))

    def dec(p, s, local, remote):
        return 0.0
    dec.__module__ = "fileless_probe"
    assert declare.origin(_decl_law(m_decode=dec)._replace(master=_decl_law().master._replace(decode=dec))) \
        == "fileless_probe"
    assert declare.origin(declare.LAWS["sbc"]) is None
