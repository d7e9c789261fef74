"""Options dataclasses and the argparse parser derived from them (one source for CLI and Python).

A scenario's options are a frozen, keyword-only dataclass whose fields are made with
:func:`opt`: a default and a help text giving the unit and the allowed range, optionally the
``choices`` and a ``metavar``. :func:`add_arguments` turns the fields into argparse options
(``--field-name``, the field's default, type from its annotation) and :func:`from_namespace`
turns a parsed namespace back into the dataclass, so ``seasim run NAME --help`` and
``NAME.run(NameOptions(...))`` cannot disagree.

Type mapping (annotation -> argparse): ``float``, ``int``, ``str``, ``Path`` (and ``X | None``,
default None) -> ``type=X``; ``bool`` -> ``store_true`` when the default is False, else
``--flag/--no-flag``; ``tuple[float, ...]`` -> comma-separated numbers (``400,400,200``).
"""

from __future__ import annotations

import argparse
import dataclasses
import math
import types
import typing

from ..errors import SeasimError

__all__ = ["opt", "options_class", "add_arguments", "from_namespace", "flag_of", "check_finite"]


def opt(default, help: str, *, choices: tuple | None = None, metavar: str | None = None, group: str | None = None):
    """A dataclass field with its CLI metadata.

    Parameters
    ----------
    default : object
        The default (immutable: numbers, strings, tuples, None).
    help : str
        Meaning, unit and allowed range; the ``--help`` text and the field's documentation.
    choices : tuple, optional
        The allowed values (argparse ``choices``).
    metavar : str, optional
        Placeholder shown in ``--help``.
    group : str, optional
        Title of the ``--help`` section the option is listed in.
    """
    return dataclasses.field(
        default=default, metadata={"help": help, "choices": choices, "metavar": metavar, "group": group}
    )


def options_class(cls):
    """Make ``cls`` a frozen keyword-only dataclass and list its fields (help texts) in its docstring."""
    cls = dataclasses.dataclass(frozen=True, kw_only=True)(cls)
    lines = ["", "", "Attributes", "----------"]
    for f in dataclasses.fields(cls):
        lines += [f"{f.name} : {f.type}", f"    {f.metadata.get('help', '')}; default {f.default!r}."]
    cls.__doc__ = (cls.__doc__ or cls.__name__).rstrip() + "\n".join(lines) + "\n"
    return cls


def flag_of(name: str) -> str:
    """The CLI flag of field ``name``: ``rerun_save`` -> ``--rerun-save``."""
    return "--" + name.replace("_", "-")


def check_finite(obj, *names: str) -> None:
    """Raise the one-line error for the first of the fields ``names`` of ``obj`` that is not a finite number."""
    for name in names:
        value = getattr(obj, name)
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
            raise SeasimError(flag_of(name), value, "a finite number")


def _base_type(annotation):
    """``(type, optional)`` of an annotation: ``float | None`` -> ``(float, True)``."""
    args = typing.get_args(annotation)
    if typing.get_origin(annotation) in (typing.Union, types.UnionType) and type(None) in args:
        rest = [a for a in args if a is not type(None)]
        return rest[0], True
    return annotation, False


def _comma_numbers(flag: str):
    def parse(text: str) -> tuple[float, ...]:
        try:
            values = tuple(float(x) for x in str(text).split(","))
        except ValueError:
            raise argparse.ArgumentTypeError(
                f"{flag} = {text!r} is invalid: allowed comma-separated numbers, e.g. 400,400,200"
            ) from None
        return values

    parse.__name__ = "numbers"
    return parse


def _show(value) -> str:
    if isinstance(value, tuple):
        return ",".join(f"{v:g}" for v in value)
    return f"{value:g}" if isinstance(value, float) else str(value)


def add_arguments(parser: argparse.ArgumentParser, cls) -> None:
    """Add one option per field of the options dataclass ``cls`` to ``parser``."""
    hints = typing.get_type_hints(cls)
    groups: dict[str | None, object] = {None: parser}
    for f in dataclasses.fields(cls):
        meta = f.metadata
        title = meta.get("group")
        if title not in groups:
            groups[title] = parser.add_argument_group(title)
        target = groups[title]
        kind, _ = _base_type(hints[f.name])
        flag = flag_of(f.name)
        kw = {"dest": f.name, "default": f.default}
        text = meta.get("help", "")
        if kind is bool:
            kw["action"] = argparse.BooleanOptionalAction if f.default else "store_true"
            text += " (default on)" if f.default else ""
        else:
            if typing.get_origin(kind) is tuple:
                kw["type"] = _comma_numbers(flag)
            else:
                kw["type"] = kind
            if meta.get("choices") is not None:
                kw["choices"] = meta["choices"]
            if meta.get("metavar") is not None:
                kw["metavar"] = meta["metavar"]
            if f.default is not None:
                text += f" (default {_show(f.default)})"
        target.add_argument(flag, help=text.replace("%", "%%"), **kw)


def from_namespace(cls, namespace: argparse.Namespace):
    """The options dataclass ``cls`` with the values of a namespace parsed by :func:`add_arguments`."""
    values = vars(namespace)
    return cls(**{f.name: values[f.name] for f in dataclasses.fields(cls)})
