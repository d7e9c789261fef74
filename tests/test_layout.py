"""The package's floor plan: layers as folders, no import running back up, small modules.

Every module of ``seasim`` is parsed with :mod:`ast` (module-level and function-level imports
alike, nothing is imported) and checked against :data:`LAYERS`, the reading order of
``docs/architecture.md``. Each check collects every offence, so a failure lists them all.
"""

from __future__ import annotations

import ast
import re
from pathlib import Path

PACKAGE = Path(__file__).resolve().parents[1] / "seasim"

ROOT_MODULES = ("__init__", "errors", "streams", "params", "signals", "metrics", "trace", "atomic")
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
    8: ("envs",),  # Gymnasium environments of the rig and the exo (the optional rl extra)
    9: ("reproduce",),
    10: ("perf",),
    11: ("commands",),
    12: ("cli",),
}
LEVEL = {name: level for level, names in LAYERS.items() for name in names}

MAX_ROOT_MODULES = 12
MAX_LINES = 400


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


# -- the model layer, the controller contract, the exo's floor plan, the tests' folders -------------------

MJCF_MARKUP = re.compile(
    r"<\s*/?\s*(mujoco|worldbody|body|geom|joint|default|actuator|sensor|equality|tendon|option|compiler|include"
    r"|asset|keyframe|key|site|inertial|motor|general|position|mesh|texture|material|camera|light|contact|weld"
    r"|connect|fixed|spatial|statistic|visual|headlight|global|flag|freejoint|frame)\b[^<>]*?(\s[\w:-]+\s*=|/>)"
)
"""An MJCF element with attributes (or self-closing): markup, not a tag named in prose or an error message."""

SEA_CHAIN_NAMES = (
    "spring_pos spring_vel nut_pos nut_vel motor_pos motor_vel ee_pos ee_vel joint_pos joint_vel ee_force "
    "motor_force rod_pin rod_end distal_pin proximal_pin pin_axial load_force"
).split()
"""The SEA chain's distinctive element names and sensor suffixes (``seasim.model.names`` declares them)."""
NAMES_MODULE = "seasim/model/names.py"

CONTROLLER_NAMES = {"controller", "ctrl", "inner", "law", "laws", "walker", "cascade", "wrapped", "dc", "c"}
"""Names a controller goes by; ``hasattr(x, ...)``/``getattr(x, ...)`` on one probes for an interface the
:class:`seasim.runtime.protocol.Controller` protocol declares."""

MAX_EXO_TOP = 6
TEST_FOLDERS_BESIDES_LAYERS = {"core", "commands", "docs", "data", "__pycache__"}
"""Test folders that are not a package folder: the root vocabulary (``core``), the CLI (``commands``: the
``commands/`` layer and ``cli``), the docs and examples run as written (``docs``), the data."""


def _docstrings(tree: ast.AST) -> set[int]:
    out = set()
    for node in ast.walk(tree):
        body = getattr(node, "body", None)
        if (
            isinstance(body, list)
            and body
            and isinstance(body[0], ast.Expr)
            and isinstance(body[0].value, ast.Constant)
        ):
            out.add(id(body[0].value))
        # attribute docstrings: a string statement right after an assignment
        if isinstance(body, list):
            for a, b in zip(body, body[1:]):
                if (
                    isinstance(a, (ast.Assign, ast.AnnAssign))
                    and isinstance(b, ast.Expr)
                    and isinstance(b.value, ast.Constant)
                ):
                    out.add(id(b.value))
    return out


def _string_parts(tree: ast.AST, skip: set[int]):
    """``(node, text, in_fstring)`` of every string constant, f-string parts joined (docstrings skipped)."""
    inside = {id(v) for node in ast.walk(tree) if isinstance(node, ast.JoinedStr) for v in node.values}
    for node in ast.walk(tree):
        if isinstance(node, ast.JoinedStr):
            text = "".join(v.value if isinstance(v, ast.Constant) else "{}" for v in node.values)
            yield node, text, True
        elif isinstance(node, ast.Constant) and isinstance(node.value, str) and id(node) not in skip | inside:
            yield node, node.value, False


