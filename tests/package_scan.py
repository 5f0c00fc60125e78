"""The AST scan of hapamp_sim's modules that the import tests share (test_package_boundaries, test_layers).

Every import statement counts, at module level or inside a function (a lazy import is still an edge), and
`from . import x` is an import of the module `x` when `x` is one.
"""
from __future__ import annotations

import ast
from pathlib import Path

import hapamp_sim

PKG = Path(hapamp_sim.__file__).parent


def modules():
    """(dotted module name, path, AST) of every module of the package."""
    for path in sorted(PKG.rglob("*.py")):
        rel = path.relative_to(PKG.parent).with_suffix("")
        parts = list(rel.parts)
        if parts[-1] == "__init__":
            parts = parts[:-1]
        yield ".".join(parts), path, ast.parse(path.read_text(encoding="utf-8"), str(path))


def package_of(name: str, path: Path) -> str:
    """The package a module's relative imports start from (itself for an __init__)."""
    return name if path.name == "__init__.py" else name.rsplit(".", 1)[0]


def _absolute(name: str, path: Path, node: ast.ImportFrom) -> str:
    if not node.level:
        return node.module or ""
    base = package_of(name, path).split(".")
    base = base[:len(base) - (node.level - 1)]
    return ".".join(base + ([node.module] if node.module else []))


def imports(name: str, path: Path, tree: ast.AST):
    """(imported module, [names]) for every import statement, relative imports made absolute; `from m import n`
    also yields (m.n, []), n being possibly a module."""
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for a in node.names:
                yield a.name, []
        elif isinstance(node, ast.ImportFrom):
            mod = _absolute(name, path, node)
            names = [a.name for a in node.names]
            yield mod, names
            for n in names:  # `from . import cli` imports the module hapamp_sim.cli
                yield f"{mod}.{n}", []


def edges(name: str, path: Path, tree: ast.AST, known):
    """(target module, line, name or None) for every import of a module in `known` (the package's modules):
    `from m import n` is an edge to m.n when that is a module, else to m naming n; `import a.b` to a.b."""
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for a in node.names:
                if a.name in known:
                    yield a.name, node.lineno, None
        elif isinstance(node, ast.ImportFrom):
            mod = _absolute(name, path, node)
            for a in node.names:
                if f"{mod}.{a.name}" in known:
                    yield f"{mod}.{a.name}", node.lineno, None
                elif mod in known:
                    yield mod, node.lineno, a.name
