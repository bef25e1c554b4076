"""Package attributes imported on first use (PEP 562): a package whose public names live in
its submodules keeps `import package` cheap, so that a command loads only what it runs
(`apacc`, `apacc.servo`, `apacc.robots`; README, "Start-up and the closed loop")."""

from __future__ import annotations

import importlib
import sys
from collections.abc import Callable, Mapping
from typing import Any


def lazy_names(package: str, homes: Mapping[str, str]
               ) -> tuple[Callable[[str], Any], Callable[[], list[str]]]:
    """The `__getattr__` and `__dir__` of `package`, where each name of `homes` lives in
    the submodule `package.HOME` and is imported when first asked for (typed `Any`, as a
    module's own `__getattr__` would be, for the names' users)."""

    def __getattr__(name: str) -> Any:
        if name not in homes:
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        return getattr(importlib.import_module(f"{package}.{homes[name]}"), name)

    def __dir__() -> list[str]:
        return sorted(set(vars(sys.modules[package])) | set(homes))

    return __getattr__, __dir__
