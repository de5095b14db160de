"""Up-front checks every entry point shares: input files, output paths and the memory a
run may take. Each refuses with one line, as an instance of the caller's own error class
(a `flighttrain.ScenarioError` subclass, or one the caller names), before anything is
created or allocated.

Output paths: a folder or file that does not exist yet must be creatable: its nearest
existing ancestor a folder, writable, and every new name within the file system's
limits (NAME_MAX, PATH_MAX); one that exists must be of the right kind.
"""

import math
import os
from pathlib import Path

from flighttrain.errors import ScenarioError

#: the largest text file read as a scenario, sweep file or table [bytes]: far above any
#: hand-written file, far below what would fill the memory
MAX_TEXT_BYTES = 64 * 2**20
#: the share of the machine's physical memory one run's results may need
MEMORY_SHARE = 0.5


def _show(path: Path) -> str:
    return repr(str(path))


def read_text(
    path: Path,
    what: str,
    error: type[ValueError] = ScenarioError,
    head: str | None = None,
    max_bytes: int = MAX_TEXT_BYTES,
) -> str:
    """The UTF-8 text of the file at `path` (a BOM dropped). Refused, in one line that
    starts with `head` (default "WHAT: 'PATH'"): a missing file, a folder, a device or
    pipe, more than `max_bytes`, a binary file (a NUL byte) or bytes that are not UTF-8."""
    head = head if head is not None else f"{what}: {_show(path)}"
    size = check_input_file(path, what, error, head)
    if size > max_bytes:
        raise error(f"{head}: {size} bytes; a {what} has at most {max_bytes}")
    try:
        data = path.read_bytes()
    except OSError as err:
        raise error(f"{head}: cannot be read ({err.strerror})") from None
    if b"\0" in data:
        raise error(f"{head}: is a binary file, not a {what} (a NUL byte at {data.index(0)})")
    try:
        return data.decode("utf-8-sig")
    except UnicodeDecodeError as err:
        raise error(f"{head}: is not UTF-8 text (byte {err.start}); a {what} is text") from None


def check_input_file(
    path: Path, what: str, error: type[ValueError] = ScenarioError, head: str | None = None
) -> int:
    """Refuse (one line starting with `head`) a `path` that is missing, a folder, a device
    or a pipe, or unreadable; return its size [bytes]."""
    head = head if head is not None else f"{what}: {_show(path)}"
    try:
        if path.is_dir():
            raise error(f"{head}: is a folder, not a {what}")
        size = path.stat().st_size
        if not path.is_file():  # a device or a pipe: reading it might never end
            raise error(f"{head}: is not a regular file")
        if not os.access(path, os.R_OK):
            raise error(f"{head}: cannot be read (permission denied)")
    except FileNotFoundError:
        raise error(f"{head}: does not exist") from None
    except NotADirectoryError:
        raise error(f"{head}: does not exist (a parent is a file)") from None
    except OSError as err:
        raise error(f"{head}: cannot be read ({err.strerror})") from None
    return size


def _nearest_existing(path: Path) -> Path:
    """The path itself or its nearest ancestor that exists, as the user wrote it."""
    p = path
    while not os.path.lexists(p) and p != p.parent:
        p = p.parent
    return p


def _check_names(path: Path, what: str, error: type[ValueError]) -> None:
    """Every component within NAME_MAX and the whole within PATH_MAX of its file system."""
    anchor = _nearest_existing(path)
    base = anchor if anchor.is_dir() else anchor.parent
    try:
        name_max = os.pathconf(base, "PC_NAME_MAX")
        path_max = os.pathconf(base, "PC_PATH_MAX")
    except (OSError, ValueError):
        name_max, path_max = 255, 4096
    for part in path.parts:
        if len(os.fsencode(part)) > name_max:
            raise error(
                f"{what}: {_show(path)}: the name {part[:40]!r}... has {len(part)} "
                f"characters; at most {name_max} are allowed here"
            )
    if len(os.fsencode(str(path.absolute()))) >= path_max:
        raise error(f"{what}: {_show(path)} is longer than the {path_max} bytes a path may have")


