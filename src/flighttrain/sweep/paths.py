"""Dotted paths into a scenario: `solver.t_end`, `train.tether.length`, `train.1.length`,
`train.balloon.inflation.times.1`, `wind.gusts.0.speed`.

A path walks the scenario's JSON-mode dump (`Scenario.model_dump(mode="json")`): a table
key at a mapping; at a list, an index (0 = first) or, for the train, an item's `name`.
Every step must exist in the base scenario; a field that is unset (None) there, such as
`wind.turbulence`, must first be given whole in the sweep file's `[set]` table.
"""

import copy
from typing import Any

from flighttrain.errors import did_you_mean


class PathError(ValueError):
    """A dotted path that does not address a field of the scenario (one line)."""


def _step(node: Any, part: str, walked: str) -> tuple[Any, str | int]:
    """The child of `node` named by `part`, and the key or index it sits at."""
    where = walked or "scenario"
    if isinstance(node, dict):
        if part not in node:
            raise PathError(
                f"{where} has no field {part!r}{did_you_mean(part, node)}; expected one of "
                f"{sorted(node)}"
            )
        return node[part], part
    if isinstance(node, list):
        if part.lstrip("-").isdigit():
            i = int(part)
            if not 0 <= i < len(node):
                raise PathError(f"{where} has {len(node)} items; index {i} is out of range")
            return node[i], i
        names = [it.get("name") for it in node if isinstance(it, dict)]
        if part in names:
            i = names.index(part)
            return node[i], i
        known = [str(n) for n in names if n is not None]
        raise PathError(
            f"{where} is a list: {part!r} is neither an index nor the name of an item "
            f"(names: {known}){did_you_mean(part, known)}"
        )
    if node is None:
        raise PathError(f"{where} is not set in the base scenario; give it whole in [set] first")
    raise PathError(f"{where} = {node!r} is a value, not a table or a list")


def _parent(data: dict[str, Any], path: str) -> tuple[Any, str | int]:
    """The container holding the last step of `path`, and that step's key or index."""
    parts = path.split(".")
    if not path or any(p == "" for p in parts):
        raise PathError("empty step in the path (expected names joined by '.')")
    node: Any = data
    walked = ""
    for part in parts[:-1]:
        node, _ = _step(node, part, walked)
        walked = f"{walked}.{part}" if walked else part
    _, key = _step(node, parts[-1], walked)
    return node, key


def get_path(data: dict[str, Any], path: str) -> Any:
    """The value at `path` in a scenario dump; PathError if it does not exist."""
    node, key = _parent(data, path)
    return node[key]


def set_path(data: dict[str, Any], path: str, value: Any) -> dict[str, Any]:
    """A deep copy of the scenario dump `data` with `value` at `path` (PathError if the
    path does not exist); `data` itself is not changed."""
    return set_paths(data, {path: value})


def set_paths(data: dict[str, Any], values: dict[str, Any]) -> dict[str, Any]:
    """`set_path` for each (path, value) in order, on one copy."""
    out = copy.deepcopy(data)
    for path, value in values.items():
        node, key = _parent(out, path)
        node[key] = copy.deepcopy(value)
    return out
