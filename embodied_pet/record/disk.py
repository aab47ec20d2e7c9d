"""Why a write failed, for writers that do not say (ffmpeg, rerun): the file system is asked."""

from __future__ import annotations

import errno
import os
from pathlib import Path


def write_failure(path: Path, spare: int = 1 << 20) -> int | None:
    """The errno behind a failed write to ``path`` by a writer that does not say (ffmpeg,
    rerun): ENOSPC when its file system has less than ``spare`` bytes left, EFBIG when the file
    has reached the file size limit (``ulimit -f``), else None."""
    try:
        st = os.statvfs(path.parent)
        if st.f_bavail * st.f_frsize < spare:
            return errno.ENOSPC
        size = path.stat().st_size
    except OSError:
        return None
    limit = _file_size_limit()  # a write stops at the limit exactly, or one block short
    return errno.EFBIG if size >= limit - min(1 << 16, limit / 2) else None


def _file_size_limit() -> float:
    """The process's file size limit in bytes (``ulimit -f``); infinite where there is none."""
    try:
        import resource
    except ImportError:  # not a Unix
        return float("inf")
    soft = resource.getrlimit(resource.RLIMIT_FSIZE)[0]
    return float("inf") if soft == resource.RLIM_INFINITY else float(soft)
