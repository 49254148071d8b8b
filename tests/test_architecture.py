"""The layering rules of the package, checked from its imports (read from the source, nothing imported).

* ``models/`` never imports ``cli``, ``io``, ``validation`` or ``openfast_ua``;
* ``kernels/`` never imports ``io`` or ``cli``;
* ``io/`` never imports ``models``;
* only ``cli`` imports ``cli``;
* no import cycles at module level (imports inside functions are lazy, and ``if TYPE_CHECKING:`` blocks never run,
  so neither counts); cycles through imports inside functions only as listed in ``KNOWN_LAZY_CYCLES``.

``KNOWN`` lists the imports that break a rule today, to be removed one by one: a new one fails the test, and so does
an entry that no longer occurs (so the list shrinks as they are fixed).
"""

from __future__ import annotations

import ast
import functools
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1] / "src" / "dynstall"

RULES = {
    "models": {"cli", "io", "validation", "openfast_ua"},
    "kernels": {"io", "cli"},
    "io": {"models"},
}
#: (importer, imported top-level package) pairs that break a rule today
KNOWN: set[tuple[str, str]] = set()  # none today: every rule holds


@functools.cache
def _modules() -> dict[str, Path]:
    out = {}
    for f in ROOT.rglob("*.py"):
        parts = f.relative_to(ROOT.parent).with_suffix("").parts
        name = ".".join(parts[:-1] if parts[-1] == "__init__" else parts)
        out[name] = f
    return out


def _imports(name: str, path: Path, module_level: bool) -> set[str]:
    pkg = name if path.name == "__init__.py" else name.rsplit(".", 1)[0]
    tree = ast.parse(path.read_text(encoding="utf-8"))
    nodes = []
    if module_level:
        for node in tree.body:
            if isinstance(node, ast.If) and _is_type_checking(node.test):
                nodes.extend(n for s in node.orelse for n in ast.walk(s))  # the type checkers' branch never runs
            else:
                nodes.extend(ast.walk(node) if isinstance(node, (ast.If, ast.Try)) else [node])
    else:
        nodes = list(ast.walk(tree))
    mods = _modules()
    out = set()
    for n in nodes:
        if isinstance(n, ast.ImportFrom):
            if n.level:
                base = pkg.split(".")[: len(pkg.split(".")) - n.level + 1]
                target = ".".join(base + ([n.module] if n.module else []))
            else:
                target = n.module or ""
            if target.startswith("dynstall"):
                # ``from pkg import mod`` depends on the module pkg.mod; ``from pkg import name`` on pkg's __init__
                subs = {f"{target}.{a.name}" for a in n.names} & mods.keys()
                out.update(subs)
                if len(subs) < len(n.names):
                    out.add(target)
        elif isinstance(n, ast.Import):
            out.update(a.name for a in n.names if a.name.startswith("dynstall"))
    return out


def _is_type_checking(test: ast.expr) -> bool:
    return (isinstance(test, ast.Name) and test.id == "TYPE_CHECKING") or (
        isinstance(test, ast.Attribute) and test.attr == "TYPE_CHECKING"
    )


def _top(name: str) -> str:
    parts = name.split(".")
    return parts[1] if len(parts) > 1 else ""


def test_layering_rules():
    found = set()
    for name, path in _modules().items():
        forbidden = RULES.get(_top(name), set()) | ({"cli"} if _top(name) != "cli" else set())
        for target in _imports(name, path, module_level=False):
            if _top(target) in forbidden:
                found.add((name, _top(target)))
    new = found - KNOWN
    assert not new, f"imports that break the layering rules: {sorted(new)}"
    fixed = KNOWN - found
    assert not fixed, f"no longer occurring, remove from KNOWN: {sorted(fixed)}"


def _cycles(graph: dict[str, set[str]]) -> list[set[str]]:
    """Strongly connected components with more than one module (Tarjan)."""
    index, low, stack, on, out = {}, {}, [], set(), []
    counter = [0]

    def visit(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in graph[v]:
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
                out.append(comp)

    for v in graph:
        if v not in index:
            visit(v)
    return out


def test_no_module_level_import_cycles():
    mods = _modules()
    graph = {name: {t for t in _imports(name, path, module_level=True) if t in mods and t != name} for name, path in
             mods.items()}  # fmt: skip
    cycles = [sorted(c) for c in _cycles(graph)]
    assert not cycles, f"import cycles at module level: {cycles}"


#: cycles through imports inside functions that remain today (each one is two modules that should be one, or a
#: record one of them should hand the other); a new one fails, and so does one that no longer occurs
KNOWN_LAZY_CYCLES: list[set[str]] = []  # none today


def test_import_cycles_through_lazy_imports_are_the_known_ones():
    mods = _modules()
    graph = {name: {t for t in _imports(name, path, module_level=False) if t in mods and t != name} for name, path in
             mods.items()}  # fmt: skip
    cycles = _cycles(graph)
    new = [sorted(c) for c in cycles if not any(c <= k for k in KNOWN_LAZY_CYCLES)]
    assert not new, f"new import cycles (imports inside functions included): {new}"
    gone = [sorted(k) for k in KNOWN_LAZY_CYCLES if not any(c == k for c in cycles)]
    assert not gone, f"no longer a cycle (or a different one), update KNOWN_LAZY_CYCLES: {gone}"


def test_the_cycle_finder_finds_cycles_and_type_checking_imports_do_not_count(tmp_path):
    assert [sorted(c) for c in _cycles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}})] == [["a", "b", "c"]]
    assert _cycles({"a": {"b"}, "b": set()}) == []
    f = tmp_path / "m.py"
    f.write_text("from typing import TYPE_CHECKING\nif TYPE_CHECKING:\n    from dynstall import simulate\n"
                 "else:\n    import dynstall.polar\nfrom dynstall import motion, _LAZY\n")  # fmt: skip
    assert _imports("dynstall.x", f, module_level=True) == {"dynstall.polar", "dynstall.motion", "dynstall"}


def test_the_registry_imports_a_model_when_it_is_asked_for():
    """A run of one model imports that model's module only (the table names each model's module); the full
    tuple imports them all, each class under its own registry name."""
    import json
    import subprocess
    import sys

    code = (
        "import json, sys; from dynstall.registry import get_model; get_model('beddoes-leishman'); "
        "print(json.dumps([m for m in sys.modules if m.startswith('dynstall.models.')]))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    loaded = {m.rsplit(".", 1)[1] for m in json.loads(out)}
    assert "beddoes_leishman" in loaded and not loaded & {"hgm", "onera", "snel", "iag", "ericsson"}
    from dynstall import registry

    assert [cls.name for cls in registry.MODELS] == [name for name, _, _ in registry.ENTRIES]
    assert registry.REGISTRY["hgm-vortex"].__name__ == "HGMVortex"
