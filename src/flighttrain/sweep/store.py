"""The sweep directory: the case table as Parquet, written as cases finish.

    DIR/manifest.json     what the sweep is (its fingerprint), for resuming
    DIR/sweep.toml        the sweep file as given
    DIR/parts/*.parquet   one file per finished case, numbered in finishing order
    DIR/cases.parquet     the consolidated table: one row per case, sorted by case
    DIR/timings.parquet   case, wall_time_s (apart: they change from run to run)
    DIR/netcdf/           case-NNNNNN.nc, with --netcdf

Each part is written to a temporary name and renamed, so a kill leaves whole files
only. Consolidation writes cases.parquet and timings.parquet (also renamed into place)
before deleting the parts it folded in; a part newer than the table wins over it, and of
two parts for one case the later one (a retried failure) wins.
"""

import hashlib
import json
import os
from pathlib import Path
from typing import Any

import pandas as pd

from flighttrain.checks import check_output_folder
from flighttrain.sweep.spec import SweepError
from flighttrain.sweep.worker import ID_COLUMNS, TIMING_COLUMNS

MANIFEST = "manifest.json"
TABLE = "cases.parquet"
TIMINGS = "timings.parquet"
PARTS = "parts"


def fingerprint(payload: Any) -> str:
    """A stable hash of a JSON-able description of the sweep."""
    text = json.dumps(payload, sort_keys=True, separators=(",", ":"), default=str)
    return hashlib.sha256(text.encode()).hexdigest()


def _write_parquet(df: pd.DataFrame, path: Path) -> None:
    tmp = path.with_name(path.name + ".tmp")
    df.to_parquet(tmp, index=False)
    os.replace(tmp, path)


class CaseStore:
    """A sweep directory (module docstring)."""

    def __init__(self, root: Path) -> None:
        self.root = root
        self.parts = root / PARTS
        self._next = 0

    # --- opening -----------------------------------------------------------------------

    def check(self, manifest: dict[str, Any]) -> "CaseStore":
        """Refuse (SweepError, one line) a path that cannot be the directory of this
        sweep: a file, unwritable, another sweep's or a non-empty folder; change nothing."""
        check_output_folder(self.root, "output", SweepError)
        path = self.root / MANIFEST
        if path.is_file():
            old = self._read_manifest(path)
            if old.get("fingerprint") != manifest["fingerprint"]:
                raise SweepError(
                    f"output: {str(self.root)!r} holds another sweep ({old.get('name')!r} with "
                    "other cases); choose another -o"
                )
        elif self.root.exists() and any(self.root.iterdir()):
            raise SweepError(f"output: {str(self.root)!r} is not empty and is not a sweep")
        return self

    def _read_manifest(self, path: Path) -> dict[str, Any]:
        try:
            out = json.loads(path.read_text(encoding="utf-8"))
        except (OSError, UnicodeDecodeError, json.JSONDecodeError) as err:
            raise SweepError(f"output: {str(path)!r} cannot be read ({err})") from None
        if not isinstance(out, dict):
            raise SweepError(f"output: {str(path)!r} is not a sweep manifest")
        return out

    def open(self, manifest: dict[str, Any], sweep_text: str) -> "CaseStore":
        """Create the directory, or check that it holds this same sweep (resume)."""
        self.check(manifest)
        path = self.root / MANIFEST
        self.parts.mkdir(parents=True, exist_ok=True)
        if not path.is_file():
            (self.root / "sweep.toml").write_text(sweep_text)
            tmp = path.with_suffix(".tmp")
            tmp.write_text(json.dumps(manifest, indent=1) + "\n")
            os.replace(tmp, path)
        self._next = 1 + max((self._seq(p) for p in self._part_files()), default=-1)
        return self

    def manifest(self) -> dict[str, Any]:
        """The manifest of an existing sweep directory."""
        path = self.root / MANIFEST
        if not path.is_file():
            raise SweepError(f"sweep report: {str(self.root)!r} is not a sweep directory")
        return self._read_manifest(path)

    # --- writing -----------------------------------------------------------------------

    def append(self, record: dict[str, Any]) -> None:
        """Write one finished case's record as a new part."""
        _write_parquet(pd.DataFrame([record]), self.parts / f"part-{self._next:09d}.parquet")
        self._next += 1

    def consolidate(self, parameters: list[str]) -> pd.DataFrame:
        """Fold the parts into cases.parquet and timings.parquet; return the table."""
        parts = self._part_files()
        full = self._read(parts)
        if full.empty:
            return full
        table = full.drop(columns=[c for c in TIMING_COLUMNS if c in full])
        _write_parquet(_ordered(table, parameters), self.root / TABLE)
        timings = full[["case", *[c for c in TIMING_COLUMNS if c in full]]]
        _write_parquet(timings.reset_index(drop=True), self.root / TIMINGS)
        for p in parts:
            p.unlink()
        return self.table(parameters)

    # --- reading -----------------------------------------------------------------------

    def _part_files(self) -> list[Path]:
        if not self.parts.is_dir():
            return []
        return sorted(self.parts.glob("part-*.parquet"), key=self._seq)

    @staticmethod
    def _seq(p: Path) -> int:
        return int(p.stem.split("-")[1])

    def _read(self, parts: list[Path]) -> pd.DataFrame:
        """Consolidated table (with timings) then parts in order, latest per case kept."""
        frames = []
        if (self.root / TABLE).is_file():
            table = pd.read_parquet(self.root / TABLE)
            if (self.root / TIMINGS).is_file():
                table = table.merge(pd.read_parquet(self.root / TIMINGS), on="case", how="left")
            frames.append(table)
        frames += [pd.read_parquet(p) for p in parts]
        frames = [f for f in frames if not f.empty]
        if not frames:
            return pd.DataFrame()
        full = pd.concat(frames, ignore_index=True)
        return full.drop_duplicates("case", keep="last").sort_values("case")

    def records(self) -> pd.DataFrame:
        """Every finished case so far (table and parts), with timings; may be empty."""
        return self._read(self._part_files())

    def table(self, parameters: list[str]) -> pd.DataFrame:
        """The case table as a deterministic frame: sorted by case, columns ordered
        (identity, parameters, then the rest by name), flags as bool; no timings."""
        full = self.records()
        if full.empty:
            return full
        return _ordered(full.drop(columns=[c for c in TIMING_COLUMNS if c in full]), parameters)


def _ordered(df: pd.DataFrame, parameters: list[str]) -> pd.DataFrame:
    lead = [*ID_COLUMNS, *[p for p in parameters if p in df]]
    rest = sorted(c for c in df.columns if c not in lead)
    out = df[lead + rest].sort_values("case").reset_index(drop=True)
    for c in rest:
        if c.startswith("flag_"):
            out[c] = out[c].fillna(False).astype(bool)
        elif pd.api.types.is_numeric_dtype(out[c]):
            # metrics as float64 whatever rows a part held (a failed case has none)
            out[c] = out[c].astype("float64")
    out["case"] = out["case"].astype("int64")
    out["seed"] = out["seed"].astype("int64")
    return out
