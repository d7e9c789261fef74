"""``seasim models [--check] [--out DIR]``: write the committed MJCF models from the parameter dataclasses.

Every file under ``models/`` that seasim generates (the bench, ``models/sea_bench/``; the shipped exo
with the default adult, ``models/exo/``) is ``MjSpec.to_xml`` text of a generator
(:func:`seasim.rig.model.model_files`, :func:`seasim.exo.model.shipped.model_files`): this command
writes them (atomically), or with ``--check`` compares them and names each file that drifted (exit 1).
"""

from __future__ import annotations

from pathlib import Path

from ..atomic import write_text
from ..errors import SeasimError
from ..exo.model.shipped import model_files as exo_files
from ..rig.model import MODELS_DIR
from ..rig.model import model_files as bench_files

__all__ = ["register", "generated_files"]


def generated_files() -> dict[str, str]:
    """Every generated model file, by its path relative to ``models/``."""
    out = {f"sea_bench/{name}": text for name, text in bench_files().items()}
    out.update({f"exo/{name}": text for name, text in exo_files().items()})
    return out


def register(sub) -> None:
    parser = sub.add_parser(
        "models", help="write (or --check) the committed MJCF models from the parameter dataclasses"
    )
    parser.add_argument("--check", action="store_true", help="compare instead of writing; exit 1 naming what drifted")
    parser.add_argument(
        "--out", type=Path, default=None, metavar="DIR", help="the models folder (default: the repository's models/)"
    )
    parser.set_defaults(func=_handler)


def _handler(args) -> int:
    root = Path(args.out) if args.out is not None else MODELS_DIR
    if not root.is_dir():
        raise SeasimError("--out", str(root), "an existing models folder (with sea_bench/ and exo/)")
    files = generated_files()
    if args.check:
        drifted = [name for name, text in files.items() if _read(root / name) != text]
        for name in drifted:
            print(f"seasim models: {root / name} is not what the generator writes (run seasim models)")
        if not drifted:
            print(f"seasim models: {len(files)} files in {root} are what the generators write")
        return 1 if drifted else 0
    for name, text in files.items():
        (root / name).parent.mkdir(parents=True, exist_ok=True)
        write_text(root / name, text)
    print(f"seasim models: wrote {len(files)} files in {root}")
    return 0


def _read(path: Path) -> str | None:
    try:
        return path.read_text()
    except OSError:
        return None
