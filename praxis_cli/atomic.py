"""Atomic file output: write beside the target, then rename, so no reader ever sees a half-written file.

Stdlib only, usable from every layer. Files get the permissions a plain ``open(path, "w")`` would give them
(0o666 minus the umask), not the 0o600 of a temporary file.
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path
from typing import BinaryIO


def _default_mode() -> int:
    umask = os.umask(0)
    os.umask(umask)
    return 0o666 & ~umask


def open_beside(path: str | os.PathLike[str]) -> tuple[BinaryIO, Path]:
    """Open a temporary file for writing in ``path``'s directory (created if needed); see :func:`commit`."""
    target = Path(path)
    target.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.", suffix=".tmp", dir=target.parent)
    return os.fdopen(fd, "wb"), Path(tmp)


def commit(handle: BinaryIO, tmp: Path, path: str | os.PathLike[str]) -> None:
    """Flush and close ``handle``, give ``tmp`` normal permissions and rename it onto ``path``."""
    if not handle.closed:
        handle.flush()
        os.fsync(handle.fileno())
        handle.close()
    os.chmod(tmp, _default_mode())
    os.replace(tmp, path)


def discard(handle: BinaryIO, tmp: Path) -> None:
    """Close ``handle`` and delete ``tmp`` (after a failed write)."""
    handle.close()
    tmp.unlink(missing_ok=True)


def write_atomic(path: str | os.PathLike[str], data: bytes) -> None:
    """Write ``data`` to ``path`` atomically (temporary file beside it, then rename)."""
    handle, tmp = open_beside(path)
    try:
        handle.write(data)
        commit(handle, tmp, path)
    except BaseException:
        discard(handle, tmp)
        raise
