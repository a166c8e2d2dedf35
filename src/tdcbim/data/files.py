"""Atomic output: a file appears under its final name only once it is complete.

Everything tdcbim writes goes to a temporary sibling (`.name.<pid>.tmp`), is flushed to
disk, and is then renamed over the final name, so an interrupted job leaves either the
old file or nothing, never a half-written file that looks complete. A write that fails
(read-only folder, full disk) raises OutputError naming the file, and leaves any earlier
file of that name untouched. An output that exists and is not a regular file (a device,
a FIFO, a folder) is refused, never replaced; so is a symbolic link to nothing. A link to a
regular file is replaced by the file written, as a file is (the file it named is left as it
was). A temporary sibling left by a killed writer
(its process gone) is removed by the next write of that file. `write_all` writes several
files all or nothing: every one under its temporary name first, then the renames.
`check_outputs` is the one check of a command's outputs before it runs: each must be a
regular file or nothing, not one of its inputs (the same resolved path, or the same
(st_dev, st_ino): a symbolic or hard link to one), and not shared with another output.
`sha256_file` is a file's digest, as provenance records and audit reports name it.
"""

from __future__ import annotations

import contextlib
import glob
import hashlib
import os
import stat
from pathlib import Path


class OutputError(OSError):
    """An output that could not be written; the message names the file and the reason."""


def _tmp_name(path: Path) -> Path:
    return path.with_name(f".{path.name}.{os.getpid()}.tmp")


def _kind(mode: int) -> str:
    kinds = [
        (stat.S_ISDIR, "a folder"),
        (stat.S_ISCHR, "a character device"),
        (stat.S_ISBLK, "a block device"),
        (stat.S_ISFIFO, "a FIFO"),
        (stat.S_ISSOCK, "a socket"),
    ]
    return next((what for test, what in kinds if test(mode)), "not a regular file")


def check_output(path: str | Path) -> Path:
    """`path` as an output: not empty, a regular file if it exists, not a symbolic link to
    nothing; else OutputError."""
    if str(path) == "":
        raise OutputError("cannot write '': an empty path")
    path = Path(path)
    try:
        mode = path.stat().st_mode
    except FileNotFoundError:
        if path.is_symlink():  # a link to nothing: renaming over it would drop the link
            raise OutputError(
                f"cannot write {path}: it is a symbolic link to {os.readlink(path)}, which does not exist"
            ) from None
        return path
    except OSError as exc:
        raise OutputError(f"cannot write {path}: {exc.strerror or exc}") from None
    if not stat.S_ISREG(mode):
        raise OutputError(f"cannot write {path}: it is {_kind(mode)}, not a regular file")
    return path


def check_outputs(outputs: list[tuple[str, str | Path]], inputs) -> None:
    """Refuse, with an OutputError naming the option, an output (option, path) that
    check_output refuses, that is one of `inputs` (None ones left out), or that is also
    an earlier output; nothing is written."""
    given = {}
    for path in inputs:
        for key in [] if path is None else _identities(path):
            given.setdefault(key, path)
    seen: dict[tuple, str] = {}
    for option, path in outputs:
        try:
            check_output(path)
        except OutputError as exc:
            raise OutputError(f"{option}: {exc}") from None
        keys = _identities(path)
        source = next((given[k] for k in keys if k in given), None)
        if source is not None:
            link = "" if str(source) == str(path) else f" ({source}, the same file)"
            raise OutputError(f"{option}: {path} is also an input{link}; write the output elsewhere")
        other = next((seen[k] for k in keys if k in seen), None)
        if other is not None:
            raise OutputError(f"{option}: {path} is also {other}; two outputs cannot share one file")
        seen |= {k: f"{option} {path}" for k in keys}


def _identities(path: str | Path) -> list[tuple]:
    """What makes two paths one file: the resolved path, and (st_dev, st_ino) of what exists."""
    found: list[tuple] = [("path", os.path.realpath(path))]
    with contextlib.suppress(OSError):
        st = os.stat(path)
        found.append(("inode", st.st_dev, st.st_ino))
    return found


def remove_stale_tmp(path: Path) -> None:
    """Remove the temporary siblings of `path` whose writing process is gone (killed)."""
    with contextlib.suppress(OSError):
        for tmp in path.parent.glob(f".{glob.escape(path.name)}.*.tmp"):
            pid = tmp.name[len(path.name) + 2 : -4]
            if pid.isdigit() and not _alive(int(pid)):
                with contextlib.suppress(OSError):
                    tmp.unlink()


def _alive(pid: int) -> bool:
    if pid == os.getpid():
        return True
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except OSError:
        return True
    return True


@contextlib.contextmanager
def atomic_path(path: str | Path):
    """Yield a temporary path to write; on success it is renamed to `path`."""
    path = check_output(path)
    tmp = _tmp_name(path)
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        remove_stale_tmp(path)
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


def write_all(files: dict[Path, bytes]) -> None:
    """Write every file (path -> bytes), all or nothing: each is written and flushed under
    its temporary name first; only when all are, they are renamed to their final names.
    A failure leaves every earlier file as it was and no temporary file."""
    paths = [check_output(p) for p in files]
    with contextlib.ExitStack() as stack:
        tmps = [stack.enter_context(_written(p, data)) for p, data in zip(paths, files.values())]
        for tmp, path in zip(tmps, paths):
            try:
                os.replace(tmp, path)
            except OSError as exc:
                raise OutputError(f"cannot write {path}: {exc.strerror or exc}") from None


@contextlib.contextmanager
def _written(path: Path, data: bytes):
    """`data` in `path`'s temporary sibling, flushed; the sibling is removed on the way out."""
    tmp = _tmp_name(path)
    try:
        try:
            path.parent.mkdir(parents=True, exist_ok=True)
            remove_stale_tmp(path)
            with open(tmp, "wb") as fh:
                fh.write(data)
                fh.flush()
                os.fsync(fh.fileno())
        except OSError as exc:
            raise OutputError(f"cannot write {path}: {exc.strerror or exc}") from None
        yield tmp
    finally:
        with contextlib.suppress(OSError):
            tmp.unlink()


def write_text(path: str | Path, text: str) -> None:
    write_bytes(path, text.encode())


def sha256_file(path: str | Path) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as fh:
        for block in iter(lambda: fh.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()
