"""Layers without cycles (issue 24; docs/architecture.md, "Layers"): an AST scan of every import of hapamp_sim.

- no import cycle among the package's modules (lazy imports inside functions count);
- every module belongs to one layer, and imports only from its own layer or a layer below;
- no underscore name of a module is used outside that module's package (imported by name, or read as an
  attribute of the imported module).
"""
from __future__ import annotations

import ast

from package_scan import edges, modules

#: The layers, lowest first: a module imports only from its own layer or one below. A module belongs to the
#: layer of the longest entry that is its name or a package above it.
LAYERS = (
    ("core", ("hapamp_sim.errors", "hapamp_sim.version", "hapamp_sim.shared", "hapamp_sim.interrupts",
              "hapamp_sim.exits", "hapamp_sim.dotted", "hapamp_sim.jit", "hapamp_sim.mjlog", "hapamp_sim.morphology",
              "hapamp_sim.frf.design")),
    ("blocks", ("hapamp_sim.blocks",)),
    ("loop", ("hapamp_sim.loop",)),
    ("config", ("hapamp_sim.config",)),
    ("linear", ("hapamp_sim.linear",)),
    ("results", ("hapamp_sim.results",)),
    ("api", ("hapamp_sim", "hapamp_sim.api", "hapamp_sim.linear.outputs", "hapamp_sim.linear.agreement",
             "hapamp_sim.frf", "hapamp_sim.render", "hapamp_sim.perceive")),
    ("commands", ("hapamp_sim.__main__", "hapamp_sim.cli", "hapamp_sim.batch", "hapamp_sim.linear.stability",
                  "hapamp_sim.identify", "hapamp_sim.view", "hapamp_sim.learn")),
)

#: Edges allowed although they break the rules above: (importer, imported). Empty since issue 24 (the surface
#: split by job), and to stay empty.
ALLOWED = frozenset()

RANK = {layer: i for i, (layer, _) in enumerate(LAYERS)}
ENTRIES = {entry: layer for layer, entries in LAYERS for entry in entries}
SCAN = list(modules())
KNOWN = {name for name, _, _ in SCAN}


def layer_of(module: str) -> str:
    parts = module.split(".")
    for i in range(len(parts), 0, -1):
        if ".".join(parts[:i]) in ENTRIES:
            return ENTRIES[".".join(parts[:i])]
    raise AssertionError(f"{module}: in no layer of tests/test_layers.py LAYERS")


def graph():
    """{module: {imported module: first line}} over the package's modules."""
    out = {}
    for name, path, tree in SCAN:
        out[name] = {}
        for target, line, _ in edges(name, path, tree, KNOWN):
            if target != name and (name, target) not in ALLOWED:
                out[name].setdefault(target, line)
    return out


def cycles(g):
    """The strongly connected components of more than one module (or a module importing itself), each as one
    cycle through it, written a -> b -> ... -> a."""
    index, low, stack, on, found = {}, {}, [], set(), []
    counter = [0]

    def visit(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in sorted(g[v]):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = set()
            while True:
                w = stack.pop()
                on.discard(w)
                comp.add(w)
                if w == v:
                    break
            if len(comp) > 1:
                found.append(comp)

    for v in sorted(g):
        if v not in index:
            visit(v)
    described = []
    for comp in found:
        start = min(comp)
        path, seen = [start], {start}
        # walk inside the component until back at the start (breadth-first: a shortest cycle)
        frontier, parent = [start], {}
        while frontier:
            nxt = []
            for v in frontier:
                for w in sorted(g[v]):
                    if w == start:
                        chain = [v]
                        while chain[-1] != start:
                            chain.append(parent[chain[-1]])
                        path = chain[::-1] + [start]
                        frontier, nxt = [], []
                        break
                    if w in comp and w not in seen:
                        seen.add(w)
                        parent[w] = v
                        nxt.append(w)
                else:
                    continue
                break
            frontier = nxt
        described.append(" -> ".join(path) + f"  ({len(comp)} modules: {', '.join(sorted(comp))})")
    return described


def test_every_module_is_in_a_layer():
    assert {"hapamp_sim", "hapamp_sim.blocks.surface", "hapamp_sim.cli", "hapamp_sim.loop.simulate"} <= KNOWN
    for name in KNOWN:
        layer_of(name)


def test_no_import_cycles():
    found = cycles(graph())
    assert found == [], "import cycles:\n" + "\n".join(found)


def test_the_cycle_finder_reports_a_cycle():
    g = {"a": {"b": 1}, "b": {"c": 1}, "c": {"a": 1, "d": 1}, "d": {}}
    assert cycles(g) == ["a -> b -> c -> a  (3 modules: a, b, c)"]


def test_a_module_imports_only_its_own_layer_or_below():
    upward = []
    for name, targets in graph().items():
        for target, line in targets.items():
            if RANK[layer_of(target)] > RANK[layer_of(name)]:
                upward.append(f"{name}:{line} ({layer_of(name)}) imports {target} ({layer_of(target)})")
    assert upward == [], "imports from a layer above:\n" + "\n".join(upward)


def test_the_allow_list_is_empty():
    assert ALLOWED == frozenset()


def _package(module: str, is_init: bool) -> str:
    return module if is_init else module.rsplit(".", 1)[0]


def _private(attr: str) -> bool:
    return attr.startswith("_") and not (attr.startswith("__") and attr.endswith("__"))


def test_no_private_name_is_used_outside_its_package():
    inits = {name for name, path, _ in SCAN if path.name == "__init__.py"}
    found = []
    for name, path, tree in SCAN:
        here = _package(name, name in inits)
        bound = {}  # local name -> the package module it is bound to
        for node in ast.walk(tree):
            if isinstance(node, ast.Import):
                for a in node.names:
                    if a.name in KNOWN:
                        bound[a.asname or a.name.split(".")[0]] = a.name if a.asname else a.name.split(".")[0]
        for target, line, imported in edges(name, path, tree, KNOWN):
            if imported is not None and _private(imported) and _package(target, target in inits) != here:
                found.append(f"{name}:{line} imports {target}.{imported}")
        for node in ast.walk(tree):
            if isinstance(node, ast.ImportFrom):
                for target, _, imported in edges(name, path, ast.Module(body=[node], type_ignores=[]), KNOWN):
                    if imported is None:
                        a = next(a for a in node.names if target.endswith("." + a.name))
                        bound[a.asname or a.name] = target
        for node in ast.walk(tree):
            if isinstance(node, ast.Attribute) and _private(node.attr):
                chain, v = [], node.value
                while isinstance(v, ast.Attribute):
                    chain.append(v.attr)
                    v = v.value
                if isinstance(v, ast.Name) and v.id in bound:
                    target = ".".join([bound[v.id]] + chain[::-1])
                    if target in KNOWN and _package(target, target in inits) != here:
                        found.append(f"{name}:{node.lineno} reads {target}.{node.attr}")
    assert found == [], "private names used outside their package:\n" + "\n".join(found)
