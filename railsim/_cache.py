"""Keep numba's on-disk caches consistent with the package sources.

numba (``cache=True``) keys a cached kernel on its own source file only: a
kernel that calls kernels of another module, or reads another module's
constants (:mod:`railsim.contact.layout`), keeps stale machine code when only
that other file changes. :func:`ensure_fresh` hashes every ``.py`` file of
the package once at import (about a millisecond) and, when the hash differs
from the one stored beside the caches, removes all of railsim's ``*.nbi`` /
``*.nbc`` files, so numba recompiles. A read-only installation is left as it
is.
"""

from __future__ import annotations

import hashlib
from pathlib import Path

_ROOT = Path(__file__).resolve().parent
_STAMP = _ROOT / "__pycache__" / "railsim_sources.sha256"


def sources_hash(root: Path = _ROOT) -> str:
    """SHA-256 over the names and contents of every ``.py`` file under ``root``."""
    h = hashlib.sha256()
    for p in sorted(root.rglob("*.py")):
        if "__pycache__" in p.parts:
            continue
        h.update(str(p.relative_to(root)).encode())
        h.update(p.read_bytes())
    return h.hexdigest()


def ensure_fresh(root: Path = _ROOT, stamp: Path = _STAMP) -> bool:
    """Remove numba caches under ``root`` when the sources changed; returns True if it cleared."""
    try:
        digest = sources_hash(root)
        if stamp.is_file() and stamp.read_text().strip() == digest:
            return False
        for pattern in ("*.nbi", "*.nbc"):
            for f in root.rglob(pattern):
                f.unlink(missing_ok=True)
        stamp.parent.mkdir(parents=True, exist_ok=True)
        stamp.write_text(digest)
        return True
    except OSError:  # read-only installation: nothing to do
        return False
