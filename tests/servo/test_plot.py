"""plot_loop: a PNG with matplotlib, a clear error without it."""

from __future__ import annotations

import sys

import numpy as np
import pytest

from apacc.errors import ApaccError
from apacc.servo.closed_loop import LoopResult
from apacc.servo.plot import plot_loop


def _result(label: str, offset: float) -> LoopResult:
    time = np.arange(20) * 1e-3
    q_d = np.sin(time)[:, None] * np.ones((1, 6))
    return LoopResult(label, "test", 1e-3, time, q_d, q_d, q_d + offset, q_d, np.zeros((20, 6)))


def test_writes_a_png(tmp_path):
    pytest.importorskip("matplotlib")
    path = tmp_path / "loop.png"
    plot_loop(_result("computed_torque", 1e-6), _result("pd", 1e-2), path)
    data = path.read_bytes()
    assert data.startswith(b"\x89PNG\r\n\x1a\n") and len(data) > 10_000
    assert b"Software" not in data  # no version stamp: same input, same bytes


def test_missing_matplotlib_is_a_clear_error(tmp_path, monkeypatch):
    for name in [m for m in sys.modules if m == "matplotlib" or m.startswith("matplotlib.")]:
        monkeypatch.delitem(sys.modules, name)
    monkeypatch.setitem(sys.modules, "matplotlib", None)
    with pytest.raises(ApaccError, match=r"plotting needs matplotlib: pip install 'apacc\[plot\]'"):
        plot_loop(_result("computed_torque", 0.0), _result("pd", 0.0), tmp_path / "x.png")
    assert not (tmp_path / "x.png").exists()
