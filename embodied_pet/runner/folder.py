"""The run folder: built in a hidden temporary folder beside ``--out``, swapped in only when complete.

- **Atomic.** Files are written into ``.<name>.<random>.tmp/`` beside the folder; on success it
  is renamed to the folder (an earlier run's folder there is replaced whole); on failure it is
  removed, or kept as ``<name>.failed/`` with a ``failure.json`` when asked.
- **One writer.** ``.<name>.embodied-pet.lock`` beside the folder is locked (``flock``) for the
  whole run and names the owner's PID: a second run into a folder that a live run holds is
  refused. With ``unique``, the folder name gets a ``-2``, ``-3``... suffix instead, so default
  names never collide.
- **No debris.** Each temporary folder holds an ``.embodied-pet-owner`` file its run keeps
  locked; a new run removes every temporary folder (and run lock) beside its own whose owner no
  longer holds its lock (a run killed with SIGKILL, a power loss). The lock decides, never the
  age of a folder.
"""

from __future__ import annotations

import contextlib
import errno
import fcntl
import json
import os
import shutil
import tempfile
from pathlib import Path
from typing import IO, Any, Self

from embodied_pet import interrupts
from embodied_pet.errors import ConfigError, Interrupted

MARKER = ".embodied-pet-run"
"""A file in every run folder: only a folder that holds it (or an empty one) may be replaced."""
FAILED_MARKER = ".embodied-pet-failed"
OWNER = ".embodied-pet-owner"
LOCK_SUFFIX = ".embodied-pet.lock"
_TMP_SUFFIX = ".tmp"


_DISK_ERRORS = frozenset({errno.ENOSPC, errno.EROFS, errno.EDQUOT, errno.EACCES, errno.EPERM,
                          errno.EFBIG, errno.EIO})
"""Errors of the file system a run writes to (as opposed to a bug, or a file the user named)."""


def _os_error(exc: OSError, path: Path) -> ConfigError:
    """A one-line error for a run folder that cannot be written, saying what to do."""
    why = {errno.ENOSPC: "the disk is full", errno.EROFS: "the file system is read-only",
           errno.EACCES: "permission denied", errno.EPERM: "permission denied",
           errno.ENOTDIR: "a part of the path is a file, not a folder",
           errno.EEXIST: "a file is in the way", errno.EDQUOT: "the disk quota is exceeded",
           errno.ENAMETOOLONG: "the name is too long",
           errno.EFBIG: "a file would pass the file size limit (ulimit -f)"}.get(exc.errno or 0,
                                                          exc.strerror or str(exc))
    return ConfigError(f"cannot write the run folder {str(path)!r}: {why}"
                       f"{f' ({exc.filename})' if exc.filename else ''}; free space, fix the "
                       "permissions or choose another --out")


