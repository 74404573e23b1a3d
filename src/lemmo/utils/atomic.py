"""Atomic writes: a crash never leaves a half-written file under the final name, nor a temporary file for good.

Each output (a file, or a folder with `atomic_dir`) is written to `.<name>.<pid>.<random>.lemmo-tmp` beside it, made durable (fsync), given the mode a
plainly created file would have (0666 less the umask), and renamed onto the final name only once everything
succeeded. A temporary file is removed when the write fails, when the process gets SIGTERM, and, if the process
was killed outright (SIGKILL, power loss), by the next write beside it once its process is gone.
"""

from __future__ import annotations

import contextlib
import os
import re
import secrets
import shutil
import signal
import threading
from collections.abc import Iterator
from pathlib import Path

TEMP_SUFFIX = ".lemmo-tmp"
_TEMP_NAME = re.compile(r"^\.(?P<name>.+)\.(?P<pid>\d+)\.[0-9a-f]{8}" + re.escape(TEMP_SUFFIX) + "$")
_live: set[Path] = set()  # temporary files this process is writing
_lock = threading.Lock()
_previous_sigterm: object = None
_handler_installed = False


def temp_path(final: Path) -> Path:
    """A fresh temporary name beside `final` that names this process."""
    return final.parent / f".{final.name}.{os.getpid()}.{secrets.token_hex(4)}{TEMP_SUFFIX}"


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # another user's process
        return True
    return True


def remove_stale(final: Path) -> list[Path]:
    """Remove the temporary files of `final` left by processes that no longer run; returns what was removed."""
    removed = []
    with contextlib.suppress(OSError):
        for entry in final.parent.iterdir():
            match = _TEMP_NAME.match(entry.name)
            if match and match["name"] == final.name and not _alive(int(match["pid"])):
                with contextlib.suppress(OSError):
                    _remove(entry)
                    removed.append(entry)
    return removed


def _remove(path: Path) -> None:
    """A temporary file, or a temporary folder with everything in it."""
    if path.is_dir() and not path.is_symlink():
        shutil.rmtree(path)
    else:
        path.unlink()


def _umask() -> int:
    """The process's umask, read without changing it (Linux), else set and restored."""
    with contextlib.suppress(OSError, ValueError):
        for line in Path("/proc/self/status").read_text().splitlines():
            if line.startswith("Umask:"):
                return int(line.split()[1], 8)
    with _lock:
        mask = os.umask(0o022)
        os.umask(mask)
    return mask


def _on_sigterm(signum, frame) -> None:
    """Remove every temporary file being written, then do what SIGTERM did before (by default: terminate)."""
    for tmp in list(_live):
        with contextlib.suppress(OSError):
            _remove(tmp)
    if callable(_previous_sigterm):
        _previous_sigterm(signum, frame)
        return
    if _previous_sigterm == signal.SIG_IGN:
        return
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    os.kill(os.getpid(), signal.SIGTERM)


def _install_sigterm_handler() -> None:
    global _handler_installed, _previous_sigterm
    if _handler_installed or threading.current_thread() is not threading.main_thread():
        return
    _previous_sigterm = signal.getsignal(signal.SIGTERM)
    signal.signal(signal.SIGTERM, _on_sigterm)
    _handler_installed = True


@contextlib.contextmanager
def atomic_path(final: str | Path, mode: int | None = None) -> Iterator[Path]:
    """Yield a temporary path beside `final`; when the block succeeds it is flushed to disk and renamed onto `final`.

    On an exception (one raised while closing or flushing included) the temporary file is removed and `final` is
    left as it was. The file gets the permissions a new file gets (0666 less the umask), or `mode` (e.g. 0600 for a
    secret key: the file is never readable by others, not even while it is written).
    """
    final = Path(final)
    final.parent.mkdir(parents=True, exist_ok=True)
    remove_stale(final)
    _install_sigterm_handler()
    tmp = temp_path(final)
    fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o600)
    os.close(fd)
    _live.add(tmp)
    try:
        yield tmp
        with open(tmp, "rb+") as fh:
            os.fsync(fh.fileno())
        os.chmod(tmp, 0o666 & ~_umask() if mode is None else mode)
        os.replace(tmp, final)
    finally:
        _live.discard(tmp)
        if tmp.exists():
            tmp.unlink()


@contextlib.contextmanager
def atomic_dir(final: str | Path) -> Iterator[Path]:
    """Yield an empty temporary folder beside `final` (which must not exist); when the block succeeds it is renamed
    onto `final`. On an exception, SIGTERM, or (by the next run) after the process was killed, it is removed."""
    final = Path(final)
    final.parent.mkdir(parents=True, exist_ok=True)
    remove_stale(final)
    _install_sigterm_handler()
    tmp = temp_path(final)
    tmp.mkdir(mode=0o777)  # the umask applies, as to any folder the user creates
    _live.add(tmp)
    try:
        yield tmp
        os.rename(tmp, final)
    finally:
        _live.discard(tmp)
        if tmp.exists():
            shutil.rmtree(tmp, ignore_errors=True)


def write_text_atomic(path: str | Path, text: str) -> Path:
    """Write `text` (UTF-8) to `path` atomically and return the path."""
    with atomic_path(path) as tmp:
        tmp.write_text(text, encoding="utf-8")
    return Path(path)
