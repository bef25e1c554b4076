"""Robot descriptions: the TOML format, the built-in arms and URDF import (docs/robots.md).

`load_description(spec)` returns a `Description` (description.py) for a built-in name
(`builtin_names()`: puma560, stanford, panda), a TOML file or a URDF; `Description.robot()`
is the model apacc.dynamics computes with.
"""

import importlib

_HOME = {"Description": "description", "Link": "description", "Payload": "description",
         "parse_description": "description", "builtin_names": "loader",
         "load_description": "loader"}
"""Where each public name lives, imported on first use (PEP 562): the compiler reads only
`embed` (a generated source's description line) and need not load the dynamics."""


def __getattr__(name: str):
    if name not in _HOME:
        raise AttributeError(f"module 'apacc.robots' has no attribute {name!r}")
    return getattr(importlib.import_module(f"apacc.robots.{_HOME[name]}"), name)


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_HOME))


__all__ = sorted(_HOME)
