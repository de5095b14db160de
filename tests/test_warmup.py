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


def test_the_radau_method_counts_as_compiled_only_with_its_own_code(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setattr(numba.config, "CACHE_DIR", str(tmp_path / "cache"))
    sim = tmp_path / "cache" / "sim"
    sim.mkdir(parents=True)
    (sim / "callbacks._rhs-28.py311.nbi").write_bytes(b"")
    assert warmup.core_is_compiled() and not warmup.core_is_compiled("radau5")
    assert "Radau" in warmup.compile_message("radau5")
    (sim / "radau.step-410.py311.nbi").write_bytes(b"")
    assert warmup.core_is_compiled("radau5")
