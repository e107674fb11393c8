"""Write a file under a temporary name in its folder, then rename it into place.

A reader never sees a half-written file, and a failed write leaves the old file (if
any) untouched and no temporary file behind. The file gets the permissions a plain
open() would give (mkstemp's are 0600).
"""

import os
import tempfile


def _umask():
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


def write_atomic(path, write, binary=False):
    """Call write(f) with f open on a temporary file beside path, then rename it to path.
    Returns path; any error propagates after the temporary file is removed."""
    path = os.fspath(path)
    parent = os.path.dirname(os.path.abspath(path))
    fd, tmp = tempfile.mkstemp(dir=parent, prefix="." + os.path.basename(path) + ".",
                               suffix=".tmp")
    try:
        with (os.fdopen(fd, "wb") if binary else os.fdopen(fd, "w", encoding="utf-8")) as f:
            write(f)
        os.chmod(tmp, 0o666 & ~_umask())
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except OSError:
            pass
        raise
    return path
