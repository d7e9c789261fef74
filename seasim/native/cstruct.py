"""One field list, two views: a C ``typedef struct`` and the matching :class:`ctypes.Structure`.

The native loop hands C its arrays and settings through structs; writing the C declaration and
the ctypes class from the same list means they cannot drift apart. Field kinds:

``f8`` double, ``i8`` int64_t, ``pf8`` double * (read), ``wf8`` double * (C writes into the
array itself, which must be C-contiguous float64: never a copy), ``pi8`` int64_t *, ``ptr`` void *, and
``("fn", "C declarator with %s for the name")`` for a function pointer (a ``c_void_p`` in Python).
Arrays are passed by address (:func:`pointer_to`): C reads and writes numpy's own memory.
The struct and field names must be C identifiers (:func:`seasim.native.c_text.c_identifier`) and
every comment reaches the C text through :func:`seasim.native.c_text.c_text`.
"""

from __future__ import annotations

import ctypes

import numpy as np

from .c_text import c_identifier, c_text

__all__ = ["Struct", "pointer_to"]

_CTYPES = {
    "f8": ctypes.c_double,
    "i8": ctypes.c_int64,
    "pf8": ctypes.c_void_p,
    "pi8": ctypes.c_void_p,
    "wf8": ctypes.c_void_p,
    "ptr": ctypes.c_void_p,
}
_CDECL = {
    "f8": "double %s",
    "i8": "int64_t %s",
    "pf8": "double *%s",
    "pi8": "int64_t *%s",
    "wf8": "double *%s",
    "ptr": "void *%s",
}


class Struct:
    """A C struct ``name`` with ``fields`` = ``[(field name, kind, comment), ...]``."""

    def __init__(self, name: str, fields):
        self.name, self.fields = c_identifier(name, "Struct name"), list(fields)
        members = []
        for fname, kind, _ in self.fields:
            c_identifier(fname, f"{name} field")
            members.append((fname, ctypes.c_void_p if isinstance(kind, tuple) else _CTYPES[kind]))
        self.ctype = type(name, (ctypes.Structure,), {"_fields_": members})

    def c_typedef(self) -> str:
        """The C declaration (needs ``<stdint.h>``)."""
        lines = ["typedef struct {"]
        for fname, kind, comment in self.fields:
            decl = (kind[1] if isinstance(kind, tuple) else _CDECL[kind]) % fname
            lines.append(f"    {decl};  /* {c_text(comment)} */")
        lines.append(f"}} {self.name};")
        return "\n".join(lines)

    def make(self, keep: list, **values):
        """A filled instance; numpy arrays become pointers and are appended to ``keep`` (kept alive)."""
        s = self.ctype()
        for fname, kind, _ in self.fields:
            if fname not in values:
                continue
            v = values[fname]
            if kind == "wf8":
                if not (
                    isinstance(v, np.ndarray) and v.dtype == np.float64 and v.flags.c_contiguous and v.flags.writeable
                ):
                    raise TypeError(
                        f"{self.name}.{fname}: C writes here, so it needs a C-contiguous "
                        f"writable float64 array, not {type(v).__name__}"
                    )
                keep.append(v)
                v = v.ctypes.data if v.size else None
            elif kind in ("pf8", "pi8"):
                v = pointer_to(v, np.float64 if kind == "pf8" else np.int64, keep)
            setattr(s, fname, v)
        return s


def pointer_to(arr, dtype, keep: list) -> int | None:
    """Address of ``arr``'s data, which must already be C-contiguous ``dtype`` (no silent copy); None -> NULL."""
    if arr is None:
        return None
    if not (isinstance(arr, np.ndarray) and arr.dtype == dtype and arr.flags.c_contiguous):
        arr = np.ascontiguousarray(arr, dtype=dtype)  # a read-only input: a private copy is fine
    keep.append(arr)
    return arr.ctypes.data if arr.size else None
