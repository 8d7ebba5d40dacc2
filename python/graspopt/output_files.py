"""Where graspopt writes, and what it may replace there (docs/decisions.md, "Output files: what graspopt
may replace"): only the files it wrote itself, and only regular files.

- :class:`OutputFolder` is ``--out``. The run writes its files into a staging folder inside it. At
  :meth:`~OutputFolder.commit` each one goes into place with ``os.replace``, and graspopt's files that this
  run did not write are removed. graspopt's files are :data:`OURS`, known by name. Nothing else in the
  folder is replaced, removed or entered. A folder that holds anything else is refused unless
  ``into_existing``. A lock beside the real folder keeps a second run out.
- :func:`output_file` is ``--values`` and ``diagnose --json``: a regular file or nothing, never one of the
  run's own files.
- :func:`write_atomic` writes any of them: a temporary file in the same folder, then ``os.replace``, and
  never over something that is not a regular file.
"""

from __future__ import annotations

import errno
import fcntl
import os
import signal
import stat
import sys
import tempfile
from contextlib import contextmanager
from pathlib import Path
from typing import Optional

# Every file graspopt writes into --out. A new figure must be added here, or commit() leaves it out.
OURS = frozenset({"result.json", "grasp.png", "base_map.png", "worst_case.png", "refined.png", "grasp.html"})
STAGING = ".graspopt-new-"   # a run's staging folder, inside --out
PROBE = ".graspopt-probe."   # check_writable's probe file


class OutputError(Exception):
    """An output path refused before any work: the command line's exit 2."""


def _kind(mode: int) -> str:
    """What a path that is not a regular file is, in words."""
    for test, name in ((stat.S_ISDIR, "a folder"), (stat.S_ISCHR, "a character device"),
                       (stat.S_ISBLK, "a block device"), (stat.S_ISFIFO, "a FIFO"), (stat.S_ISSOCK, "a socket"),
                       (stat.S_ISLNK, "a symbolic link")):
        if test(mode):
            return name
    return "not a regular file"


def _not_regular(path: Path) -> Optional[str]:
    """What is at path if it is something other than a regular file (without following a link); else None."""
    try:
        mode = os.lstat(path).st_mode
    except FileNotFoundError:
        return None
    return None if stat.S_ISREG(mode) else _kind(mode)


def _require_regular(path: Path) -> None:
    """Checked again just before a replace: the path could have changed since it was first checked."""
    kind = _not_regular(path)
    if kind is not None:
        raise OSError(errno.EEXIST, f"{kind} is there now, and graspopt replaces only regular files", str(path))


def _staged_by_us(name: str) -> bool:
    """A name that a staging folder holds only if graspopt put it there: one of ours, or write_atomic's temporary file."""
    return name in OURS or any(name.startswith(f".{n}.") and name.endswith(".tmp") for n in OURS)


def _remove_staging(folder: Path) -> None:
    """Remove a staging folder: the files graspopt put in it, then the folder itself. Anything else found
    there means that the folder is not only ours, so it is left, with a note."""
    try:
        with os.scandir(folder) as entries:
            for entry in entries:
                if _staged_by_us(entry.name) and not entry.is_dir(follow_symlinks=False):
                    os.unlink(entry.path)
        os.rmdir(folder)
    except OSError as e:
        print(f"graspopt: note: left {folder} as it is ({e.strerror or e}): it holds files graspopt did not write",
              file=sys.stderr)


@contextmanager
def signals_deferred():
    """Hold off SIGINT and SIGTERM during a few system calls that must not be cut in half. A signal that comes
    meanwhile is delivered afterwards, to the handler that was there before."""
    caught = []
    try:
        previous = {s: signal.signal(s, lambda signum, frame: caught.append(signum))
                    for s in (signal.SIGINT, signal.SIGTERM)}
    except ValueError:  # not the main thread: signals never reach this thread's code
        previous = {}
    try:
        yield
    finally:
        for s, handler in previous.items():
            signal.signal(s, handler)
        if caught:
            signal.raise_signal(caught[0])


