"""The compiled kernel's disk-cache key covers exactly the modules compiled into it.

`jitable` records the module of every function it marks; `simulate.KERNEL_MODULES` is that record as
simulate's own imports leave it, and `fastloop` keys the cache on those sources. So a new block module
imported by the loop is keyed without editing a list, and a module imported later (identify, which keys
its own kernel) does not move the closed loop's key (no recompilation depending on import order).
"""
from __future__ import annotations

import functools
import json
import subprocess
import sys

import pytest

PROBE = """
import json, sys, importlib
for name in sys.argv[1:]:
    importlib.import_module(name)
from hapamp_sim import jit
from hapamp_sim.loop import fastloop, simulate
import hapamp_sim
on_disk = sorted(m for m in sys.modules if m.startswith("hapamp_sim.") and m in jit.JITABLE_MODULES
                 and m != "hapamp_sim.identify")
print(json.dumps({"kernel": list(simulate.KERNEL_MODULES), "fast": list(fastloop.KERNEL_MODULES),
                  "jitable_loaded": on_disk, "digest": fastloop._sources_digest()}))
"""


@functools.lru_cache(maxsize=None)  # a fresh interpreter's answer, the same each time: 4 calls below ask with no args
def _probe(*first):
    out = subprocess.run([sys.executable, "-c", PROBE, *first], capture_output=True, text=True, check=True)
    return json.loads(out.stdout.strip().splitlines()[-1])


def test_every_jitable_module_the_loop_imports_is_keyed():
    p = _probe()
    assert p["kernel"] == p["jitable_loaded"]  # nothing marked jitable is left out, nothing else is in
    assert {"hapamp_sim.blocks.controllers", "hapamp_sim.blocks.observers", "hapamp_sim.blocks.sensors",
            "hapamp_sim.loop.simulate", "hapamp_sim.blocks.contact", "hapamp_sim.blocks.plant"} <= set(p["kernel"])
    assert p["fast"] == p["kernel"] + ["hapamp_sim.jit", "hapamp_sim.loop.fastloop"]


@pytest.mark.parametrize("first", [["hapamp_sim.identify"], ["hapamp_sim.cli", "hapamp_sim.batch"]])
def test_the_key_does_not_depend_on_what_was_imported_first(first):
    assert _probe(*first)["digest"] == _probe()["digest"]


def test_a_constants_only_module_is_keyed_by_saying_so():
    """layout.py has no jitable function; the kernel reads its row order, so it says `compiled_in(__name__)`
    and is keyed like a module with one (editing the row order cannot load a stale kernel)."""
    from hapamp_sim import jit
    from hapamp_sim.loop import layout, simulate
    assert not any(fn.__module__ == layout.__name__ for fn in jit._MARKED)
    assert layout.__name__ in simulate.KERNEL_MODULES and layout.__name__ in _probe()["kernel"]


def test_an_index_naming_a_type_that_no_longer_exists_reads_as_stale(tmp_path, monkeypatch):
    """An update that removes a parameter type (a NamedTuple) leaves an on-disk index numba cannot unpickle
    (it unpickles the keys before comparing the stamp): the kernel must recompile, not raise AttributeError."""
    import pickle

    import numba
    from hapamp_sim.loop import fastloop

    if not fastloop.available():
        pytest.skip("the compiled path is not available")
    cache_file = fastloop._kernel._cache._cache_file
    bad = tmp_path / "kernel.nbi"
    # numba's index: its version, then the pickled (stamp, overloads), here a global that does not exist
    bad.write_bytes(pickle.dumps(numba.__version__) + b"chapamp_sim.loop.simulate\nNoSuchParams\n.")
    with pytest.raises(AttributeError):
        pickle.loads(bad.read_bytes()[len(pickle.dumps(numba.__version__)):])
    monkeypatch.setattr(cache_file, "_index_path", str(bad))
    assert cache_file._load_index() == {}
