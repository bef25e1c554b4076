"""Robot descriptions: the TOML format, the built-in arms and URDF import (docs/robots.md).

`load_description(spec)` returns a `Description` (description.py) for a built-in name
(`builtin_names()`: puma560, stanford, panda), a TOML file or a URDF; `Description.robot()`
is the model apacc.dynamics computes with.
"""

from apacc.lazy import lazy_names

_HOME = {"Description": "description", "Link": "description", "Payload": "description",
         "parse_description": "description", "builtin_names": "loader",
         "load_description": "loader"}
"""Where each public name lives, imported on first use (PEP 562): the compiler reads only
`embed` (a generated source's description line) and need not load the dynamics."""


__getattr__, __dir__ = lazy_names(__name__, _HOME)

__all__ = sorted(_HOME)
