"""Keep numba's on-disk cache consistent with the source of the whole core.

numba keys a cached function on its own file only, while the kernels inline helpers from
other files; a change in ``pendulum.py`` would leave ``integrator.py``'s cache stale. On
import we hash every source file of this package and drop the cache when the hash changed.
"""

from __future__ import annotations

import hashlib
import os
from pathlib import Path

_HERE = Path(__file__).resolve().parent
_STAMP = "slosh_gym_core.sha256"


def source_hash() -> str:
    digest = hashlib.sha256()
    for path in sorted(_HERE.glob("*.py")):
        digest.update(path.name.encode())
        digest.update(path.read_bytes())
    return digest.hexdigest()


def drop_stale_cache() -> None:
    """Delete this package's numba cache files when the core's source changed."""
    if os.environ.get("NUMBA_CACHE_DIR"):
        return  # a user-managed cache location: leave it alone
    cache = _HERE / "__pycache__"
    stamp = cache / _STAMP
    current = source_hash()
    try:
        if stamp.read_text() == current:
            return
    except OSError:
        pass
    try:
        cache.mkdir(exist_ok=True)
        for f in list(cache.glob("*.nbi")) + list(cache.glob("*.nbc")):
            f.unlink(missing_ok=True)
        stamp.write_text(current)
    except OSError:
        pass  # read-only install: numba then compiles in memory or uses its own fallback
