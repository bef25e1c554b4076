"""Helpers for the simulator tests: assemble hand-written programs, run them on an engine.

Fixtures `engine` and `run` come from conftest.py (which imports them from here)."""

import textwrap

import pytest

from apacc.backend.asm import assemble
from apacc.errors import MachineFault
from apacc.sim import simulate

ENGINES = ["fast", "reference"]


def asm(text: str):
    """Assemble an indented test program."""
    return assemble(textwrap.dedent(text), "test.s")


def fault_of(text_or_image, **kw) -> str:
    """The fault message of a run that must fault (the same on every engine)."""
    image = asm(text_or_image) if isinstance(text_or_image, str) else text_or_image
    messages = set()
    for engine in ENGINES if "host" not in kw else ["reference"]:
        with pytest.raises(MachineFault) as e:
            simulate(image, engine=engine, **kw)
        messages.add(e.value.message)
    assert len(messages) == 1, messages
    return messages.pop()


@pytest.fixture(params=ENGINES)
def engine(request):
    return request.param


@pytest.fixture
def run(engine):
    """run(text, **simulate_options) on the parametrised engine."""

    def go(text, **kw):
        return simulate(asm(text), engine=engine, **kw)

    return go
