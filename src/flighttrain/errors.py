"""The one exception family of bad input, and the "did you mean" hint its messages carry.

Every input that flighttrain refuses (a scenario, a sweep file, a wind or ripstitch CSV,
an environment table, a path, an argument of the API) raises a `ScenarioError` or a
subclass: a `ValueError` whose message is one line naming the field, the value and what
was expected. The command line prints it and exits 2.

This module imports nothing of ours, so that every layer can raise it.
"""

import difflib
from collections.abc import Iterable


class ScenarioError(ValueError):
    """Input that cannot be used; the message is one line naming field and value."""


def did_you_mean(word: str, choices: Iterable[str]) -> str:
    """`"; did you mean 'x'?"` for the closest of `choices` to `word`, or `""` if none is
    close (difflib's ratio of at least 0.6, its default cut-off)."""
    close = difflib.get_close_matches(word, [str(c) for c in choices], n=1)
    return f"; did you mean {close[0]!r}?" if close else ""
