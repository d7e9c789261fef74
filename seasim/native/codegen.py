"""C99 code generation for a discrete controller: the module a drive runs (``seasim export-c``).

:func:`generate` turns a :class:`CLaw` (the discrete state space the runtime runs, its command
limit, its anti-windup and where it came from) into three files, ``NAME.h``, ``NAME.c`` and
``NAME_test.c``, with no dependency beyond the C standard library:

- ``NAME_state``: the controller state ``x`` and the last unsaturated command;
- ``NAME_init(s)`` (state zero, limit F_max), ``NAME_reset(s)`` (state zero);
- ``NAME_step(s, in)``: one sample, the runtime's law exactly: ``u = C x + D v``, the command
  clipped to +-F_max, and ``x+ = A x + B v`` (``anti_windup="none"``, what
  :class:`seasim.runtime.LinearController` under :class:`seasim.runtime.ControlLoop` does) or the
  Hanus self-conditioned update ``x+ = A x + b (u_s - c x) / d`` (``"hanus"``, what the exo's
  :class:`seasim.exo.control.loops.ConditionedForceLoop` does);
- ``NAME_test.c``: reads an input trace (one sample per line, the inputs comma separated, ``#``
  comments) and prints ``u_saturated,u_unsaturated`` per line with 17 significant digits.

Numbers are written with 17 significant digits (``float64`` round-trips exactly) or, with
``real="float"``, as the nearest ``float32`` with 9 digits and an ``f`` suffix. Sums run in the
order of the runtime's ``M @ [x; v]``: states first, then inputs.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..errors import check
from .c_text import c_identifier, c_text

__all__ = ["CLaw", "generate", "c_number"]

ANTI_WINDUP = ("none", "hanus")


@dataclass(frozen=True)
class CLaw:
    """A discrete single-output controller law, as plain arrays, with what the C comments say about it."""

    A: np.ndarray
    """(nx, nx) state matrix (per sample)."""
    B: np.ndarray
    """(nx, ni) input matrix."""
    C: np.ndarray
    """(1, nx) output matrix."""
    D: np.ndarray
    """(1, ni) feedthrough."""
    inputs: tuple
    """Input names, e.g. ``("F_ref", "F_l")``."""
    units: tuple
    """Unit of each input, e.g. ``("N", "N")``; the output is the motor force F_m in N."""
    rate_hz: float
    """Control rate, Hz (the law is discretised at dt = 1/rate_hz)."""
    u_max: float
    """Command limit F_max, N (the command is clipped to +-u_max)."""
    anti_windup: str = "none"
    """``"none"`` (clip only, as the rig runtime) or ``"hanus"`` (self-conditioning, as the exo)."""
    provenance: dict = field(default_factory=dict)
    """Lines for the header comment: kind, weights, gamma, params, date, seasim version, source."""

    def validate(self) -> "CLaw":
        A, B, C, D = (np.atleast_2d(np.asarray(m, float)) for m in (self.A, self.B, self.C, self.D))
        nx, ni = B.shape if B.size else (0, D.shape[1])
        check(A.shape == (nx, nx) or nx == 0, "A", A.shape, f"({nx}, {nx})")
        check(D.shape == (1, ni), "D", D.shape, f"(1, {ni}): one output, the motor force")
        check(nx == 0 or C.shape == (1, nx), "C", C.shape, f"(1, {nx})")
        check(len(self.inputs) == ni and len(self.units) == ni, "inputs", self.inputs, f"{ni} names with units")
        for n in self.inputs:
            c_identifier(n, "inputs")  # NAME_IN_<input> macros are built from them
        check(len({n.upper() for n in self.inputs}) == ni, "inputs", self.inputs, "names distinct in upper case")
        for name, m in zip("ABCD", (A, B, C, D)):
            check(bool(np.all(np.isfinite(m))), name, "non-finite entries", "finite numbers")
        check(math.isfinite(self.rate_hz) and self.rate_hz > 0, "rate_hz", self.rate_hz, "a rate > 0 Hz")
        check(math.isfinite(self.u_max) and self.u_max > 0, "u_max", self.u_max, "a force limit > 0 N")
        check(self.anti_windup in ANTI_WINDUP, "anti_windup", self.anti_windup, "one of " + ", ".join(ANTI_WINDUP))
        if self.anti_windup == "hanus":
            check(
                ni == 2 and nx > 0 and np.allclose(B[:, 1], -B[:, 0]) and D[0, 1] == -D[0, 0] and D[0, 0] != 0,
                "anti_windup",
                "hanus",
                "'none' (hanus needs a law on the error F_ref - F_l with feedthrough)",
            )
        return self


def c_number(x: float, real: str = "double") -> str:
    """``x`` as a C literal that reads back exactly (``double``) or as the nearest ``float``."""
    x = float(x)
    if real == "float":
        s = format(float(np.float32(x)), ".9g")
        suffix = "f"
    else:
        s = format(x, ".17g")
        suffix = ""
    if not any(c in s for c in ".en"):
        s += ".0"
    return s + suffix


def _matrix(name: str, m: np.ndarray, real: str, prefix: str) -> list:
    rows, cols = m.shape
    lines = [f"static const {prefix}_real {name}[{rows}][{cols}] = {{"]
    for i in range(rows):
        lines.append("    {" + ", ".join(c_number(v, real) for v in m[i]) + "}" + ("," if i < rows - 1 else ""))
    lines.append("};")
    return lines


def _comment(law: CLaw, real: str, title: str) -> list:
    nx = np.atleast_2d(law.B).shape[0] if np.size(law.B) else 0
    ins = ", ".join(f"{c_text(n)} [{c_text(u)}]" for n, u in zip(law.inputs, law.units))
    lines = [
        f"/* {title}",
        " *",
        f" * Discrete controller, generated by seasim export-c: {nx} states, inputs ({ins}),",
        " * output: the motor force command F_m [N].",
        f" * Rate: {law.rate_hz:g} Hz (dt = {1.0 / law.rate_hz!r} s); call *_step once per sample, at the",
        " * sample instant, and apply its command one sample later (seasim simulates a one-sample",
        " * computation delay and a zero-order hold).",
        f" * Saturation: the command is clipped to +-{law.u_max:g} N (state field u_max).",
        " * Anti-windup: "
        + (
            "none (clip only, as seasim's rig runtime)"
            if law.anti_windup == "none"
            else "Hanus self-conditioning, x+ = A x + b (u_s - c x) / d (as seasim's exo force loops)"
        ),
        f" * Arithmetic: {real}"
        + (
            " (float32: see the export report for its deviation from float64)"
            if real == "float"
            else " (float64, constants round-trip exactly)"
        ),
        " *",
        " * Provenance:",
    ]
    for key, value in law.provenance.items():
        lines.append(f" *   {c_text(key)}: {c_text(value)}")
    lines.append(" */")
    return lines


def generate(law: CLaw, prefix: str = "seasim_ctrl", real: str = "double") -> dict:
    """The C module for ``law``: ``{"PREFIX.h": text, "PREFIX.c": text, "PREFIX_test.c": text}``."""
    law.validate()
    c_identifier(prefix, "--prefix")
    check(real in ("double", "float"), "real", real, "'double' or 'float'")
    A, B, C, D = (np.atleast_2d(np.asarray(m, float)) for m in (law.A, law.B, law.C, law.D))
    ni = D.shape[1]
    nx = B.shape[0] if B.size else 0
    P, G = prefix, prefix.upper()
    lit = lambda v: c_number(v, real)  # noqa: E731
    h = _comment(law, real, f"{P}.h: the controller's interface.") + [
        f"#ifndef {G}_H",
        f"#define {G}_H",
        "",
        f"typedef {real} {P}_real;",
        "",
        f"#define {G}_N_STATES {nx}",
        f"#define {G}_N_INPUTS {ni}",
        f"#define {G}_RATE_HZ {c_number(law.rate_hz)}",
        f"#define {G}_DT_S {c_number(1.0 / law.rate_hz)}",
        f"#define {G}_F_MAX_N {lit(law.u_max)}",
        "",
        "/* Inputs of one sample, in this order: */",
    ]
    for j, (n, u) in enumerate(zip(law.inputs, law.units)):
        h.append(f"#define {G}_IN_{n.upper()} {j}  /* {c_text(n)} [{c_text(u)}] */")
    h += [
        "",
        "typedef struct {",
        f"    {P}_real x[{max(nx, 1)}];  /* controller state (units of the discrete realisation) */",
        f"    {P}_real u_raw;  /* last command before saturation, N */",
        f"    {P}_real u_max;  /* command limit, N (set by {P}_init) */",
        f"}} {P}_state;",
        "",
        f"/* Zero state and the default limit {law.u_max:g} N. */",
        f"void {P}_init({P}_state *s);",
        "/* Zero state (the limit is kept). */",
        f"void {P}_reset({P}_state *s);",
        f"/* One sample: in[{G}_N_INPUTS] (see {G}_IN_*) -> the saturated motor force command, N. */",
        f"{P}_real {P}_step({P}_state *s, const {P}_real in[{G}_N_INPUTS]);",
        "",
        f"#endif /* {G}_H */",
        "",
    ]

    c = _comment(law, real, f"{P}.c: the controller's law.") + [f'#include "{P}.h"', ""]
    if nx:
        c += _matrix(f"{P}_A", A, real, P) + _matrix(f"{P}_B", B, real, P) + _matrix(f"{P}_C", C, real, P)
    c += _matrix(f"{P}_D", D, real, P) + [""]
    c += [
        f"void {P}_reset({P}_state *s)",
        "{",
        "    int i;",
        f"    for (i = 0; i < {max(nx, 1)}; ++i) {{",
        "        s->x[i] = 0;",
        "    }",
        "    s->u_raw = 0;",
        "}",
        "",
        f"void {P}_init({P}_state *s)",
        "{",
        f"    {P}_reset(s);",
        f"    s->u_max = {G}_F_MAX_N;",
        "}",
        "",
        f"{P}_real {P}_step({P}_state *s, const {P}_real in[{G}_N_INPUTS])",
        "{",
        "    int i, j;",
        f"    {P}_real u = 0, u_s;",
    ]
    if nx:
        c += [f"    {P}_real x_next[{nx}];", f"    {P}_real cx = 0;"]
    if law.anti_windup == "hanus":
        c += [
            f"    const {P}_real e = in[0] - in[1];  /* force error F_ref - F_l, N */",
            f"    {P}_real e_app;",
            f"    for (j = 0; j < {nx}; ++j) {{",
            f"        cx += {P}_C[0][j] * s->x[j];",
            "    }",
            f"    u = e * {P}_D[0][0];",
            "    u += cx;",
            "    s->u_raw = u;",
            "    u_s = u > s->u_max ? s->u_max : u;",
            "    u_s = u_s < -s->u_max ? -s->u_max : u_s;",
            f"    e_app = (u_s - cx) / {P}_D[0][0];  /* the error that gives the applied command */",
            f"    for (i = 0; i < {nx}; ++i) {{",
            f"        {P}_real acc = 0;",
            f"        for (j = 0; j < {nx}; ++j) {{",
            f"            acc += s->x[j] * {P}_A[i][j];",
            "        }",
            f"        acc += e_app * {P}_B[i][0];",
            "        x_next[i] = acc;",
            "    }",
        ]
    else:
        if nx:
            c += [
                f"    for (j = 0; j < {nx}; ++j) {{",
                f"        cx += {P}_C[0][j] * s->x[j];",
                "    }",
                "    u = cx;",
                f"    for (i = 0; i < {nx}; ++i) {{",
                f"        {P}_real acc = 0;",
                f"        for (j = 0; j < {nx}; ++j) {{",
                f"            acc += {P}_A[i][j] * s->x[j];",
                "        }",
                f"        for (j = 0; j < {ni}; ++j) {{",
                f"            acc += {P}_B[i][j] * in[j];",
                "        }",
                "        x_next[i] = acc;",
                "    }",
            ]
        else:
            c += ["    (void)i;"]
        c += [
            f"    for (j = 0; j < {ni}; ++j) {{",
            f"        u += {P}_D[0][j] * in[j];",
            "    }",
            "    s->u_raw = u;",
            "    u_s = u > s->u_max ? s->u_max : u;",
            "    u_s = u_s < -s->u_max ? -s->u_max : u_s;",
        ]
    if nx:
        c += [f"    for (i = 0; i < {nx}; ++i) {{", "        s->x[i] = x_next[i];", "    }"]
    c += ["    return u_s;", "}", ""]

    t = [
        f"/* {P}_test.c: replay an input trace through {P}_step and print the commands.",
        " *",
        f" * Usage: {P}_test [TRACE]   (default: standard input). A trace line holds the {ni} inputs",
        " * of one sample, comma or space separated (further columns are ignored); lines starting",
        " * with # are comments. Output per sample: u_saturated,u_unsaturated (N), 17 digits.",
        " */",
        "#include <stdio.h>",
        "#include <stdlib.h>",
        f'#include "{P}.h"',
        "",
        "int main(int argc, char **argv)",
        "{",
        "    FILE *f = stdin;",
        "    char line[8192];",
        f"    {P}_state s;",
        "    long n = 0;",
        "    if (argc > 1) {",
        '        f = fopen(argv[1], "r");',
        "        if (f == NULL) {",
        '            fprintf(stderr, "cannot open %s\\n", argv[1]);',
        "            return 2;",
        "        }",
        "    }",
        f"    {P}_init(&s);",
        "    while (fgets(line, sizeof line, f) != NULL) {",
        f"        {P}_real in[{G}_N_INPUTS];",
        f"        {P}_real u;",
        "        char *p = line;",
        "        int j;",
        "        while (*p == ' ' || *p == '\\t') {",
        "            ++p;",
        "        }",
        "        if (*p == '#' || *p == '\\n' || *p == '\\r' || *p == '\\0') {",
        "            continue;",
        "        }",
        f"        for (j = 0; j < {G}_N_INPUTS; ++j) {{",
        "            char *end;",
        "            double v = strtod(p, &end);",
        "            if (end == p) {",
        '                fprintf(stderr, "line %ld: expected %d numbers\\n", n + 1, ' + f"{G}_N_INPUTS);",
        "                return 2;",
        "            }",
        f"            in[j] = ({P}_real)v;",
        "            p = end;",
        "            while (*p == ',' || *p == ' ' || *p == '\\t') {",
        "                ++p;",
        "            }",
        "        }",
        f"        u = {P}_step(&s, in);",
        '        printf("%.17g,%.17g\\n", (double)u, (double)s.u_raw);',
        "        ++n;",
        "    }",
        "    if (f != stdin) {",
        "        fclose(f);",
        "    }",
        '    fprintf(stderr, "%ld samples\\n", n);',
        "    return 0;",
        "}",
        "",
    ]
    return {f"{P}.h": "\n".join(h), f"{P}.c": "\n".join(c), f"{P}_test.c": "\n".join(t)}