class _Lock:
    """An exclusive ``flock`` on a file that holds the owner's PID."""

    def __init__(self, path: Path) -> None:
        self.path = path
        self.file: IO[str] | None = None

    def acquire(self, claim: bool = True) -> bool:
        """Take the lock; False if a live process holds it. ``claim``: write our PID into it
        (a sweeper that only removes a dead run's lock writes nothing, so it works on a full
        disk too)."""
        while True:
            try:  # a sweeper never creates the file: it may be a live run's, just removed
                f = open(self.path, "a+" if claim else "r+")  # noqa: SIM115 - held for the run
            except FileNotFoundError:
                if claim:
                    raise
                return False
            try:
                fcntl.flock(f, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except BlockingIOError:
                f.close()
                return False
            try:  # the holder may have removed the file before we locked it: lock the new one
                same = os.stat(self.path).st_ino == os.fstat(f.fileno()).st_ino
            except FileNotFoundError:
                same = False
            if same and not claim:
                self.file = f
                return True
            if same:
                try:
                    f.seek(0)
                    f.truncate()
                    f.write(f"{os.getpid()}\n")
                    f.flush()
                except OSError:  # a full disk: leave no lock file behind
                    with contextlib.suppress(OSError):
                        self.path.unlink()
                    with contextlib.suppress(OSError):
                        f.close()
                    raise
                self.file = f
                return True
            f.close()

    @classmethod
    def create(cls, path: Path) -> _Lock:
        """A new lock file, locked before it appears under its name (so no sweeper can take
        it between its creation and its lock)."""
        lock = cls(path)
        staging = path.with_name(path.name + ".new")
        f = open(staging, "w")  # noqa: SIM115 - held for the whole run
        fcntl.flock(f, fcntl.LOCK_EX)
        f.write(f"{os.getpid()}\n")
        f.flush()
        os.replace(staging, path)
        lock.file = f
        return lock

    def holder(self) -> str:
        try:
            return self.path.read_text().strip() or "?"
        except OSError:
            return "?"

    def release(self, remove: bool = True) -> None:
        if self.file is not None:
            if remove:
                with contextlib.suppress(FileNotFoundError):
                    self.path.unlink()
            self.file.close()
            self.file = None


def sweep(parent: Path) -> list[Path]:
    """Remove the temporary run folders and the run locks in ``parent`` whose owner is no
    longer alive (nobody holds their lock)."""
    removed: list[Path] = []
    try:
        entries = [p for p in parent.iterdir() if p.name.startswith(".")]
    except OSError:
        return removed
    candidates = [p for p in entries if p.name.endswith(_TMP_SUFFIX) and (p / OWNER).is_file()]
    for folder in candidates:  # folders first: they hold the space
        lock = _Lock(folder / OWNER)
        if _acquire_quietly(lock):  # nobody holds it: its run is gone
            lock.release(remove=False)
            shutil.rmtree(folder, ignore_errors=True)
            removed.append(folder)
    for path in entries:
        if path.name.endswith(LOCK_SUFFIX) and path.is_file():
            lock = _Lock(path)
            if _acquire_quietly(lock):
                lock.release()  # removes it
                removed.append(path)
    return removed


def _acquire_quietly(lock: _Lock) -> bool:
    """Take a lock to remove what it guards, writing nothing; False if a live run holds it or
    the file system refuses (sweeping is best effort)."""
    try:
        return lock.acquire(claim=False)
    except OSError:
        return False


class RunFolder:
    """Builds a run's files in a hidden temporary folder beside ``path``, then swaps it in.

    Use as a context manager: on an exception nothing reaches ``path`` (an earlier run there is
    left as it was) and the temporary folder is removed, or kept as ``<path>.failed`` when
    ``keep_failed`` (call :meth:`fail` with what went wrong first); on success the temporary
    folder is renamed to ``path``, replacing an earlier run's folder whole. A folder that is
    neither empty nor an earlier run is never replaced.

    Args:
        path: the run folder.
        keep_failed: keep a failed run's partial folder as ``<path>.failed/``.
        unique: if ``path`` exists or another run holds it, use ``<path>-2``, ``<path>-3``...

    Raises:
        ConfigError: ``path`` is a file or a folder that does not hold a run, a live run is
            writing it, or it cannot be written.
    """

    def __init__(self, path: str | Path, keep_failed: bool = False, unique: bool = False) -> None:
        self.path = Path(path).resolve()
        self.keep_failed, self.unique = keep_failed, unique
        self.tmp: Path | None = None
        self.failure: dict[str, Any] | None = None
        self._lock: _Lock | None = None
        self._owner: _Lock | None = None

    def __enter__(self) -> Self:
        try:
            self.path.parent.mkdir(parents=True, exist_ok=True)
            sweep(self.path.parent)  # first: a dead run's files may be what fills the disk
            self._claim()
            tmp = Path(tempfile.mkdtemp(prefix=f".{self.path.name}.", suffix=_TMP_SUFFIX,
                                        dir=self.path.parent))
            self.tmp = tmp
            self._owner = _Lock.create(tmp / OWNER)
        except BaseException as exc:
            if self.tmp is not None:
                shutil.rmtree(self.tmp, ignore_errors=True)
            self._release()
            if isinstance(exc, OSError):
                raise _os_error(exc, self.path) from None
            raise
        return self

    def _claim(self) -> None:
        base, n = self.path, 1
        while True:
            p = self.path
            problem = None
            if p.exists() and not p.is_dir():
                problem = f"run folder {str(p)!r} is a file; choose another --out"
            elif p.is_dir() and any(p.iterdir()) and not (p / MARKER).exists():
                problem = (f"run folder {str(p)!r} exists and does not hold an earlier run "
                           "(it would be replaced); choose an empty or new --out")
            elif self.unique and p.exists():
                problem = "taken"
            if problem is None:
                lock = _Lock(p.parent / f".{p.name}{LOCK_SUFFIX}")
                if lock.acquire():
                    self._lock = lock
                    return
                problem = (f"run folder {str(p)!r} is being written by another run (pid "
                           f"{lock.holder()}); wait for it to finish or choose another --out")
            if not self.unique:
                raise ConfigError(problem)
            n += 1
            self.path = base.with_name(f"{base.name}-{n}")

    def file(self, name: str) -> Path:
        """Path of a file in the temporary folder (where writers put it)."""
        assert self.tmp is not None, "use RunFolder as a context manager"
        return self.tmp / name

    def write_text(self, name: str, text: str) -> Path:
        path = self.file(name)
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text)
        return path

    def write_json(self, name: str, data: Any) -> Path:
        return self.write_text(name, json.dumps(data, indent=2, sort_keys=True) + "\n")

    def fail(self, failure: dict[str, Any]) -> None:
        """What went wrong (the error, the tick, the last state), for ``failure.json``."""
        self.failure = failure

    def __exit__(self, exc_type: object, exc: object, tb: object) -> None:
        """Swap the complete folder in, or discard (or keep) a failed one; a stop signal waits
        until that is done (on success it then says the run folder is complete)."""
        try:
            with interrupts.critical():
                self._exit(exc_type, exc)
        except Interrupted as stop:
            notes = getattr(exc, "__notes__", []) if exc_type is not None else [
                f"kept the complete run in {self.path}"]
            for note in notes:
                stop.add_note(note)
            raise

    def _exit(self, exc_type: object, exc: object) -> None:
        assert self.tmp is not None
        try:
            if exc_type is not None:
                kept = self._discard()
                if kept is not None and isinstance(exc, BaseException):
                    exc.add_note(f"kept the partial run in {kept}")
                if isinstance(exc, OSError) and exc.errno in _DISK_ERRORS:
                    raise _os_error(exc, self.path) from None
                return
            try:
                self._swap_in()
            except OSError as err:
                shutil.rmtree(self.tmp, ignore_errors=True)
                raise _os_error(err, self.path) from None
        finally:
            self._release()

    @property
    def failed_path(self) -> Path:
        return self.path.with_name(self.path.name + ".failed")

    def _discard(self) -> Path | None:
        """Remove the temporary folder, or keep it as ``<path>.failed``; return where it went."""
        assert self.tmp is not None
        if not self.keep_failed:
            shutil.rmtree(self.tmp, ignore_errors=True)
            return None
        target = self.failed_path
        try:
            if self.failure is not None:
                (self.tmp / "failure.json").write_text(
                    json.dumps(self.failure, indent=2, sort_keys=True, default=str) + "\n")
            (self.tmp / OWNER).unlink(missing_ok=True)
            (self.tmp / FAILED_MARKER).write_text("a failed run of embodied-pet, kept for a "
                                                  "post-mortem (--keep-failed)\n")
            if target.is_dir() and (target / FAILED_MARKER).exists():
                shutil.rmtree(target)
            self.tmp.chmod(0o755)
            os.replace(self.tmp, target)
        except OSError:
            shutil.rmtree(self.tmp, ignore_errors=True)
            return None
        return target

    def _swap_in(self) -> None:
        assert self.tmp is not None
        self.tmp.chmod(0o755)
        (self.tmp / OWNER).unlink(missing_ok=True)
        (self.tmp / MARKER).write_text("a run folder of embodied-pet; it is replaced whole by "
                                       "the next run written here\n")
        old = None
        try:
            if self.path.exists():
                old = Path(tempfile.mkdtemp(prefix=f".{self.path.name}.", suffix=".old",
                                            dir=self.path.parent))
                os.replace(self.path, old / self.path.name)
            os.replace(self.tmp, self.path)
        except OSError:
            if old is not None and not self.path.exists():
                os.replace(old / self.path.name, self.path)  # put the earlier run back
            raise
        finally:
            if old is not None:
                shutil.rmtree(old, ignore_errors=True)

    def _release(self) -> None:
        if self._owner is not None:
            self._owner.release(remove=False)
            self._owner = None
        if self._lock is not None:
            self._lock.release()
            self._lock = None
