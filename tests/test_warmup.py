"""`flighttrain warmup`: a cache without compiled code is seen as such."""

from pathlib import Path

import numba
import pytest

from flighttrain import warmup


def test_compiled_core_is_recognised_by_its_cache_index(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setattr(numba.config, "CACHE_DIR", str(tmp_path / "cache"))
    assert not warmup.core_is_compiled()  # no directory yet
    (tmp_path / "cache" / "flighttrain" / "model").mkdir(parents=True)
    assert not warmup.core_is_compiled()  # a directory, no compiled function
    (tmp_path / "cache" / "flighttrain" / "model" / "forces.rhs-10.py311.nbi").write_bytes(b"")
    assert warmup.core_is_compiled()
