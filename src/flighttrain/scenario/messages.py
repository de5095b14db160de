"""One line from a pydantic ValidationError: the field's location, the value and what was
expected, the unknown key with its closest valid key.

Shared by the scenario loader and the sweep file (any strict schema): `one_line(err,
Model)` walks `Model`'s fields along the error's location, so that the union tags
pydantic inserts there (`rigid_gondola`, `constrained-float`, `literal['float']`) are
left out and an unknown key is compared with the keys valid at its place.
"""

import typing
from typing import Any

from pydantic import BaseModel, ValidationError
from pydantic_core import ErrorDetails

from flighttrain.errors import did_you_mean

#: error types that say "not this kind of value" rather than what is wrong with it
_TABLE = {"model_type", "model_attributes_type", "dict_type"}
#: the longest value quoted in a message [characters]
_VALUE_CHARS = 60


def _models(annotation: Any) -> list[type[BaseModel]]:
    """The model classes an annotation can hold (through lists, unions, Annotated)."""
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return [annotation]
    out: list[type[BaseModel]] = []
    for arg in typing.get_args(annotation):
        out += _models(arg)
    return out


def _tag(cls: type[BaseModel]) -> str | None:
    """The discriminator value of a train item class (its `type` literal)."""
    field = cls.model_fields.get("type")
    if field is None:
        return None
    args = typing.get_args(field.annotation)
    return str(args[0]) if len(args) == 1 else None


def _is_union_tag(part: str) -> bool:
    """A location part pydantic adds for a union member, not a key of the input."""
    return "[" in part or part.startswith(("constrained-", "function-")) or part in _BUILTIN_TAGS


_BUILTIN_TAGS = {"float", "int", "str", "bool", "none", "list", "dict", "tuple"}


class _Walk:
    """A location walked through the schema: the user's spelling of it (`train[0].mass`),
    the candidate model classes at its end, and where the first union tag sat."""

    def __init__(self, root: type[BaseModel], loc: tuple[int | str, ...]) -> None:
        self.where = ""
        self.models: list[type[BaseModel]] = [root]
        self.union_at: int | None = None  #: index in loc of the first union-member tag
        for k, part in enumerate(loc):
            self._step(k, part)

    def _add(self, text: str) -> None:
        self.where += text if text.startswith("[") or not self.where else f".{text}"

    def _step(self, k: int, part: int | str) -> None:
        if isinstance(part, int):
            self._add(f"[{part}]")
            return
        fields = {n: f for m in self.models for n, f in m.model_fields.items()}
        if part in fields:
            self._add(part)
            owners = [m for m in self.models if part in m.model_fields]
            self.models = [c for m in owners for c in _field(m, part)]
            return
        picked = [m for m in self.models if _tag(m) == part]
        if picked:  # a discriminated union's tag: the class of this item
            self.models = picked
        elif _is_union_tag(part):
            if self.union_at is None:
                self.union_at = k
        else:  # a key of a mapping (a link's name in metrics.strength, say)
            self._add(part)
            self.models = []

    def keys(self) -> list[str]:
        """The keys valid at this location."""
        return sorted({n for m in self.models for n in m.model_fields})


def _field(model: type[BaseModel], name: str) -> list[type[BaseModel]]:
    return _models(model.model_fields[name].annotation)


def _mismatch(e: ErrorDetails) -> bool:
    """An error that says "not this member of a union" rather than what is wrong."""
    return e["type"] == "literal_error" or e["type"].endswith("_type")


def _value(v: Any) -> str:
    if isinstance(v, dict):
        return "a table"
    text = repr(v)
    return text if len(text) <= _VALUE_CHARS else text[: _VALUE_CHARS - 3] + "..."


def _msg(e: ErrorDetails) -> str:
    if e["type"] in _TABLE:
        return "Input should be a table"
    msg = e["msg"].removeprefix("Value error, ")
    # TOML's words, not Python's
    return msg.replace("a valid tuple", "an array").replace("a valid list", "an array")


def _pick(errors: list[ErrorDetails]) -> ErrorDetails:
    """The error to report: an unknown key first (a misspelt key also makes the right
    one missing, and the misspelling is the news), else the first."""
    for e in errors:
        if e["type"] == "extra_forbidden":
            return e
    return errors[0]


def _union(root: type[BaseModel], first: ErrorDetails, errors: list[ErrorDetails]) -> str:
    """One line for a value no member of a union takes: the member that got furthest
    (the user's evident intent) or, if none did, every member's expectation."""
    walk = _Walk(root, tuple(first["loc"]))
    assert walk.union_at is not None
    base = tuple(first["loc"][: walk.union_at])
    members = [e for e in errors if tuple(e["loc"][: len(base)]) == base]
    meant = [e for e in members if len(e["loc"]) > len(base) + 1 or not _mismatch(e)]
    if meant:
        e = max(meant, key=lambda e: len(e["loc"]))
        w = _Walk(root, tuple(e["loc"]))
        return f"{w.where} = {_value(e['input'])}: {_msg(e)}"
    where = _Walk(root, base).where
    wanted = " or ".join(dict.fromkeys(_msg(e).removeprefix("Input should be ") for e in members))
    return f"{where} = {_value(first['input'])}: Input should be {wanted}"


def one_line(err: ValidationError, root: type[BaseModel], *, whole: str = "scenario") -> str:
    """One line naming the field, the value and what was expected for `err`, raised by
    validating input against `root`; `whole` names the input where the location is
    empty."""
    errors = err.errors()
    e = _pick(errors)
    loc = tuple(e["loc"])
    kind = e["type"]
    if kind == "extra_forbidden":
        walk = _Walk(root, loc[:-1])
        key = str(loc[-1])
        where = f"{walk.where}.{key}" if walk.where else key
        hint = did_you_mean(key, walk.keys())
        if isinstance(e["input"], dict):
            return f"{where}: unknown table{hint}"
        return f"{where}: unknown field (value {_value(e['input'])}){hint}"
    walk = _Walk(root, loc)
    where = walk.where or whole
    if walk.union_at is not None:
        return _union(root, e, errors)
    if kind == "missing":
        return f"{where}: missing required field"
    if kind == "union_tag_invalid":
        ctx = e.get("ctx", {})
        tags = [t.strip(" '") for t in str(ctx.get("expected_tags", "")).split(",")]
        tag = str(ctx.get("tag", ""))
        return (
            f"{where}.type = {tag!r}: unknown type; expected one of {', '.join(tags)}"
            f"{did_you_mean(tag, tags)}"
        )
    if kind == "union_tag_not_found":
        return f"{where}.type: missing required field (the kind of body or link)"
    msg = _msg(e)
    if isinstance(e.get("input"), dict | list) and not _mismatch(e):
        # a check across fields: its message names the fields and values itself
        return msg if " = " in msg or msg.startswith(("train", "release")) else f"{where}: {msg}"
    return f"{where} = {_value(e.get('input'))}: {msg}"
