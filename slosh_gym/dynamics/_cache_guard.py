"""Keep numba's on-disk cache consistent with the source that compiled code inlines.

numba keys a cached function on its own file only, while the kernels inline helpers from
other files; a change in ``pendulum.py`` would leave ``integrator.py``'s cache stale. On import
we hash every source file the cached code depends on and drop the cache when the hash changed.
The core guards itself; ``slosh_gym.envs.kernels`` (which inlines the core) guards its folder
with the core's sources included.
"""

from __future__ import annotations

import hashlib
import os
from collections.abc import Iterable
from pathlib import Path

CORE_DIR = Path(__file__).resolve().parent


def source_hash(files: Iterable[Path]) -> str:
    digest = hashlib.sha256()
    for path in sorted(files):
        digest.update(path.name.encode())
        digest.update(path.read_bytes())
    return digest.hexdigest()


def drop_stale_cache(package_dir: Path = CORE_DIR, depends_on: Iterable[Path] = (), stamp_name: str = "core") -> None:
    """Delete ``package_dir``'s numba cache files when its sources (or ``depends_on``) changed."""
    if os.environ.get("NUMBA_CACHE_DIR"):
        return  # a user-managed cache location: leave it alone
    cache = package_dir / "__pycache__"
    stamp = cache / f"slosh_gym_{stamp_name}.sha256"
    current = source_hash([*package_dir.glob("*.py"), *depends_on])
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
