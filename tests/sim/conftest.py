"""Fixtures of the simulator tests (defined in simhelpers.py)."""

from simhelpers import engine, run  # noqa: F401