def _mjcf_literals(path: Path) -> list[str]:
    tree = ast.parse(path.read_text(), str(path))
    return [
        f"{path.name}:{node.lineno}"
        for node, text, _ in _string_parts(tree, _docstrings(tree))
        if MJCF_MARKUP.search(text)
    ]


def test_no_mjcf_in_string_literals():
    found = [hit for p in MODULES.values() for hit in _mjcf_literals(p)]
    assert not found, f"MJCF markup in Python string literals (build models with mujoco.MjSpec): {found}"


def _chain_names(path: Path) -> set[str]:
    tree = ast.parse(path.read_text(), str(path))
    hits = set()
    for _, text, in_f in _string_parts(tree, _docstrings(tree)):
        for name in SEA_CHAIN_NAMES:
            if text == name or (in_f and (text.endswith("}" + name) or text == "{}" + name)):
                hits.add(name)
    return hits


def test_one_module_names_the_sea_chain():
    spelled = {
        str(p.relative_to(PACKAGE.parent)): sorted(h)
        for p in MODULES.values()
        if (h := _chain_names(p)) and str(p.relative_to(PACKAGE.parent)) != NAMES_MODULE
    }
    assert not spelled, f"SEA element names spelled outside {NAMES_MODULE} (import them from there): {spelled}"
    assert set(SEA_CHAIN_NAMES) <= _chain_names(PACKAGE.parent / NAMES_MODULE)


def _probes(path: Path) -> list[str]:
    """``"line: hasattr(name, ...)"`` of every hasattr/getattr whose object is named like a controller."""
    out = []
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.Call) and isinstance(node.func, ast.Name) and node.func.id in ("hasattr", "getattr"):
            target = node.args[0] if node.args else None
            name = (
                target.id if isinstance(target, ast.Name) else target.attr if isinstance(target, ast.Attribute) else ""
            )
            if name in CONTROLLER_NAMES:
                out.append(f"{node.lineno}: {node.func.id}({name}, ...)")
    return out


def test_no_hasattr_or_getattr_on_a_controller():
    found = [f"{p.relative_to(PACKAGE.parent)}:{hit}" for p in MODULES.values() for hit in _probes(p)]
    assert not found, f"probing a controller instead of its protocol (seasim.runtime.protocol.Controller): {found}"


def test_exo_keeps_its_jobs_in_sub_packages():
    top = sorted(p.name for p in (PACKAGE / "exo").glob("*.py"))
    assert len(top) <= MAX_EXO_TOP, f"{len(top)} modules at the top of seasim/exo (at most {MAX_EXO_TOP}): {top}"
    subs = sorted(p.name for p in (PACKAGE / "exo").iterdir() if (p / "__init__.py").is_file())
    assert {"model", "control", "checks", "walking"} <= set(subs), subs


def test_tests_mirror_the_layers():
    tests = Path(__file__).resolve().parent
    folders = {p.name for p in tests.iterdir() if p.is_dir()}
    units = set(LEVEL)
    strays = sorted(folders - units - TEST_FOLDERS_BESIDES_LAYERS)
    assert not strays, f"test folders that are not a layer of seasim/ (see LAYERS): {strays}"
    loose = sorted(p.name for p in tests.glob("test_*.py") if p.name != Path(__file__).name)
    assert not loose, f"tests outside the layer folders: {loose}"


def test_the_new_checks_can_fail(tmp_path):
    """Each check finds what it is for in a probe file, the old tree's idioms included."""
    probe = tmp_path / "probe.py"
    probe.write_text(
        "def rig_xml(ts):\n"
        '    return f"""<mujoco model="x">\n  <option timestep="{ts}"/>\n</mujoco>"""\n'
        "def sensors(pre):\n"
        '    return [f"{pre}spring_pos", "nut_vel"]\n'
        "def f(inner):\n"
        "    return getattr(inner, 'tripped', False) or hasattr(inner, 'columns')\n"
        "ERROR = 'the <inertial> of a link'  # prose: not markup\n"
    )
    assert len(_mjcf_literals(probe)) == 1
    assert _chain_names(probe) == {"spring_pos", "nut_vel"}
    assert _probes(probe) == ["8: getattr(inner, ...)", "8: hasattr(inner, ...)"]
