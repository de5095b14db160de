"""Reading measured tables from CSV with one-line errors (the ripstitch pull records of
fitting.ripstitch, the wind series of wind.series and the atmosphere tables of
environment.table_file share it).

Every error is an instance of the caller's own ValueError subclass, and its message is
one line naming the file, the line, the column and the value.
"""

import csv
import io
import math
from collections.abc import Sequence
from pathlib import Path

from flighttrain import checks


def read_text(path: Path, error: type[ValueError], what: str) -> str:
    """The file's text (UTF-8, an optional BOM dropped); `what` names the expected kind
    (flighttrain.checks.read_text: the messages start with the file's name)."""
    return checks.read_text(path, what, error, head=str(path))


def records(
    text: str, name: str, error: type[ValueError], expected: str
) -> tuple[list[str], list[tuple[int, list[str]]]]:
    """The header and the non-blank data rows with their 1-based line numbers; `expected`
    says in the error what the header should name."""
    reader = csv.reader(io.StringIO(text))
    header: list[str] | None = None
    rows: list[tuple[int, list[str]]] = []
    try:
        for row in reader:
            if not any(cell.strip() for cell in row):
                continue
            if header is None:
                header = [cell.strip() for cell in row]
            else:
                rows.append((reader.line_num, row))
    except csv.Error as err:
        raise error(f"{name}: line {reader.line_num}: not valid CSV ({err})") from None
    if header is None:
        raise error(f"{name}: empty file; expected a header row naming {expected}")
    return header, rows


def column_index(
    header: list[str], name: str, columns: tuple[str, ...], error: type[ValueError]
) -> dict[str, int]:
    """Index of each of `columns` present in the header (a repeated one is an error)."""
    idx: dict[str, int] = {}
    for col in columns:
        hits = [i for i, h in enumerate(header) if h == col]
        if len(hits) > 1:
            raise error(f"{name}: column {col!r} appears {len(hits)} times in the header")
        if hits:
            idx[col] = hits[0]
    return idx


def header_shown(header: list[str]) -> str:
    """The first header cells, for an error message."""
    return ", ".join(repr(h[:30]) for h in header[:8]) + (", ..." * (len(header) > 8))


def number(
    cell: str, line: int, col: str, name: str, error: type[ValueError], gap_note: str = ""
) -> float:
    """A finite float from a cell; `gap_note` is appended to empty and non-finite errors."""
    text = cell.strip()
    where = f"{name}: line {line}, column {col!r}"
    if not text:
        raise error(f"{where}: empty cell{gap_note}")
    try:
        value = float(text)
    except ValueError:
        raise error(f"{where}: {text[:40]!r} is not a number") from None
    if not math.isfinite(value):
        raise error(f"{where}: {text[:40]!r} is not a finite number{gap_note}")
    return value


def blank_comments(text: str, prefix: str = "#") -> tuple[str, list[tuple[int, str]]]:
    """The text with each comment line (first non-blank character `prefix`) made blank, so
    that `records` still reports the file's own line numbers, and the comment lines with
    their 1-based numbers, the prefix and surrounding blanks removed."""
    lines = text.split("\n")
    comments: list[tuple[int, str]] = []
    for k, line in enumerate(lines):
        if line.lstrip().startswith(prefix):
            comments.append((k + 1, line.lstrip()[len(prefix) :].strip()))
            lines[k] = ""
    return "\n".join(lines), comments


def check_increasing(
    values: Sequence[float],
    lines: Sequence[int],
    col: str,
    name: str,
    error: type[ValueError],
    note: str = "",
) -> None:
    """Raise `error` at the first value of column `col` that does not exceed the one before
    (`lines`: their line numbers); `note` is appended to the message."""
    for k in range(1, len(values)):
        if not values[k] > values[k - 1]:
            raise error(
                f"{name}: line {lines[k]}, column {col!r}: {values[k]:g} does not exceed "
                f"the previous value {values[k - 1]:g} (line {lines[k - 1]}){note}"
            )
