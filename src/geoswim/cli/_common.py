"""Helpers shared by the CLI modules: JSON output and input checks."""

from __future__ import annotations

import json
from pathlib import Path
from typing import TYPE_CHECKING, Any

from geoswim.core import validate
from geoswim.core.errors import GeoswimError

if TYPE_CHECKING:
    from geoswim.core.plotting import PlotResult
    from geoswim.core.units import LengthUnit

__all__ = [
    "check_option_arity",
    "emit_json",
    "finite",
    "length_unit_option",
    "output_path",
    "save_figure",
]


def _is_option(token: str) -> bool:
    """``--json`` or ``-x`` is an option; ``-3`` or ``-1e-3`` is a negative number."""
    if not token.startswith("-") or token == "-":
        return False
    try:
        float(token)
    except ValueError:
        return True
    return False


def check_option_arity(command: Any, args: list[str]) -> None:
    """Refuse an option of several values (``--target X Y Z``) followed by fewer values than
    it takes before the next option, with a message that says so (rather than letting the
    parser read ``--json`` as the missing number).  ``command`` is the click command tree."""
    args = list(args)
    i = 0
    while hasattr(command, "commands") and i < len(args):  # walk down to the subcommand
        tok = args[i]
        if tok.startswith("-"):
            opt = next((p for p in command.params if tok.split("=")[0] in p.opts), None)
            takes = 0 if opt is None or getattr(opt, "is_flag", False) or "=" in tok else 1
            i += 1 + takes
            continue
        sub = command.commands.get(tok)
        if sub is None:
            return
        command, i = sub, i + 1
    opts = {name: p for p in getattr(command, "params", []) for name in getattr(p, "opts", [])}
    while i < len(args):
        tok = args[i]
        if tok == "--":
            return
        p = opts.get(tok)
        n = getattr(p, "nargs", 1) if p is not None else 1
        if p is not None and n > 1:
            vals = args[i + 1 : i + 1 + n]
            got = next((k for k, v in enumerate(vals) if _is_option(v)), len(vals))
            if got < n:
                raise GeoswimError(f"{tok} takes {n} numbers, got {got}")
            i += 1 + n
            continue
        i += 1


def emit_json(obj: Any) -> None:
    """Print ``obj`` as JSON on stdout."""
    from geoswim.core.jsonio import to_jsonable

    print(json.dumps(to_jsonable(obj), indent=2))


def finite(name: str, *values: float) -> None:
    """Refuse NaN or infinite numbers with a message naming the option
    (:func:`geoswim.core.validate.finite` on each value)."""
    for v in values:
        validate.finite(name, v)


def length_unit_option(value: str) -> LengthUnit:
    """``--length-unit VALUE`` as one of :data:`~geoswim.core.units.LENGTH_UNITS`, or a
    one-line error listing them."""
    from geoswim.core.units import LENGTH_UNITS
    from geoswim.core.validate import choice

    return LENGTH_UNITS[LENGTH_UNITS.index(choice("--length-unit", value, LENGTH_UNITS))]


def output_path(option: str, path: Path | None, suffixes: tuple[str, ...] = ()) -> Path | None:
    """Check an output path before any computation: its folder exists and its suffix fits."""
    if path is None:
        return None
    path = Path(path)
    if suffixes and path.suffix.lower() not in suffixes:
        raise GeoswimError(f"{option} {path}: expected a file ending in {' or '.join(suffixes)}")
    parent = path.parent if str(path.parent) else Path(".")
    if not parent.is_dir():
        up = parent
        while not up.exists() and up != up.parent:
            up = up.parent
        if up.exists() and not up.is_dir():
            raise GeoswimError(f"{option} {path}: {up} is a file, not a folder")
        raise GeoswimError(f"{option} {path}: folder {parent} does not exist")
    if path.is_dir():
        raise GeoswimError(f"{option} {path} is a folder: give a file name")
    return path


def save_figure(result: PlotResult, path: Path, dpi: int = 120) -> None:
    """Write a plot function's figure to ``path`` (atomically) and close it."""
    import matplotlib.pyplot as plt

    result.save(path, dpi=dpi)
    plt.close(result.figure)


def print_fields(fields: dict[str, Any]) -> None:
    """Print a summary as ``key: value`` lines, numbers rounded to 6 decimals."""
    import numpy as np

    for k, v in fields.items():
        try:
            shown = v if isinstance(v, str | bool) or v is None else np.round(v, 6)
        except (TypeError, ValueError):  # lists of labels, mixed records
            shown = v
        print(f"{k}: {shown}")
