"""apacc: compiler, scheduler and simulator for the APAC (Lee, Mudge, Turney 1981).

The notebook API (apacc/api.py): `apacc.compile`, `apacc.load`, `apacc.simulate`.  They are
loaded on first use (PEP 562), so that `import apacc.cli` and the commands that need no
compiler (`apacc --help`, `sim`, `disasm`) do not pay for numpy and networkx at start-up.
"""

__version__ = "0.1.0"

__all__ = ["Program", "SimResult", "__version__", "compile", "load", "simulate"]

from apacc.lazy import lazy_names  # noqa: E402 (after the version, which it does not need)

__getattr__, __dir__ = lazy_names(__name__, dict.fromkeys(
    ("Program", "SimResult", "compile", "load", "simulate"), "api"))
