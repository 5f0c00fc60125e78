"""The registry of surface kinds: its storage and what the schema and the scenario ask of it.

A kind is registered with `@kind(name, requires=..., doc=...)` on its lowering, a function from the resolved
nested scenario to a `Surface` (surface_description); the built-in kinds are registered by
surface_kinds.py, a kind of one's own by its module (tests/test_surface_owner.py does it). The schema's
`surface.kind` choices (`KIND_NAMES`, a live view) and its "required" marks (`required_by_every_kind`) come
from here, and the scenario asks `missing_keys(kind, given)`.
"""
from __future__ import annotations

from collections.abc import Sequence
from typing import Callable, Dict, Mapping, NamedTuple, Tuple

from .surface_description import Surface


class Kind(NamedTuple):
    """A registered kind: name, the scenario keys it requires, its lowering d -> SurfaceParams, a doc line."""

    name: str
    requires: Tuple[str, ...]
    lower: Callable[[Mapping], Surface]
    doc: str


#: name -> Kind, in registration order (the schema's choices order).
KINDS: Dict[str, Kind] = {}


def kind(name: str, requires: Tuple[str, ...] = (), doc: str = ""):
    """Decorator registering `lower(d) -> Surface` as surface kind `name`.

    d is the resolved nested scenario (d["surface"] its section). requires: dotted keys the
    scenario must give for this kind (a key every kind requires is marked required in the schema).
    """
    def register(lower):
        if name in KINDS:
            raise ValueError(f"surface kind {name!r} is already registered")
        KINDS[name] = Kind(name, tuple(requires), lower, doc)
        return lower
    return register


def unregister(name: str) -> None:
    """Remove a kind (tests that add a toy kind)."""
    del KINDS[name]


class _KindNames(Sequence):
    """The registered kind names, read live (schema's `surface.kind` choices)."""

    def __getitem__(self, i):
        return tuple(KINDS)[i]

    def __len__(self):
        return len(KINDS)

    def __repr__(self):
        return repr(tuple(KINDS))


KIND_NAMES = _KindNames()


def required_by_every_kind(path: str) -> bool:
    """True when every registered kind requires the dotted key (the schema marks it required)."""
    return bool(KINDS) and all(path in k.requires for k in KINDS.values())


def missing_keys(kind_name: str, given) -> Tuple[str, ...]:
    """The keys kind_name requires that `given` (a container of dotted keys) lacks."""
    return tuple(p for p in KINDS[kind_name].requires if p not in given)
