"""The parser kept in the grammar cache (apacc/frontend/parser.py, `_lark`): loaded from disk
it parses exactly as the one built from grammar.lark; a bad file is rebuilt; no cache, no
file."""

from pathlib import Path

import lark
import pytest

from apacc.frontend import parse, parser

ROOT = Path(__file__).resolve().parents[2]
EXAMPLE = (ROOT / "examples" / "ne_dynamics.apl").read_text()


@pytest.fixture
def fresh_parser():
    """Each `_lark()` call in the test builds or loads anew; the session's parser after."""
    parser._lark.cache_clear()
    yield lambda: (parser._lark.cache_clear(), parser._lark())[1]
    parser._lark.cache_clear()


def test_the_cached_parser_parses_as_the_built_one(tmp_path, monkeypatch, fresh_parser):
    monkeypatch.setenv("APACC_CACHE_DIR", str(tmp_path))
    fresh_parser()
    (path,) = tmp_path.glob("*.lark")
    built = parse(EXAMPLE, "ne.apl")

    def no_build(*args, **kwargs):
        raise AssertionError("the parser was built, not loaded")

    monkeypatch.setattr(lark.Lark, "__init__", no_build)
    fresh_parser()
    assert parse(EXAMPLE, "ne.apl") == built


def test_a_damaged_cache_file_is_rebuilt(tmp_path, monkeypatch, fresh_parser):
    monkeypatch.setenv("APACC_CACHE_DIR", str(tmp_path))
    fresh_parser()
    (path,) = tmp_path.glob("*.lark")
    good = path.read_bytes()
    path.write_bytes(good[: len(good) // 2])
    assert fresh_parser().parse("output y\ny = 1\n")
    with path.open("rb") as f:
        assert lark.Lark.load(f).parse("output y\ny = 1\n")
    assert not list(tmp_path.glob("*.tmp"))


def test_no_cache_writes_no_file(tmp_path, monkeypatch, fresh_parser):
    monkeypatch.setenv("APACC_CACHE_DIR", "")
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    fresh_parser()
    assert not list(tmp_path.rglob("*"))
