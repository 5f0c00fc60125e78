"""hapamp-sim: a MuJoCo testbed for surface-texture amplification by bilateral control.

Python API (the CLI is a thin layer over it)::

    import hapamp_sim as hs
    sc = hs.load_scenario("scenarios/paper/sbc_surface1.yaml", overrides={"duration": 8})
    res = hs.run(sc)                 # in memory; hs.run(sc, out="runs/x") also writes a run folder
    res.summary["position_scale_realized"]
    res.signals["x_m"]
"""
from .version import __version__
from .config.scenario import Scenario, load_scenario  # noqa: E402  (light: PyYAML and the schema only)

__all__ = ["Scenario", "load_scenario", "run", "RunResult", "__version__"]


def __getattr__(name):
    # run/RunResult import MuJoCo; load them on first use so `hapamp validate` stays light.
    if name in ("run", "RunResult"):
        from . import api
        return getattr(api, name)
    raise AttributeError(f"module 'hapamp_sim' has no attribute {name!r}")
