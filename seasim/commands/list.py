"""``seasim list``: the scenarios.

A first look must be fast: the names and summaries are read from the scenario modules' source
(``SCENARIO = Scenario("name", "summary", ...)``, listed in the order of ``SCENARIOS`` in
``seasim/scenarios/__init__.py``) without importing them (and python-control, SciPy, matplotlib
with them). When :mod:`seasim.scenarios` is already imported (scenarios registered in this process)
or the source cannot be read, the registry itself is listed.
"""

from __future__ import annotations

import ast
import sys
from pathlib import Path

__all__ = ["register", "listing"]


def register(sub) -> None:
    parser = sub.add_parser("list", help="list the scenarios")
    parser.set_defaults(func=_handler)


def _static_listing() -> list[tuple[str, str]]:
    folder = Path(__file__).resolve().parent.parent / "scenarios"
    tree = ast.parse((folder / "__init__.py").read_text(encoding="utf-8"))
    [table] = [n.value for n in tree.body if isinstance(n, ast.AnnAssign) and ast.unparse(n.target) == "SCENARIOS"]
    assert isinstance(table, ast.DictComp)
    modules = [e.id for e in table.generators[0].iter.elts]  # type: ignore[attr-defined]
    out = []
    for module in modules:
        source = ast.parse((folder / f"{module}.py").read_text(encoding="utf-8"))
        [call] = [
            n.value
            for n in source.body
            if isinstance(n, ast.Assign) and [ast.unparse(t) for t in n.targets] == ["SCENARIO"]
        ]
        assert isinstance(call, ast.Call)
        name, summary = (ast.literal_eval(a) for a in call.args[:2])
        out.append((name, summary))
    return out


def listing() -> list[tuple[str, str]]:
    """``(name, summary)`` of every scenario, in listing order (see the module's docstring)."""
    if "seasim.scenarios" not in sys.modules:
        try:
            return _static_listing()
        except Exception:  # noqa: BLE001 - no source, or a registry written another way: import it
            pass
    from .. import scenarios

    return [(name, s.summary) for name, s in scenarios.SCENARIOS.items()]


def _handler(args) -> int:
    for name, summary in listing():
        print(f"{name:24s} {summary}")
    return 0
