"""The train package imports without cycles: the graph of train/**/*.py's imports of other train
modules (read with ast, lazy imports inside functions included) is acyclic, and every module
imports on its own."""

import ast
import importlib
import pathlib

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
PKG = ROOT / "train"


def module_name(path: pathlib.Path) -> str:
    parts = path.relative_to(ROOT).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


MODULES = {module_name(p): p for p in sorted(PKG.rglob("*.py"))}


def imports_of(name: str, path: pathlib.Path) -> set[str]:
    """train modules that `name` imports anywhere in its body (a package's __init__ excluded
    when the import names a module of it)."""
    pkg = name if path.name == "__init__.py" else name.rpartition(".")[0]
    out = set()
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.Import):
            cands = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = pkg.split(".")
                base = base[: len(base) - (node.level - 1)]
                mod = ".".join(base + ([node.module] if node.module else []))
            else:
                mod = node.module or ""
            cands = [mod + "." + a.name for a in node.names] + [mod]
        else:
            continue
        for c in cands:
            if c in MODULES and c != name:
                out.add(c)
                break  # `from .pkg import mod` names mod, not also pkg
    return out


def find_cycle(graph: dict[str, set[str]]) -> list[str] | None:
    """One import cycle as a list of modules (first == last), or None."""
    state, stack = {}, []

    def visit(n):
        state[n] = 1
        stack.append(n)
        for m in sorted(graph.get(n, ())):
            if state.get(m) == 1:
                return stack[stack.index(m) :] + [m]
            if m not in state:
                c = visit(m)
                if c:
                    return c
        stack.pop()
        state[n] = 2
        return None

    for n in sorted(graph):
        if n not in state:
            c = visit(n)
            if c:
                return c
    return None


def test_find_cycle_finds_one():
    assert find_cycle({"a": {"b"}, "b": {"c"}, "c": {"a"}}) == ["a", "b", "c", "a"]
    assert find_cycle({"a": {"b"}, "b": {"c"}, "c": set()}) is None


def test_graph_sees_lazy_relative_imports():
    g = imports_of("train.analysis.evaluate", MODULES["train.analysis.evaluate"])
    assert "train.harness.hil" in g  # imported inside run_jumps_lcm
    assert "train.export" in g  # imported inside load_policy


def test_train_imports_are_acyclic():
    graph = {n: imports_of(n, p) for n, p in MODULES.items()}
    cycle = find_cycle(graph)
    assert cycle is None, "import cycle in train/: " + " -> ".join(cycle)


@pytest.mark.parametrize("name", sorted(MODULES))
def test_module_imports(name):
    importlib.import_module(name)