def _check_parent(path: Path, what: str, error: type[ValueError]) -> None:
    """The nearest existing ancestor of a path to create is a writable folder."""
    anchor = _nearest_existing(path.parent if str(path.parent) else Path("."))
    if not anchor.is_dir():
        raise error(f"{what}: {_show(path)} cannot be created: {_show(anchor)} is a file")
    if not os.access(anchor, os.W_OK | os.X_OK):
        raise error(f"{what}: {_show(path)} cannot be created: {_show(anchor)} is not writable")


def check_output_folder(path: Path, what: str, error: type[ValueError] = ScenarioError) -> Path:
    """`path` is an existing writable folder, or one that can be created."""
    _check_names(path, what, error)
    if path.exists():
        if not path.is_dir():
            raise error(f"{what}: {_show(path)} is a file, not a folder")
        if not os.access(path, os.W_OK | os.X_OK):
            raise error(f"{what}: {_show(path)} is not writable")
        return path
    if path.is_symlink():
        raise error(f"{what}: {_show(path)} is a broken symbolic link")
    _check_parent(path, what, error)
    return path


def check_output_file(path: Path, what: str, error: type[ValueError] = ScenarioError) -> Path:
    """`path` names a file that can be written: not a folder, its folder writable or
    creatable."""
    _check_names(path, what, error)
    if path.is_dir():
        raise error(f"{what}: {_show(path)} is a folder, not a file")
    parent = path.parent if str(path.parent) else Path(".")
    if parent.exists():
        if not parent.is_dir():
            raise error(f"{what}: {_show(path)} cannot be created: {_show(parent)} is a file")
        if not os.access(parent, os.W_OK | os.X_OK):
            raise error(f"{what}: {_show(path)} cannot be written: {_show(parent)} is read-only")
        return path
    _check_parent(parent, what, error)
    return path


def check_times(option: str, times: list[float], t_end: float) -> None:
    """Times [s] given on the command line (figure snapshots) finite and within the run,
    [0, t_end]."""
    for t in times:
        if not 0.0 <= t <= t_end:
            raise ScenarioError(
                f"{option} {','.join(f'{v:g}' for v in times)}: {t:g} is not a time of the "
                f"run, [0, {t_end:g}] s (solver.t_end)"
            )


# --- memory ---------------------------------------------------------------------------------


def physical_memory() -> int:
    """The machine's physical memory [bytes] (8 GiB if the system does not say)."""
    try:
        return int(os.sysconf("SC_PAGE_SIZE")) * int(os.sysconf("SC_PHYS_PAGES"))
    except (OSError, ValueError):
        return 8 * 2**30


def memory_budget() -> int:
    """What one run's results may take [bytes]: MEMORY_SHARE of the physical memory."""
    return int(MEMORY_SHARE * physical_memory())


def format_bytes(n: float) -> str:
    """`n` bytes as '1.2 GB' (powers of 1000)."""
    if not math.isfinite(n):
        return "an unbounded amount"
    for unit in ("B", "kB", "MB", "GB", "TB", "PB"):
        if abs(n) < 1000.0 or unit == "PB":
            return f"{n:.3g} {unit}" if unit != "B" else f"{int(n)} B"
        n /= 1000.0
    raise AssertionError("unreachable")


def check_memory(what: str, n_bytes: float, error: type[ValueError] = ScenarioError) -> None:
    """Refuse `what` (a phrase naming the fields that set the size) when its estimated
    `n_bytes` exceed the budget."""
    budget = memory_budget()
    if not n_bytes <= budget:
        raise error(
            f"{what} needs about {format_bytes(n_bytes)}; the limit is {format_bytes(budget)} "
            f"(half of this machine's memory)"
        )
