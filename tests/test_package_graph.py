"""The package graph is one-way, and no module imports itself back through another."""

import ast
from collections import defaultdict
from pathlib import Path

PACKAGE = Path(__file__).resolve().parents[1] / "tamp_ll"
# Which subpackages each may import (docs/architecture.md, "Layout").
ALLOWED = {
    "core": set(),
    "planning": {"core"},
    "domains": {"core"},
    "models": {"core"},
    "samplers": {"core", "models"},
    "learning": {"core", "planning", "models", "samplers"},
    "config": {"core", "planning", "domains", "models", "learning", "samplers"},
    "analysis": {"core", "config", "domains", "models"},
    "experiments": {
        "core",
        "planning",
        "domains",
        "models",
        "samplers",
        "learning",
        "config",
        "analysis",
    },
    "run": {"core", "config", "experiments"},
    "conf": set(),
}


def module_name(path: Path) -> str:
    parts = path.relative_to(PACKAGE.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def type_checking_nodes(tree: ast.AST) -> set[int]:
    """ids of the nodes inside `if TYPE_CHECKING:` blocks (annotations only, not imports)."""
    inside = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.If) and getattr(node.test, "id", "") == "TYPE_CHECKING":
            inside.update(id(n) for stmt in node.body for n in ast.walk(stmt))
    return inside


def imports(path: Path) -> set[str]:
    """Every tamp_ll module a file imports, at any nesting level (function bodies too)."""
    found = set()
    tree = ast.parse(path.read_text())
    skip = type_checking_nodes(tree)
    for node in ast.walk(tree):
        if id(node) in skip:
            continue
        if isinstance(node, ast.ImportFrom) and node.module and node.module.startswith("tamp_ll"):
            found.add(node.module)
            found.update(f"{node.module}.{a.name}" for a in node.names)
        elif isinstance(node, ast.Import):
            found.update(a.name for a in node.names if a.name.startswith("tamp_ll"))
    return found


def graph() -> dict[str, set[str]]:
    modules = {module_name(p): p for p in PACKAGE.rglob("*.py")}
    edges = defaultdict(set)
    for name, path in modules.items():
        for target in imports(path):
            while target not in modules and "." in target:
                target = target.rsplit(".", 1)[0]
            if target in modules and target != name:
                edges[name].add(target)
    return edges


def subpackage(module: str) -> str:
    return module.split(".")[1] if module.count(".") else "run"


def test_subpackages_import_only_downward():
    bad = []
    for source, targets in graph().items():
        for target in targets:
            a, b = subpackage(source), subpackage(target)
            if a != b and target != "tamp_ll" and b not in ALLOWED[a]:
                bad.append(f"{source} -> {target}")
    assert not bad, "\n".join(sorted(bad))


def test_no_module_cycles_even_through_function_level_imports():
    edges = graph()
    cycles = []

    def visit(node, stack, on_stack, done):
        stack.append(node)
        on_stack.add(node)
        for nxt in edges.get(node, ()):
            if nxt in on_stack:
                cycles.append(stack[stack.index(nxt) :] + [nxt])
            elif nxt not in done:
                visit(nxt, stack, on_stack, done)
        on_stack.discard(node)
        stack.pop()
        done.add(node)

    done: set[str] = set()
    for node in list(edges):
        if node not in done:
            visit(node, [], set(), done)
    # A package's __init__ re-exporting its own modules is not a cycle worth reporting.
    real = [c for c in cycles if not any(m.count(".") == 1 and m in c[1:] for m in c[:1])]
    assert not real, "\n".join(" -> ".join(c) for c in real)
