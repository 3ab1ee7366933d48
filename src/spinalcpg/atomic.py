"""Atomic output files: every file the package writes goes through :func:`atomic_output`.

The content is written to a temporary file in the target's folder and renamed
over the target only when it is complete, so a reader never sees a half-written
file and a failed or interrupted write (a full disk, Ctrl-C, an exception of the
writer) leaves the old file exactly as it was. A new file gets the mode the
umask gives (``0o666 & ~umask``), an existing file keeps its mode, and a
symbolic link stays a link: its target is the file written.
"""

from __future__ import annotations

import contextlib
import json
import os
import stat
import tempfile
from collections.abc import Iterator
from os import PathLike
from pathlib import Path


def check_output_path(name: str, path: str | PathLike, suffixes: tuple[str, ...] = ()) -> Path:
    """``path`` as a Path, or ValueError naming ``name`` (an option or argument).

    It must be non-empty, not a folder, end in one of ``suffixes`` (case-insensitive;
    any suffix when empty), and its folder must exist and be writable. Nothing is created.
    """
    text = os.fspath(path)
    if not isinstance(text, str) or not text.strip():
        raise ValueError(f"{name} must be a file name, got {text!r}")
    target = Path(os.path.realpath(text))
    if suffixes and Path(text).suffix.lower() not in suffixes:
        raise ValueError(f"{name} must end in {' or '.join(suffixes)}, got {text!r}")
    if target.is_dir() or text.endswith(os.sep):
        raise ValueError(f"{name} must be a file, not a folder, got {text!r}")
    if not target.parent.is_dir():
        raise ValueError(f"{name}: the folder {str(target.parent)!r} of {text!r} does not exist")
    if not os.access(target.parent, os.W_OK | os.X_OK):
        raise ValueError(f"{name}: the folder {str(target.parent)!r} of {text!r} is not writable")
    return Path(text)


@contextlib.contextmanager
def atomic_output(path: str | PathLike) -> Iterator[Path]:
    """Yield a temporary path beside ``path`` (same suffix); rename it over ``path`` on success.

    The caller writes the whole file to the yielded path (``savefig``, a video
    writer, ``Path.write_text``). On leaving the block normally the file is
    flushed to disk, given its mode and renamed over the target; on any
    exception (KeyboardInterrupt included) it is removed and the target is left
    untouched.

    Raises:
        ValueError: ``path`` is empty or a folder, or its folder cannot be written
            (naming the file and the reason).
    """
    target = Path(os.path.realpath(check_output_path("output file", path)))
    try:
        fd, tmp_name = tempfile.mkstemp(prefix=f".{target.stem}.", suffix=f".tmp{target.suffix}", dir=target.parent)
    except OSError as exc:
        raise ValueError(f"{path}: cannot write a file in {str(target.parent)!r} ({exc.strerror or exc})") from None
    os.close(fd)
    tmp = Path(tmp_name)
    try:
        yield tmp
        _sync(tmp)
        os.chmod(tmp, _mode_for(target))
        os.replace(tmp, target)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            tmp.unlink()
        raise


def write_text_atomic(path: str | PathLike, text: str) -> None:
    """Write ``text`` (UTF-8) to ``path`` atomically (see :func:`atomic_output`)."""
    with atomic_output(path) as tmp:
        tmp.write_text(text, encoding="utf-8")


def write_json_atomic(path: str | PathLike, doc: object) -> None:
    """Write ``doc`` as indented JSON (no NaN or infinity) to ``path`` atomically."""
    write_text_atomic(path, json.dumps(doc, indent=2, allow_nan=False) + "\n")


def save_figure(fig, path: str | PathLike, **savefig_kwargs) -> None:
    """``fig.savefig`` (matplotlib) to ``path`` atomically; the format from the suffix, PNG without one."""
    fmt = Path(path).suffix.lstrip(".").lower() or "png"
    with atomic_output(path) as tmp:
        fig.savefig(tmp, format=fmt, **savefig_kwargs)


def _mode_for(target: Path) -> int:
    """The existing file's permission bits, or those the umask gives a new file."""
    try:
        return stat.S_IMODE(target.stat().st_mode)
    except FileNotFoundError:
        umask = os.umask(0)  # reading the umask means setting it; put it back at once
        os.umask(umask)
        return 0o666 & ~umask


def _sync(path: Path) -> None:
    with open(path, "rb+") as f:
        os.fsync(f.fileno())
