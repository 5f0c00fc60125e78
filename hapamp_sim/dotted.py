"""Dotted keys and nested mappings: the one nest / flatten pair (a scenario's flat values, a summary's CSV
columns). Core layer (docs/architecture.md, "Layers"): the blocks lower flat scenario values, the config
builds Scenario.data, results and linear flatten summaries and scenarios; all use these two."""
from __future__ import annotations

from collections.abc import Mapping
from typing import Any, Dict


def nest(flat: Mapping) -> Dict[str, Any]:
    """{dotted: v} -> nested dict at every dot (surface.roughness.seed is d["surface"]["roughness"]["seed"],
    as Scenario.data), top-level keys first, then the sections in the order their first key comes."""
    out: Dict[str, Any] = {}
    for path, v in flat.items():
        if "." not in path:
            out[path] = v
    for path, v in flat.items():
        if "." in path:
            *parents, leaf = path.split(".")
            node = out
            for part in parents:
                node = node.setdefault(part, {})
            node[leaf] = v
    return out


def flatten(nested: Mapping, sep: str = ".", prefix: str = "") -> Dict[str, Any]:
    """Nested dict -> flat ``{"a.b.c": leaf}`` in insertion order (for CSV rows)."""
    out: Dict[str, Any] = {}
    for k, v in nested.items():
        key = f"{prefix}{sep}{k}" if prefix else str(k)
        if isinstance(v, Mapping):
            out.update(flatten(v, sep, key))
        else:
            out[key] = v
    return out
