"""The one door from an input's text into generated C: comment-safe and string-safe text, C identifiers.

Every value that reaches generated C from an input (a controller file's provenance, a prefix, an
input name, a unit) passes :func:`c_text` or :func:`c_identifier` (docs/reliability.md, "Controller
files are data, never code"); tests/native/test_c_text.py checks the guarantee with the C
preprocessor over arbitrary text.
"""

from __future__ import annotations

import re

from ..errors import SeasimError

__all__ = ["c_text", "c_identifier", "C_KEYWORDS", "MAX_IDENTIFIER"]

C_KEYWORDS = frozenset(
    "auto break case char const continue default do double else enum extern float for goto if inline int "
    "long register restrict return short signed sizeof static struct switch typedef union unsigned void "
    "volatile while _Bool _Complex _Imaginary".split()
)
"""The C99 keywords (never an identifier from an input)."""

_IDENTIFIER = re.compile(r"[A-Za-z][A-Za-z0-9]*(?:_[A-Za-z0-9]+)*\Z")
MAX_IDENTIFIER = 40
"""Longest identifier (prefix) taken from an input: C99 keeps 63 significant characters of an
internal name and 31 of an external one; the generated names add up to 12 characters to it."""

_PAIRED = frozenset("*/?")
"""Characters that start or end a comment (``/*``, ``*/``, ``//``) or a trigraph (``??x``) in a pair."""


def _escape(ch: str) -> str:
    code = ord(ch)
    if code < 0x80:
        return f"\\x{code:02x}"
    return f"\\u{code:04x}" if code < 0x10000 else f"\\U{code:08x}"


def c_text(value: object, where: str = "comment") -> str:
    """``value`` (any text from an input) encoded for generated C: the one door into C text.

    ``where="comment"``: text to place inside a ``/* ... */`` comment (or after ``//``) anywhere on
    one line, beside any other text. Printable ASCII is kept as is, except that ``\\`` and every
    ``*``, ``/`` or ``?`` that is at either end of the text or next to another of these three are
    written as ``\\xHH``; every other character (newlines, control characters, NUL, non-ASCII) is
    ``\\xHH``, ``\\uHHHH`` or ``\\UHHHHHHHH``. The result is printable ASCII without a newline,
    a backslash at its end, ``*/``, ``/*``, ``//`` or ``??``, and neither starts nor ends with
    ``*``, ``/`` or ``?``: it cannot close the comment, open another, splice a line or form a
    trigraph, whatever surrounds it. The encoding is reversible (``\\`` is always escaped).

    ``where="string"``: a complete C string literal (with its quotes) whose bytes are the UTF-8 of
    ``value``: ``\\"``, ``\\\\``, ``\\?`` (no trigraph), ``\\n`` and three-digit octal escapes
    for every other byte outside printable ASCII.
    """
    text = str(value)
    if where == "string":
        out = []
        for byte in text.encode("utf-8", "surrogatepass"):
            ch = chr(byte)
            if ch in '"\\?':
                out.append("\\" + ch)
            elif ch == "\n":
                out.append("\\n")
            elif 0x20 <= byte < 0x7F:
                out.append(ch)
            else:
                out.append(f"\\{byte:03o}")
        return '"' + "".join(out) + '"'
    if where != "comment":
        raise ValueError(f"c_text: where must be 'comment' or 'string', not {where!r}")
    out = []
    last = len(text) - 1
    for i, ch in enumerate(text):
        if ch in _PAIRED:
            lone = 0 < i < last and text[i - 1] not in _PAIRED and text[i + 1] not in _PAIRED
            out.append(ch if lone else _escape(ch))
        elif " " <= ch <= "~" and ch != "\\":
            out.append(ch)
        else:
            out.append(_escape(ch))
    return "".join(out)


def c_identifier(name: object, option: str) -> str:
    """``name`` if it is a C identifier safe to build names from, else a :class:`SeasimError` naming ``option``.

    Allowed: an ASCII letter, then letters and digits with single underscores between them: no
    leading underscore (``_X`` names are reserved to the implementation), no ``__`` (reserved too),
    no trailing one (``NAME_H`` would hold ``__``); at most :data:`MAX_IDENTIFIER` characters, not
    a C keyword.
    """
    ok = (
        isinstance(name, str)
        and len(name) <= MAX_IDENTIFIER
        and _IDENTIFIER.match(name) is not None
        and name not in C_KEYWORDS
    )
    if not ok:
        raise SeasimError(
            option,
            name,
            f"a C identifier: an ASCII letter, then letters and digits with single underscores "
            f"between them, at most {MAX_IDENTIFIER} characters, not a C keyword",
        )
    return name
