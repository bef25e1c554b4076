"""Where apacc keeps its disk caches (issue 15's start-up): `$APACC_CACHE_DIR`, else
`$XDG_CACHE_HOME/apacc/KIND`, else `~/.cache/apacc/KIND`; `APACC_CACHE_DIR=""` turns every
cache off.  A cache only saves work: what is read from it is what would have been built
(each user checks its own key), and a cache that cannot be read or written is skipped.

`write_whole` puts a file in place whole (a temporary file in the same folder, renamed), so
a reader never sees half a file and a failed write leaves nothing behind.
"""

from __future__ import annotations

import os
import tempfile
from collections.abc import Callable
from pathlib import Path
from typing import BinaryIO


def cache_dir(kind: str) -> Path | None:
    """The folder of one kind of cache ("blocks", "grammar"); None when caches are off."""
    chosen = os.environ.get("APACC_CACHE_DIR")
    if chosen is not None:
        return Path(chosen) if chosen else None
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "apacc" / kind


def write_whole(path: Path, write: Callable[[BinaryIO], object]) -> None:
    """Create `path` with what `write(file)` writes, or leave nothing (OSError is skipped:
    a cache that cannot be written is no cache)."""
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, temporary = tempfile.mkstemp(dir=path.parent, suffix=".tmp")
    except OSError:
        return
    try:
        with os.fdopen(fd, "wb") as f:
            write(f)
        os.replace(temporary, path)
    except OSError:
        Path(temporary).unlink(missing_ok=True)
