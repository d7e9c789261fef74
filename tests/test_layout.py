"""The package's floor plan: layers as folders, no import running back up, small modules.

Every module of ``seasim`` is parsed with :mod:`ast` (module-level and function-level imports
alike, nothing is imported) and checked against :data:`LAYERS`, the reading order of
``docs/architecture.md``. Each check collects every offence, so a failure lists them all.
"""

from __future__ import annotations

import ast
from pathlib import Path

PACKAGE = Path(__file__).resolve().parents[1] / "seasim"

ROOT_MODULES = ("__init__", "errors", "params", "signals", "metrics", "trace", "atomic")
"""The vocabulary at the root (``cli`` sits at the root too, but as the top layer)."""

LAYERS = {
    # level: folders (or root modules) of that layer; an import may go to the same or a lower level
    0: ROOT_MODULES,
    1: ("viz", "drive", "model"),  # figures, video, recordings; the motor drive as data; the MjSpec model layer
    2: ("runtime", "native"),  # the control loop (native: its compiled callback)
    3: ("controllers",),
    4: ("design",),
    5: ("rig", "urdf", "exo"),  # the twins: the paper's test rig and the exoskeleton; any URDF with SEAs
    6: ("sweep", "sizing"),  # sizing: the SEA against a gait, by inverse dynamics of the exo
    7: ("scenarios",),
    8: ("reproduce",),
    9: ("perf",),
    10: ("commands",),
    11: ("cli",),
}
LEVEL = {name: level for level, names in LAYERS.items() for name in names}

MAX_ROOT_MODULES = 12
MAX_LINES = 450


def _modules() -> dict[str, Path]:
    """``{dotted name: path}`` of every module of the package (a package is its ``__init__``)."""
    out = {}
    for path in sorted(PACKAGE.rglob("*.py")):
        parts = list(path.relative_to(PACKAGE.parent).with_suffix("").parts)
        if parts[-1] == "__init__":
            parts.pop()
        out[".".join(parts)] = path
    return out


MODULES = _modules()


def _imports(name: str, path: Path) -> set[str]:
    """The ``seasim`` modules that ``name`` imports anywhere in its file (also inside functions)."""
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    found = set()
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.Import):
            targets = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")
                base = base[: len(base) - (node.level - 1)]
                stem = ".".join(base + ([node.module] if node.module else []))
            else:
                stem = node.module or ""
            targets = [stem] + [f"{stem}.{a.name}" for a in node.names]
        else:
            continue
        for t in targets:
            while t and t not in MODULES:  # "seasim.design.pipeline.design_force" -> its module
                t = t.rpartition(".")[0]
            if t and t != name:
                found.add(t)
    return found


GRAPH = {name: _imports(name, path) for name, path in MODULES.items()}


def _unit(name: str) -> str:
    """The layer unit of a module: its top folder under ``seasim``, or the root module's name."""
    parts = name.split(".")
    return parts[1] if len(parts) > 1 else "__init__"


def _upward() -> list[tuple[str, str]]:
    out = []
    for a, targets in GRAPH.items():
        for b in targets:
            la, lb = LEVEL.get(_unit(a)), LEVEL.get(_unit(b))
            if la is not None and lb is not None and lb > la:
                out.append((a, b))
    return sorted(out)


def test_every_folder_has_a_layer():
    missing = sorted({_unit(n) for n in MODULES} - set(LEVEL))
    assert not missing, f"folders/modules without a layer in LAYERS (add them, and to docs/architecture.md): {missing}"


def test_no_import_runs_up_a_layer():
    bad = [f"{a} (layer {LEVEL[_unit(a)]}) imports {b} (layer {LEVEL[_unit(b)]})" for a, b in _upward()]
    assert not bad, "imports against the layer order:\n" + "\n".join(bad)


def _cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """Strongly connected components of more than one module (Tarjan)."""
    index, low, on, stack, out, counter = {}, {}, set(), [], [], [0]

    def visit(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in graph.get(v, ()):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(sorted(comp))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return out


def test_no_import_cycle():
    cycles = _cycles(GRAPH)
    assert not cycles, "import cycles (module-level or function-level imports):\n" + "\n".join(
        " <-> ".join(c) for c in cycles
    )


def test_the_checks_can_fail(tmp_path):
    """A cycle is found; a relative import inside a function is resolved to the module it names."""
    assert _cycles({"a": {"b"}, "b": {"a"}, "c": {"a"}}) == [["a", "b"]]
    f = tmp_path / "probe.py"
    f.write_text("def f():\n    from ..design import pipeline\n    from ..scenarios.pid_step import run\n")
    found = _imports("seasim.runtime.probe", f)
    assert {"seasim.design.pipeline", "seasim.scenarios.pid_step"} <= found
    assert all(LEVEL[_unit(m)] > LEVEL["runtime"] for m in found)  # both would be upward
    assert LEVEL["runtime"] < LEVEL["design"] < LEVEL["scenarios"] < LEVEL["reproduce"]


def test_root_stays_small():
    root = sorted(p.stem for p in PACKAGE.glob("*.py"))
    assert len(root) <= MAX_ROOT_MODULES, (
        f"{len(root)} modules at the root of seasim/ (at most {MAX_ROOT_MODULES}): {root}"
    )


def _long() -> dict[str, int]:
    return {
        str(p.relative_to(PACKAGE.parent)): n
        for p in MODULES.values()
        if (n := len(p.read_text().splitlines())) > MAX_LINES
    }


def test_no_module_over_the_line_limit():
    long = _long()
    assert not long, f"modules over {MAX_LINES} lines: {long}"


def test_no_getattr_on_options():
    calls = []
    for _name, path in MODULES.items():
        for node in ast.walk(ast.parse(path.read_text(), str(path))):
            if (
                isinstance(node, ast.Call)
                and isinstance(node.func, ast.Name)
                and node.func.id == "getattr"
                and node.args
                and isinstance(node.args[0], ast.Name)
                and node.args[0].id == "options"
            ):
                calls.append(f"{path.relative_to(PACKAGE.parent)}:{node.lineno}")
    assert not calls, f"getattr(options, ...) calls: {calls}"
