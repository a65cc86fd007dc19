"""Reading and writing files safely: atomic saves that keep the file's identity, bounded reads.

``atomic_write_text(path, text)`` writes a temporary file beside the target, flushes it to disk
and renames it over the target, so a reader (or a crash) sees the old file or the new one,
never half of one.  On top of that it behaves like an in-place save:

* through a symlink it writes the link's target (the link stays a link);
* the new file keeps the old one's permission bits and, where the process may, its owner and
  group; a new file gets ``0o666`` less the umask, like ``open(path, "w")``;
* temporary files are named ``.<name>.<pid>.<random>.tmp``; any left by a process that is gone
  (killed during a save) are removed by the next save into that folder;
* every failure is a ``FileWriteError`` (a ``ValueError``) with one line naming the file and
  the reason (read-only, missing folder, a folder in the way, disk full, ...), and the target
  is left as it was.

``read_bytes_bounded(path, limit, what)`` reads a regular file of at most ``limit`` bytes and
refuses anything else (a FIFO, a device, a folder) without ever blocking on it.
"""

from __future__ import annotations

import errno
import os
import stat
import tempfile
import threading
from pathlib import Path

__all__ = ["FileWriteError", "atomic_write_text", "atomic_write_bytes", "read_bytes_bounded",
           "clean_orphan_temps", "describe_os_error", "file_kind", "not_regular"]

_umask_lock = threading.Lock()


class FileWriteError(ValueError):
    """A file that could not be written; the message names it and says why."""


def describe_os_error(exc: OSError) -> str:
    """A short reason for an ``OSError`` that a user can act on."""
    reasons = {
        errno.ENOENT: "the folder does not exist",
        errno.ENOTDIR: "a part of the path is not a folder",
        errno.EACCES: "permission denied",
        errno.EPERM: "permission denied",
        errno.EROFS: "the file system is read-only",
        errno.ENOSPC: "the disk is full",
        errno.EDQUOT: "the disk quota is exceeded",
        errno.EISDIR: "it is a folder",
        errno.ENAMETOOLONG: "the name is too long",
        errno.ELOOP: "too many levels of symbolic links",
        errno.EXDEV: "cannot rename across file systems",
    }
    return reasons.get(exc.errno, exc.strerror or type(exc).__name__)


def file_kind(mode: int) -> str | None:
    """What a file that is not a regular one is, in words ("a folder", "a FIFO", "a device",
    "a socket"); None for a regular file or anything else."""
    if stat.S_ISDIR(mode):
        return "a folder"
    if stat.S_ISFIFO(mode):
        return "a FIFO"
    if stat.S_ISCHR(mode) or stat.S_ISBLK(mode):
        return "a device"
    if stat.S_ISSOCK(mode):
        return "a socket"
    return None


def not_regular(mode: int) -> str:
    """Why a file of ``mode`` is refused: "a folder", or "a FIFO, not a regular file", ..."""
    kind = file_kind(mode)
    if kind == "a folder":
        return kind
    return f"{kind}, not a regular file" if kind else "not a regular file"


def _umask() -> int:
    with _umask_lock:
        m = os.umask(0)
        os.umask(m)
    return m


def _alive(pid: int) -> bool:
    if pid == os.getpid():
        return True
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except (PermissionError, OverflowError):
        return True
    return True


def clean_orphan_temps(folder: Path, name: str | None = None) -> int:
    """Remove temporary files of interrupted saves (``.<name>.<pid>.<random>.tmp`` whose process
    is gone) from ``folder``; returns how many were removed.  ``name`` limits it to one file's."""
    removed = 0
    try:
        entries = list(os.scandir(folder))
    except OSError:
        return 0
    for e in entries:
        n = e.name
        if not (n.startswith(".") and n.endswith(".tmp")):
            continue
        parts = n[1:-4].rsplit(".", 2)
        if len(parts) != 3 or not parts[1].isdigit() or (name is not None and parts[0] != name):
            continue
        if _alive(int(parts[1])):
            continue
        try:
            if e.is_file(follow_symlinks=False):
                os.unlink(e.path)
                removed += 1
        except OSError:
            pass
    return removed


