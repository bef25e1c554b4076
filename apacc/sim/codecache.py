"""A disk cache of the fast engine's compiled blocks, so that a new process does not compile
the same Python again (docs/simulator.md, "Fast engine"; issue 15's start-up).

`compile_cached(source, filename)` is `compile(source, filename, "exec")`, with the code
object kept (marshal) in a file named by the SHA-256 of the source, the filename and the
interpreter's bytecode magic number, so another Python never reads it.  The cache is
`$APACC_CACHE_DIR`, else `$XDG_CACHE_HOME/apacc/blocks`, else `~/.cache/apacc/blocks`;
`APACC_CACHE_DIR=""` turns it off.  Files are written whole (a temporary file renamed into
place); a file that cannot be read or decoded is compiled again and replaced; a cache that
cannot be written is skipped.  Nothing here decides what the code does: the cached object
is the one `compile` made from the same text.
"""

from __future__ import annotations

import hashlib
import importlib.util
import marshal
from pathlib import Path
from types import CodeType

from apacc.cachedir import cache_dir as user_cache_dir
from apacc.cachedir import write_whole


def cache_dir() -> Path | None:
    """Where blocks are kept; None when the cache is off."""
    return user_cache_dir("blocks")


def compile_cached(source: str, filename: str) -> CodeType:
    """The code object of `source` compiled in exec mode, from the cache when it is there."""
    folder = cache_dir()
    if folder is None:
        return compile(source, filename, "exec")
    key = hashlib.sha256(importlib.util.MAGIC_NUMBER + filename.encode() + b"\0"
                         + source.encode()).hexdigest()
    path = folder / f"{key}.code"
    try:
        code = marshal.loads(path.read_bytes())
        if isinstance(code, CodeType):
            return code
    except (OSError, ValueError, EOFError, TypeError):
        pass
    code = compile(source, filename, "exec")
    write_whole(path, lambda f: f.write(marshal.dumps(code)))
    return code
