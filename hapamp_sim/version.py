"""The package's version (hapamp_sim.__version__) and the versions a run records (summary.json's `versions`,
versions.json): here so that every layer can name them without importing the root package, which is the API
layer (docs/architecture.md, "Layers")."""
from __future__ import annotations

import functools
import platform
from typing import Dict, Optional, Tuple

__version__ = "0.1.0"


def versions() -> Dict[str, Optional[str]]:
    """Versions of the package and its main dependencies (None where not installed).

    A module this process has not imported (matplotlib in a run that draws no figure) is read from its
    installed distribution's metadata rather than imported (~0.3 s); tests/test_overhead.py checks the two
    agree (versions.json of a run with and without figures). Read once per process (the metadata costs
    ~0.1 s: every case of a batch worker would pay it)."""
    return dict(_versions())


@functools.lru_cache(maxsize=1)
def _versions() -> Tuple[Tuple[str, Optional[str]], ...]:
    import sys
    from importlib import metadata

    out: Dict[str, Optional[str]] = {"package": __version__}
    for mod in ("mujoco", "numpy", "scipy", "matplotlib"):
        try:
            out[mod] = str(sys.modules[mod].__version__) if mod in sys.modules else metadata.version(mod)
        except Exception:  # noqa: BLE001 - a missing or broken optional import is reported as None
            out[mod] = None
    out["python"] = platform.python_version()
    return tuple(out.items())
