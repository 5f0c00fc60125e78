"""The resolved scenario written back as YAML (`Scenario.to_yaml`): one line a key, floats exact, a list key's
items as one flow mapping each; `YamlLoader` reads every scalar back to the same value.
"""
from __future__ import annotations

import json
import re
from functools import lru_cache
from typing import Any, List, Mapping

import yaml

from ..dotted import nest
from .schema import KEY_BY_PATH
from .yamlio import YamlDumper, yaml_load


def resolved_yaml(values: Mapping[str, Any], derived: frozenset) -> str:
    """The resolved values (every key, schema order) as YAML: every key written, floats exact, comments giving
    units and marking the derived (auto) keys `derived` (Scenario.to_yaml)."""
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
        if key.type == "list":  # one flow mapping per item, every field written
            if not value:
                return [f"{indent}{(leaf + ':').ljust(width)} []{comment}"]
            return [f"{indent}{leaf}:{comment}"] + [f"{indent}  - {_flow_item(item)}" for item in value]
        return [f"{indent}{(leaf + ':').ljust(width)} {_scalar(value)}{comment}"]

    def emit(node: Mapping[str, Any], indent: str) -> None:
        for name, sub in node.items():
            if isinstance(sub, dict):  # a section or a sub-section (surface.roughness)
                lines.append(f"{indent}{name}:")
                emit(sub, indent + "  ")
            else:
                lines.extend(line(indent, sub))

    emit(nest({p: p for p in values}), "")
    return "\n".join(lines) + "\n"


_PLAIN = re.compile(r"[A-Za-z_][A-Za-z0-9_.-]*")


def _flow_item(item: Mapping[str, Any]) -> str:
    """One item of a list key as a YAML flow mapping on one line ({amplitude: 1e-05, wavelength: 0.005})."""
    parts = []
    for k, v in item.items():
        if isinstance(v, str) and not _PLAIN.fullmatch(v):  # quoted: flow context reserves , [ ] { } :
            text = json.dumps(v)  # a JSON string is a YAML double-quoted scalar
        else:
            text = _scalar(v)
        parts.append(f"{k}: {text}")
    return "{" + ", ".join(parts) + "}"


@lru_cache(maxsize=4096)
def _read_float_text(text: str) -> Any:
    """yaml_load of a float's repr, remembered: to_yaml guards every float it writes, and a sweep writes the
    same few hundred texts once per case (case_id: a YAML parse per float, ~15 ms a case)."""
    return yaml_load(text)


def _scalar(value: Any) -> str:
    """One scalar as a single YAML line that YamlLoader reads back to the same value."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        text = repr(value)  # shortest repr round-trips exactly; YamlLoader reads 1e-07 as a float
        if _read_float_text(text) != value:  # pragma: no cover - guards the resolver
            raise AssertionError(f"float {value!r} does not round-trip through YAML")
        return text
    text = yaml.dump(value, Dumper=YamlDumper, width=float("inf"), allow_unicode=True)
    text = text[:-len("\n...\n")] if text.endswith("\n...\n") else text.rstrip("\n")
    if "\n" in text:  # multi-line plain or single-quoted strings: force one escaped line
        text = yaml.dump(value, Dumper=YamlDumper, width=float("inf"), allow_unicode=True,
                         default_style='"').rstrip("\n")
    return text
