"""Golden diagnostics of state and runtime blocks: each tests/blocks/golden/NAME.apl against
NAME.err, the whole rendered text of `compile_blocks` (the SourceError's message, or the
warnings of a file that compiles).  A header line `# -D KEY=VALUE` passes a define.

Regenerate after a deliberate change, then review the diff:
    /work/venv/bin/python tests/blocks/test_block_diagnostics.py --regen
"""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

from apacc.errors import SourceError
from apacc.frontend import compile_blocks

GOLDEN = Path(__file__).parent / "golden"
SOURCES = sorted(GOLDEN.glob("*.apl"))


def defines_of(text: str) -> dict[str, float]:
    out = {}
    for line in text.splitlines():
        if line.startswith("# -D "):
            key, _, value = line[len("# -D "):].partition("=")
            out[key] = float(value)
    return out


def render(path: Path) -> str:
    text = path.read_text()
    try:
        lowered = compile_blocks(text, path.name, defines=defines_of(text))
    except SourceError as e:
        return e.message + "\n"
    return lowered.diagnostics.render() + "\n"


@pytest.mark.parametrize("path", SOURCES, ids=[p.stem for p in SOURCES])
def test_golden(path: Path):
    assert render(path) == path.with_suffix(".err").read_text()


def test_every_golden_has_an_error_or_a_warning():
    for path in SOURCES:
        assert ": error: " in render(path) or ": warning: " in render(path), path.name


if __name__ == "__main__" and sys.argv[1:] == ["--regen"]:
    for source in SOURCES:
        source.with_suffix(".err").write_text(render(source))
