"""Golden diagnostics of state and runtime blocks: each tests/blocks/golden/NAME.apl
against NAME.err, the whole rendered text of `compile_blocks` (harness: tests/golden.py).

Regenerate after a deliberate change, then review the diff:
    python tests/golden.py blocks
"""

from __future__ import annotations

from pathlib import Path

import pytest
from golden import render

from apacc.frontend import compile_blocks

SOURCES = sorted((Path(__file__).parent / "golden").glob("*.apl"))


@pytest.mark.parametrize("path", SOURCES, ids=[p.stem for p in SOURCES])
def test_golden(path: Path):
    assert render(path, compile_blocks) == path.with_suffix(".err").read_text()


def test_every_golden_has_an_error_or_a_warning():
    for path in SOURCES:
        text = render(path, compile_blocks)
        assert ": error: " in text or ": warning: " in text, path.name

