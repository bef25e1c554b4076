"""apacc: compiler, scheduler and simulator for the APAC (Lee, Mudge, Turney 1981)."""

__version__ = "0.1.0"
