"""Shared fixtures for the end-to-end tests: the example compiled once per scheduler."""

from pathlib import Path

import pytest

from apacc.compiler import Options, compile_text

ROOT = Path(__file__).resolve().parents[2]
EXAMPLE = ROOT / "examples" / "ne_dynamics.apl"


@pytest.fixture(scope="session", name="example")
def example_path() -> Path:
    return EXAMPLE


@pytest.fixture(scope="session")
def example_text() -> str:
    return EXAMPLE.read_text()


@pytest.fixture(scope="session", params=["list", "cpsat"])
def compiled_example(request, example_text):
    return compile_text(example_text, "examples/ne_dynamics.apl",
                        Options(scheduler=request.param, time_limit=5.0))
