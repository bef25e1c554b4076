"""apacc: compiler, scheduler and simulator for the APAC (Lee, Mudge, Turney 1981).

The notebook API (apacc/api.py): `apacc.compile`, `apacc.load`, `apacc.simulate`.
"""

__version__ = "0.1.0"

from apacc.api import Program, SimResult, compile, load, simulate  # noqa: E402

__all__ = ["Program", "SimResult", "__version__", "compile", "load", "simulate"]
