"""Atomic output files, shared by every writer (STL, history, figures, the PDF report).

:func:`atomic_output` yields a temporary path in the destination directory; on success the
file gets the permissions a plain ``open(path, "w")`` would give (``0o666 & ~umask``: a
``mkstemp`` file is private, 0600) and replaces ``path`` (``os.replace``), so a reader never
sees a half-written file; on any failure the temporary file is removed.
"""

from __future__ import annotations

import contextlib
import os
import tempfile


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


@contextlib.contextmanager
def atomic_output(path, suffix: str = ""):
    """Context manager: ``with atomic_output("a.pdf", ".pdf") as tmp: write(tmp)``."""
    path = os.fspath(path)
    d = os.path.dirname(os.path.abspath(path))
    fd, tmp = tempfile.mkstemp(prefix=".limstab_", suffix=suffix, dir=d)
    os.close(fd)
    try:
        yield tmp
        os.chmod(tmp, 0o666 & ~_umask())
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.remove(tmp)
        raise
