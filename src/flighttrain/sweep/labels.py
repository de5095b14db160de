"""Axis labels of a sweep's figures: each parameter's name and unit from the scenario
schema, each metric's from its column name.

The schema documents every field's unit in its `#:` comment, in square brackets
(`length: Positive  #: unstretched length [m]`), the same comments Sphinx reads. A
parameter's dotted path (`train.tether.length`) is walked through the schema's
pydantic models (a train step by the item's name in the base scenario) to the field,
and its comment's last bracket is the unit.
"""

import ast
import functools
import inspect
import io
import re
import tokenize
import typing
from typing import Any

from pydantic import BaseModel

from flighttrain.scenario import schema

#: metric column suffix -> unit (docs/sweep.md, "Metrics": names carry the unit)
_METRIC_UNITS = (
    ("_per_s", "1/s"),
    ("_arcsec", "arcsec"),
    ("_deg", "deg"),
    ("_N", "N"),
    ("_m", "m"),
    ("_s", "s"),
)


@functools.cache
def _field_comments(cls: type[BaseModel]) -> dict[str, str]:
    """field name -> the `#:` comment on its line or the lines just above it."""
    try:
        source = inspect.getsource(cls)
    except (OSError, TypeError):
        return {}
    source = inspect.cleandoc("\n" + source) if source.startswith((" ", "\t")) else source
    inline: dict[int, str] = {}  # after code on the same line
    alone: dict[int, str] = {}  # on a line of its own
    for tok in tokenize.generate_tokens(io.StringIO(source).readline):
        if tok.type == tokenize.COMMENT and tok.string.startswith("#:"):
            own = tok.line.strip().startswith("#")
            (alone if own else inline)[tok.start[0]] = tok.string[2:].strip()
    out: dict[str, str] = {}
    body = ast.parse(source).body[0]
    assert isinstance(body, ast.ClassDef)
    for node in body.body:
        if isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name):
            line = node.lineno
            text = [inline[line]] if line in inline else []
            above = line - 1
            while above in alone and line not in inline:
                text.insert(0, alone[above])
                above -= 1
            out[node.target.id] = " ".join(text)
    return out


def _model_in(annotation: Any) -> type[BaseModel] | None:
    """The pydantic model an annotation holds (directly, in a list, a union or Annotated)."""
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return annotation
    for arg in typing.get_args(annotation):
        found = _model_in(arg)
        if found is not None:
            return found
    return None


def _train_item_class(kind: str) -> type[BaseModel] | None:
    for cls in (*schema.BODY_TYPES, *schema.LINK_TYPES):
        if typing.get_args(cls.model_fields["type"].annotation) == (kind,):
            return cls
    return None


def field_doc(base: dict[str, Any], path: str) -> tuple[str, str]:
    """(field name, its schema comment) of the last field on a parameter's dotted path
    (a list index after it keeps that field); ("", "") if the path leaves the schema."""
    cls: type[BaseModel] | None = schema.Scenario
    node: Any = base
    name, doc, previous = "", "", ""
    for part in path.split("."):
        if isinstance(node, list):
            names = [it.get("name") if isinstance(it, dict) else None for it in node]
            k = names.index(part) if part in names else int(part) if part.isdigit() else -1
            if not 0 <= k < len(node):
                return "", ""
            node = node[k]
            if previous == "train" and isinstance(node, dict):
                cls = _train_item_class(str(node.get("type")))
            continue
        if cls is None or part not in cls.model_fields or not isinstance(node, dict):
            return "", ""
        field = cls.model_fields[part]
        name, doc, previous = part, _field_comments(cls).get(part, ""), part
        node = node.get(part)
        cls = _model_in(field.annotation)
    return name, doc


def unit_of(doc: str) -> str:
    """The last [bracketed] unit of a schema comment ("" if none)."""
    found = re.findall(r"\[([^\]]+)\]", doc)
    return found[-1] if found else ""


def parameter_label(base: dict[str, Any], path: str) -> str:
    """`tether length [m]`-style label of a dotted path: its steps in words (a train item
    by its name, a list index in brackets), the unit from the schema; the path itself
    where the schema is silent."""
    name, doc = field_doc(base, path)
    if not name:
        return path
    parts = path.split(".")
    words: list[str] = []
    for i, part in enumerate(parts):
        if i > 0 and parts[i - 1] == "train" and part.isdigit():
            words.append(str(base["train"][int(part)].get("name", part)))
        elif part.isdigit() and words:
            words[-1] += f"[{part}]"
        elif part not in _SECTIONS:
            words.append(part.replace("_", " "))
    unit = unit_of(doc)
    return " ".join(words) + (f" [{unit}]" if unit else "")


#: top-level tables whose name a label leaves out
_SECTIONS = ("train", "solver", "control")


def metric_label(column: str) -> str:
    """`peak tension, tether [N]`-style label of a metric column (docs/sweep.md)."""
    stem, _, link = column.partition(".")
    for suffix, unit in _METRIC_UNITS:
        if stem.endswith(suffix):
            words = stem[: -len(suffix)].replace("_", " ")
            return f"{words}{', ' + link if link else ''} [{unit}]"
    return stem.replace("_", " ") + (f", {link}" if link else "")
