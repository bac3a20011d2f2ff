"""The one formatter for problems found in input files (gait, swimmer, field, run, sweep).

Every problem reads ``SOURCE: field 'PATH' = VALUE: PROBLEM``; an unknown key adds the closest
allowed key (``did you mean 'lengths'?``) and the keys allowed at that place, found by walking
the pydantic schema.  Up to three problems of one file are joined by ``; `` so that a message
stays on one line.

The schemas' numbers are :data:`Real` and :data:`Integer`: a TOML boolean (``duration =
true``) or a quoted string (``cycles = "2"``) is refused where a number is expected, instead
of pydantic's lax reading of ``true`` as ``1``.
"""

from __future__ import annotations

import typing
from typing import Annotated, Any

from pydantic import BaseModel, BeforeValidator, TypeAdapter, ValidationError

from geoswim.core.errors import GeoswimError
from geoswim.core.validate import suggest

__all__ = [
    "Integer",
    "Real",
    "describe",
    "field_error",
    "field_path",
    "short",
    "validate",
]

#: Most problems of one file reported in one message.
MAX_PROBLEMS = 3


def _number_only(value: Any) -> Any:
    """Refuse booleans and strings where a schema expects a number (pydantic would read
    ``true`` as 1 and ``"2"`` as 2)."""
    if isinstance(value, bool):
        raise ValueError(f"must be a number, not the boolean {str(value).lower()}")
    if isinstance(value, str | bytes):
        raise ValueError("must be a number, not a string (remove the quotes)")
    return value


#: A real number in a configuration schema (an integer is accepted; booleans and strings not).
Real = Annotated[float, BeforeValidator(_number_only)]
#: An integer in a configuration schema (a whole float such as ``100.0`` is accepted; booleans
#: and strings not).
Integer = Annotated[int, BeforeValidator(_number_only)]


def short(value: Any, limit: int = 80) -> str:
    """``repr(value)``, cut to ``limit`` characters."""
    r = repr(value)
    return r if len(r) <= limit else r[: limit - 3] + "..."


def _models(tp: Any) -> list[Any]:
    """The leaves of an annotation through ``Annotated`` and unions: models, lists, dicts."""
    origin = typing.get_origin(tp)
    if origin is typing.Annotated:
        return _models(typing.get_args(tp)[0])
    if origin in (list, tuple, dict):
        return [tp]
    if isinstance(tp, type) and issubclass(tp, BaseModel):
        return [tp]
    return [leaf for arg in typing.get_args(tp) for leaf in _models(arg)]


def _tag(model: type[BaseModel]) -> tuple[Any, ...]:
    """The literal values of a tagged model's ``type`` field (empty if untagged)."""
    field = model.model_fields.get("type")
    return typing.get_args(field.annotation) if field is not None else ()


def _walk(root: Any, loc: tuple[Any, ...]) -> tuple[list[type[BaseModel]], set[str]]:
    """The models that hold the table at ``loc`` below ``root``, and the union tags passed."""
    leaves = _models(root)
    tags: set[str] = set()
    for part in loc:
        models = [m for m in leaves if isinstance(m, type) and issubclass(m, BaseModel)]
        tagged = [m for m in models if part in _tag(m) and part not in m.model_fields]
        if tagged:
            leaves = tagged
            tags.add(str(part))
            continue
        nxt: list[Any] = []
        for leaf in leaves:
            origin = typing.get_origin(leaf)
            if isinstance(leaf, type) and issubclass(leaf, BaseModel):
                if part in leaf.model_fields:
                    nxt += _models(leaf.model_fields[part].annotation)
            elif origin in (list, tuple) and isinstance(part, int):
                nxt += [m for a in typing.get_args(leaf)[:1] for m in _models(a)]
            elif origin is dict and isinstance(part, str):
                nxt += [m for a in typing.get_args(leaf)[1:] for m in _models(a)]
        leaves = nxt
    return [m for m in leaves if isinstance(m, type) and issubclass(m, BaseModel)], tags


def _allowed_keys(root: Any, loc: tuple[Any, ...]) -> list[str]:
    """Keys allowed in the table at ``loc`` below the model or union ``root``."""
    return sorted({k for m in _walk(root, loc)[0] for k in m.model_fields})


def _union_tags(root: Any, loc: tuple[Any, ...]) -> list[str]:
    """The ``type`` values a tagged union at ``loc`` accepts."""
    field_models = _walk(root, loc)[0]
    return sorted({str(t) for m in field_models for t in _tag(m)})


def field_path(loc: tuple[Any, ...], skip: frozenset[str] | set[str] = frozenset()) -> str:
    """``a.b[0].c`` from a location tuple (the union tags in ``skip`` left out)."""
    out = ""
    for part in loc:
        if isinstance(part, int):
            out += f"[{part}]"
        elif part not in skip:
            out += f".{part}" if out else str(part)
    return out or "(top level)"


def field_error(source: str, path: str, value: Any, problem: str) -> GeoswimError:
    """The error ``SOURCE: field 'PATH' = VALUE: PROBLEM``."""
    return GeoswimError(f"{source}: field '{path}' = {short(value)}: {problem}")


def describe(err: ValidationError, source: str, root: Any, prefix: tuple[Any, ...] = ()) -> str:
    """Up to :data:`MAX_PROBLEMS` problems of ``err`` (raised validating against the schema
    ``root``, a model or a union of models, found at ``prefix`` in ``source``), each as
    ``SOURCE: field 'PATH' = VALUE: PROBLEM``, joined by ``; ``."""
    lines = []
    for e in err.errors()[:MAX_PROBLEMS]:
        loc = tuple(e["loc"])
        tags = _walk(root, loc)[1]
        path = field_path((*prefix, *loc), tags)
        if e["type"] == "extra_forbidden":
            allowed = _allowed_keys(root, loc[:-1])
            lines.append(
                f"{source}: field '{path}' = {short(e['input'])}: unknown key"
                f"{suggest(str(loc[-1]), allowed)}; allowed keys here: {', '.join(allowed)}"
            )
        elif e["type"] == "missing":
            allowed = _allowed_keys(root, loc[:-1])
            lines.append(
                f"{source}: field '{path}' is missing: it is required (keys here: "
                f"{', '.join(allowed)})"
            )
        elif e["type"] == "union_tag_not_found":
            lines.append(
                f"{source}: field '{path}' has no 'type': give type = one of "
                f"{', '.join(_union_tags(root, loc))}"
            )
        else:
            msg = e["msg"].removeprefix("Value error, ")
            if e["type"] == "finite_number":
                msg = "must be a finite number"
            if not loc:  # a check of the whole table: its message names the fields
                lines.append(f"{source}: {msg}" if not prefix else f"{source}: {path}: {msg}")
            else:
                lines.append(f"{source}: field '{path}' = {short(e['input'], 60)}: {msg}")
    return "; ".join(lines)


def validate(schema: Any, data: Any, source: str, prefix: tuple[Any, ...] = ()) -> Any:
    """``data`` validated against ``schema`` (a model or an annotated union); problems are
    one :class:`GeoswimError` worded by :func:`describe`."""
    try:
        return TypeAdapter(schema).validate_python(data)
    except ValidationError as err:
        raise GeoswimError(describe(err, source, schema, prefix)) from None
