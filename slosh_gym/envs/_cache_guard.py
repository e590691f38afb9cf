"""Keep numba's on-disk cache of the env kernels consistent with the core they inline.

``kernels.py`` inlines the core's layout offsets and effector helpers, but numba keys its
cache on ``kernels.py`` alone; the stamp here also covers the core's source
(``slosh_gym.dynamics._cache_guard.source_hash``), so a core change drops the kernels' cache.
"""

from __future__ import annotations

import hashlib
import os
from pathlib import Path

from slosh_gym.dynamics._cache_guard import source_hash

_HERE = Path(__file__).resolve().parent
_STAMP = "slosh_gym_envs.sha256"


def drop_stale_cache() -> None:
    """Delete the kernels' numba cache files when the kernels' or the core's source changed."""
    if os.environ.get("NUMBA_CACHE_DIR"):
        return  # a user-managed cache location: leave it alone
    cache = _HERE / "__pycache__"
    stamp = cache / _STAMP
    current = hashlib.sha256((source_hash() + (_HERE / "kernels.py").read_text()).encode()).hexdigest()
    try:
        if stamp.read_text() == current:
            return
    except OSError:
        pass
    try:
        cache.mkdir(exist_ok=True)
        for f in list(cache.glob("kernels.*.nbi")) + list(cache.glob("kernels.*.nbc")):
            f.unlink(missing_ok=True)
        stamp.write_text(current)
    except OSError:
        pass  # read-only install: numba then compiles in memory or uses its own fallback