class OutputFolder:
    """``--out``, written all or nothing. A run that fails or is interrupted before :meth:`commit` leaves the
    folder exactly as it was. Use it as a context manager: on leaving, the staging folder is removed and the
    lock released."""

    def __init__(self, out_dir, into_existing: bool = False, option: str = "--out"):
        self.final = Path(out_dir)                      # as the user named it, for messages
        self.real = Path(os.path.realpath(out_dir))     # resolved once: a symlink stays, and its target is written
        self.into_existing = into_existing
        self.path: Optional[Path] = None                # the staging folder
        self._option, self._lock, self._created = option, None, False
        if self.real.exists() and not self.real.is_dir():
            raise OutputError(f"{option}: {out_dir} exists and is not a folder")
        if self.real.parent == self.real:
            raise OutputError(f"{option}: {out_dir} is the root folder; choose a folder of its own")
        try:
            self._take_lock()
            try:
                self.real.mkdir()
                self._created = True
            except FileExistsError:
                pass
            self._check_contents()
            self._remove_stale()
            self.path = Path(tempfile.mkdtemp(prefix=STAGING, dir=self.real))
        except OSError as e:
            self.close()
            raise OutputError(f"{option}: cannot write in {out_dir}: {e.strerror or e}") from None
        except BaseException:
            self.close()
            raise

    @property
    def lock_path(self) -> Path:
        """Beside the real folder (kept there: removing it would race with a third run)."""
        return self.real.parent / f".{self.real.name}.lock"

    def _take_lock(self) -> None:
        """flock on the lock file, for the whole run. The kernel releases it however the process ends."""
        self.real.parent.mkdir(parents=True, exist_ok=True)
        # O_NONBLOCK: a FIFO put there refuses at once instead of blocking; O_NOFOLLOW: no link followed.
        self._lock = os.open(self.lock_path, os.O_WRONLY | os.O_CREAT | os.O_APPEND | os.O_NONBLOCK | os.O_NOFOLLOW,
                             0o666)
        if not stat.S_ISREG(os.fstat(self._lock).st_mode):
            raise OutputError(f"{self._option}: the lock {self.lock_path} is {_kind(os.fstat(self._lock).st_mode)}")
        try:
            fcntl.flock(self._lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError as e:
            if e.errno not in (errno.EAGAIN, errno.EACCES, errno.EWOULDBLOCK):
                raise
            raise OutputError(f"{self._option}: {self.final} is being written by another graspopt run (lock "
                              f"{self.lock_path}); wait for it to finish or choose another folder") from None

    def _check_contents(self) -> None:
        """Refuse a folder that graspopt could not write without replacing what is not its own."""
        foreign = []
        with os.scandir(self.real) as entries:
            for entry in sorted(entries, key=lambda e: e.name):
                if entry.name in OURS:
                    if not entry.is_file(follow_symlinks=False):  # even with into_existing: commit() would replace it
                        raise OutputError(
                            f"{self._option}: {self.final / entry.name} is {_kind(os.lstat(entry.path).st_mode)}, "
                            "not a file graspopt wrote, and graspopt writes a file by that name: move it away or "
                            "choose another folder")
                elif not (entry.name.startswith(STAGING) and entry.is_dir(follow_symlinks=False)
                          or entry.name.startswith(PROBE) and entry.is_file(follow_symlinks=False)):
                    foreign.append(entry.name + ("/" if entry.is_dir(follow_symlinks=False) else ""))
        if foreign and not self.into_existing:
            shown = ", ".join(foreign[:3]) + (f" and {len(foreign) - 3} more" if len(foreign) > 3 else "")
            raise OutputError(
                f"{self._option}: {self.final} holds files graspopt did not write ({shown}); graspopt writes only "
                "into a new or empty folder or one holding its own results: choose another folder, or pass "
                "--into-existing to write its files beside them (they are left as they are)")

    def _remove_stale(self) -> None:
        """What a killed run left: staging folders and probes inside the folder, and staging folders beside it
        named as graspopt named them before issue 24. They are stale, because the lock is ours now."""
        beside = f".{self.real.name}.new-"
        for folder, ours in ((self.real, lambda e: e.name.startswith((STAGING, PROBE))),
                             (self.real.parent, lambda e: e.name.startswith(beside))):
            try:
                with os.scandir(folder) as entries:
                    stale = [e for e in entries if ours(e)]
            except OSError:  # a parent that may be written but not listed: nothing of ours can be found there
                continue
            for e in stale:
                if e.is_dir(follow_symlinks=False):
                    _remove_staging(Path(e.path))
                elif e.name.startswith(PROBE) and e.is_file(follow_symlinks=False):
                    os.unlink(e.path)

    def own_paths(self) -> dict:
        """The paths of this run's own files, resolved, with what each one is: --values may be none of them."""
        own = {self.real / n: f"a file this run writes into {self._option} ({n})" for n in OURS}
        own[self.lock_path] = f"the lock of {self._option}"
        return own

    def commit(self) -> None:
        """Move each staged file into place with os.replace, and remove our files that this run did not write.
        The old result.json goes first and the new one comes last, so a result.json never sits beside another
        run's figures, not even midway. SIGINT and SIGTERM are held off meanwhile."""
        written = {n for n in os.listdir(self.path) if n in OURS}
        with signals_deferred():
            for name in OURS:  # all checked first: nothing is touched unless everything can be
                _require_regular(self.real / name)
            _remove_if_there(self.real / "result.json")
            for name in sorted(OURS, key=lambda n: n == "result.json"):
                if name in written:
                    os.replace(self.path / name, self.real / name)
                else:
                    _remove_if_there(self.real / name)

    def close(self) -> None:
        """Remove the staging folder (what commit() did not move), and --out itself if this run made it and it
        stayed empty. Then release the lock. A SIGTERM meanwhile waits until this is done."""
        with signals_deferred():
            if self.path is not None:
                _remove_staging(self.path)
                self.path = None
            if self._created:
                try:
                    os.rmdir(self.real)  # only if empty: after a failed first run, nothing is left behind
                except OSError:
                    pass
            if self._lock is not None:
                os.close(self._lock)
                self._lock = None

    def __enter__(self) -> "OutputFolder":
        return self

    def __exit__(self, *exc) -> bool:
        self.close()
        return False


def _remove_if_there(path: Path) -> None:
    try:
        os.unlink(path)
    except FileNotFoundError:
        pass


def check_writable(folder: Path, option: str) -> None:
    """Make the folder and prove that it is writable before any work, so that a run never ends in a write error."""
    try:
        folder.mkdir(parents=True, exist_ok=True)
        fd, probe = tempfile.mkstemp(prefix=PROBE, dir=folder)
        os.close(fd)
        os.unlink(probe)
    except OSError as e:
        raise OutputError(f"{option}: cannot write in {folder}: {e.strerror or e}") from None


def output_file(path, option: str, *, scenario=None, folder: Optional[OutputFolder] = None) -> Path:
    """Check --values or --json before any work, and return where to write it.

    The path is resolved once: a symlink stays, and its target is written. The target must be a regular
    file or nothing. It must not be the scenario file or one of the run's own files in ``folder``. Inside
    ``folder`` it is allowed only with into_existing, because it would make --out a folder that holds a file
    graspopt does not know as its own."""
    real = Path(os.path.realpath(path))
    shown = f"{path}" + (f" (that is, {real})" if real != Path(path).absolute() else "")
    not_these = dict(folder.own_paths()) if folder is not None else {}
    if scenario is not None:
        not_these[Path(os.path.realpath(scenario))] = "the scenario file"
    if real in not_these:
        raise OutputError(f"{option}: {shown} is {not_these[real]}; choose another path")
    try:
        mode = os.stat(real).st_mode
    except FileNotFoundError:
        mode = None
    except OSError as e:
        raise OutputError(f"{option}: cannot write {shown}: {e.strerror or e}") from None
    if mode is not None and not stat.S_ISREG(mode):
        raise OutputError(f"{option}: {shown} is {_kind(mode)}, not a regular file; graspopt writes only regular "
                          "files: choose another path")
    if folder is not None and not folder.into_existing and real.is_relative_to(folder.real):
        raise OutputError(f"{option}: {shown} is inside --out {folder.final}, which holds only graspopt's own "
                          "result files; write it elsewhere, or pass --into-existing")
    check_writable(real.parent, option)
    return real


def write_atomic(path, write) -> Path:
    """Call write(file) on a temporary file in path's folder, then os.replace it into place, so that the file is
    never half-written. Only a regular file is replaced, never a device, FIFO, socket or folder."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)
        with os.fdopen(fd, "w", encoding="utf-8", newline="") as f:
            write(f)
            f.flush()
            os.fsync(f.fileno())
        _require_regular(path)
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except OSError:
            pass
        raise
    return path
