"""Atomic output: a file appears under its final name only once it is complete.

Everything tdcbim writes goes to a temporary sibling (`.name.<pid>.tmp`), is flushed to
disk, and is then renamed over the final name, so an interrupted job leaves either the
old file or nothing, never a half-written file that looks complete. A write that fails
(read-only folder, full disk) raises OutputError naming the file, and leaves any earlier
file of that name untouched.
"""

from __future__ import annotations

import contextlib
import os
from pathlib import Path


class OutputError(OSError):
    """An output that could not be written; the message names the file and the reason."""


def _tmp_name(path: Path) -> Path:
    return path.with_name(f".{path.name}.{os.getpid()}.tmp")


@contextlib.contextmanager
def atomic_path(path: str | Path):
    """Yield a temporary path to write; on success it is renamed to `path`."""
    path = Path(path)
    tmp = _tmp_name(path)
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        yield tmp
        with open(tmp, "rb+") as fh:
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except OSError as exc:
        raise OutputError(f"cannot write {path}: {exc.strerror or exc}") from None
    finally:
        with contextlib.suppress(OSError):
            tmp.unlink()


def write_bytes(path: str | Path, data: bytes) -> None:
    with atomic_path(path) as tmp:
        tmp.write_bytes(data)


def write_text(path: str | Path, text: str) -> None:
    write_bytes(path, text.encode())