def _target(path: Path) -> Path:
    """The file a save of ``path`` really writes: a symlink's final target."""
    if path.is_symlink():
        return Path(os.path.realpath(path))
    return path


def atomic_write_bytes(path, data: bytes) -> None:
    """See the module docstring."""
    path = Path(path)
    if str(path) in ("", "."):
        raise FileWriteError("cannot save: no file name given")
    try:
        target = _target(path)
        folder = target.parent
        try:
            st = os.stat(target)
        except FileNotFoundError:
            st = None
        if st is not None and not stat.S_ISREG(st.st_mode):
            raise FileWriteError(f"cannot save {path}: it is {file_kind(st.st_mode) or 'not a regular file'}")
        if not folder.is_dir():
            why = "the folder does not exist" if not folder.exists() else f"{folder} is not a folder"
            raise FileWriteError(f"cannot save {path}: {why}")
        clean_orphan_temps(folder, target.name)
        fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.{os.getpid()}.", suffix=".tmp", dir=folder)
    except FileWriteError:
        raise
    except OSError as exc:
        raise FileWriteError(f"cannot save {path}: {describe_os_error(exc)}") from None
    try:
        try:
            with os.fdopen(fd, "wb") as f:
                f.write(data)
                f.flush()
                os.fsync(f.fileno())
                if st is not None:
                    os.fchmod(f.fileno(), stat.S_IMODE(st.st_mode))
                    try:
                        os.fchown(f.fileno(), st.st_uid, st.st_gid)
                    except OSError:
                        try:  # not allowed to give it away: keep at least the group if we can
                            os.fchown(f.fileno(), -1, st.st_gid)
                        except OSError:
                            pass
                else:
                    os.fchmod(f.fileno(), 0o666 & ~_umask())
            os.replace(tmp, target)
        except OSError as exc:
            raise FileWriteError(f"cannot save {path}: {describe_os_error(exc)}") from None
    except BaseException:
        try:
            os.unlink(tmp)
        except OSError:
            pass
        raise


def atomic_write_text(path, text: str) -> None:
    """``atomic_write_bytes`` of ``text`` as UTF-8."""
    atomic_write_bytes(path, text.encode("utf-8"))


def read_bytes_bounded(path, limit: int, what: str = "file") -> bytes:
    """The bytes of regular file ``path`` (at most ``limit``), or a ``ValueError`` saying why not.

    The file is opened with ``O_NONBLOCK`` and checked with ``fstat`` before reading, so a FIFO
    or a device is refused at once instead of blocking."""
    path = Path(path)
    try:
        st = os.stat(path)
    except FileNotFoundError:
        raise ValueError(f"{path}: the {what} does not exist") from None
    except OSError as exc:
        raise ValueError(f"{path}: cannot read the {what} ({describe_os_error(exc)})") from None
    if not stat.S_ISREG(st.st_mode):
        raise ValueError(f"{path}: the {what} is {not_regular(st.st_mode)}")
    if st.st_size > limit:
        raise ValueError(f"{path}: the {what} is {st.st_size / 2**20:,.0f} MiB, larger than the "
                         f"{limit / 2**20:,.0f} MiB limit")
    try:
        fd = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0))
    except OSError as exc:
        raise ValueError(f"{path}: cannot read the {what} ({describe_os_error(exc)})") from None
    try:
        if not stat.S_ISREG(os.fstat(fd).st_mode):  # swapped after the stat above
            raise ValueError(f"{path}: the {what} is not a regular file")
        chunks, size = [], 0
        while True:
            b = os.read(fd, 1 << 20)
            if not b:
                break
            size += len(b)
            if size > limit:
                raise ValueError(f"{path}: the {what} is larger than the {limit / 2**20:,.0f} MiB limit")
            chunks.append(b)
    except OSError as exc:
        raise ValueError(f"{path}: cannot read the {what} ({describe_os_error(exc)})") from None
    finally:
        os.close(fd)
    return b"".join(chunks)
