"""The error every reader raises, opening (possibly compressed) text files, and writing them
safely: whole or not at all, never over an input."""

from __future__ import annotations

import bz2
import contextlib
import gzip
import json
import os
import tempfile
import zlib
from collections.abc import Iterable, Iterator
from pathlib import Path

__all__ = [
    "FileFormatError",
    "atomic_output",
    "check_outputs",
    "numbered_lines",
    "open_text",
    "read_json_object",
]


MAX_REASON = 200
"""Longest reason a :class:`FileFormatError` carries (characters): a message stays one line."""

MAX_MAGNITUDE = 1e9
"""Largest coordinate (metres) or time stamp magnitude a trajectory or relation file may hold
beyond its time stamps' own: larger values are no 2D laser run, and squaring them overflows."""


class FileFormatError(ValueError):
    """A file that cannot be read as the format it should have.

    Attributes
    ----------
    path : str
        The file.
    line : int or None
        1-based line number, when the problem is on one line.
    reason : str
        What is wrong.
    """

    def __init__(self, path, line: int | None, reason: str):
        reason = " ".join(str(reason).split())  # one line
        if len(reason) > MAX_REASON:
            reason = reason[: MAX_REASON - 1] + "…"
        self.path = str(path)
        self.line = line
        self.reason = reason
        where = f"{self.path}:{line}" if line is not None else self.path
        super().__init__(f"{where}: {reason}")


def open_text(path, mode: str = "r"):
    """Open a text file, transparently (de)compressing ``.bz2`` and ``.gz``.

    A file opened for writing is written whole or not at all (:func:`atomic_output`): the text
    goes to a temporary file beside it, renamed into place when the file is closed without an
    error.

    Parameters
    ----------
    path : str or os.PathLike
    mode : {"r", "w"}

    Raises
    ------
    FileNotFoundError
        When reading a file that does not exist, or writing into a directory that does not.
    """
    if mode == "w":
        return _atomic_text(path)
    if mode != "r":
        raise ValueError(f"Expected mode 'r' or 'w', got {mode!r}")
    path = Path(os.fspath(path))
    handle = _open_text(path, "r")
    return _CheckedReader(path, handle) if path.suffix in (".bz2", ".gz") else handle


_CORRUPT = (EOFError, OSError, zlib.error)
"""What reading a truncated or corrupt ``.bz2``/``.gz`` stream raises."""


class _CorruptData(FileFormatError):
    """Truncated or corrupt compressed data (``detail``: what the decompressor said)."""

    def __init__(self, path, detail: BaseException):
        self.detail = str(detail)
        super().__init__(path, None, f"compressed data ends or is corrupt ({self.detail})")


class _CheckedReader:
    """A compressed text file whose truncated or corrupt data raises :class:`FileFormatError`
    naming the file, whichever way it is read (``read``, ``readline``, iteration)."""

    def __init__(self, path: Path, handle):
        self._path, self._handle = path, handle

    def _fail(self, exc: BaseException):
        return _CorruptData(self._path, exc)

    def read(self, size: int = -1) -> str:
        try:
            return self._handle.read(size)
        except _CORRUPT as exc:
            raise self._fail(exc) from None

    def readline(self, size: int = -1) -> str:
        try:
            return self._handle.readline(size)
        except _CORRUPT as exc:
            raise self._fail(exc) from None

    def __iter__(self):
        return self

    def __next__(self) -> str:
        try:
            return next(self._handle)
        except _CORRUPT as exc:
            raise self._fail(exc) from None

    def close(self) -> None:
        self._handle.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc_info) -> None:
        self.close()


def _open_text(path: Path, mode: str, name: Path | None = None):
    """``path`` opened as text, compressed as the suffix of ``name`` (default ``path``) says."""
    kwargs = {"encoding": "utf-8", "errors": "replace"} if mode == "r" else {"encoding": "utf-8"}
    suffix = (name or path).suffix
    if suffix == ".bz2":
        return bz2.open(path, mode + "t", **kwargs)
    if suffix == ".gz":
        return gzip.open(path, mode + "t", **kwargs)
    return open(path, mode, newline="\n" if mode == "w" else None, **kwargs)


@contextlib.contextmanager
def _atomic_text(path):
    with atomic_output(path) as temporary:
        with _open_text(temporary, "w", name=Path(os.fspath(path))) as handle:
            yield handle


@contextlib.contextmanager
def atomic_output(path) -> Iterator[Path]:
    """A temporary path to write ``path`` to, renamed over ``path`` when the block succeeds.

    The temporary file lies in the directory of ``path`` (of its target, when ``path`` is a
    symbolic link: the link is kept and the file it names replaced), so the rename is atomic: a
    reader never sees half a file, and a failed or interrupted write leaves what was there
    before. The file gets the permissions a new file would get (the umask applies).

    Parameters
    ----------
    path : str or os.PathLike

    Yields
    ------
    pathlib.Path
        Where to write.

    Raises
    ------
    FileNotFoundError
        When the directory does not exist.
    IsADirectoryError
        When ``path`` is a directory.
    """
    target = Path(os.path.realpath(os.fspath(path)))
    if target.is_dir():
        raise IsADirectoryError(f"{os.fspath(path)}: is a directory, not a file to write")
    if not target.parent.is_dir():
        raise FileNotFoundError(f"{os.fspath(path)}: directory {target.parent} does not exist")
    fd, name = tempfile.mkstemp(prefix=f".{target.name}.", suffix=".part", dir=target.parent)
    os.close(fd)
    temporary = Path(name)
    try:
        yield temporary
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(temporary, 0o666 & ~umask)
        os.replace(temporary, target)
    except BaseException:
        temporary.unlink(missing_ok=True)
        raise


def check_outputs(outputs: Iterable, inputs: Iterable = ()) -> None:
    """Refuse, before any work, outputs that would be lost or would clobber an input.

    Parameters
    ----------
    outputs : iterable of str or os.PathLike or None
        Files to be written (``None`` entries are ignored).
    inputs : iterable of str or os.PathLike or None
        Files (or bag directories) to be read.

    Raises
    ------
    ValueError
        When an output is the same file as an input (after resolving links, also through
        another name of the same file) or as another output.
    FileNotFoundError
        When an output's directory does not exist.
    IsADirectoryError
        When an output is an existing directory.
    PermissionError
        When an output's directory cannot be written.
    """
    seen: dict[str, str] = {}
    read = [Path(os.fspath(p)) for p in inputs if p is not None]
    for output in (Path(os.fspath(p)) for p in outputs if p is not None):
        target = Path(os.path.realpath(output))
        for source in read:
            if _same_file(target, source):
                raise ValueError(f"output {output} is the input {source}; it would be overwritten")
        if str(target) in seen:
            raise ValueError(f"outputs {seen[str(target)]} and {output} are the same file")
        seen[str(target)] = str(output)
        if target.is_dir():
            raise IsADirectoryError(f"output {output} is a directory, not a file to write")
        if not target.parent.is_dir():
            raise FileNotFoundError(f"output {output}: directory {target.parent} does not exist")
        if not os.access(target.parent, os.W_OK | os.X_OK):
            raise PermissionError(f"output {output}: directory {target.parent} is not writable")


def _same_file(target: Path, source: Path) -> bool:
    """Whether writing ``target`` would replace ``source`` or a file inside it (a bag folder)."""
    real = Path(os.path.realpath(source))
    if target == real or real in target.parents:
        return True
    try:
        return target.exists() and os.path.samefile(target, real)
    except OSError:
        return False


def numbered_lines(path, handle) -> Iterator[tuple[int, str]]:
    """Yield ``(line_number, line)`` from an open file, turning a truncated or corrupt
    compressed stream into a :class:`FileFormatError` at the line where it broke off."""
    number = 0
    try:
        for number, line in enumerate(handle, start=1):
            yield number, line
    except (*_CORRUPT, _CorruptData) as exc:
        detail = exc.detail if isinstance(exc, _CorruptData) else str(exc)
        raise FileFormatError(
            path, number + 1, f"compressed data ends or is corrupt after line {number} ({detail})"
        ) from None


def read_json_object(path) -> tuple[dict, str]:
    """The JSON object a (possibly compressed) file holds, and the text it was read from (to
    find a field's line in).

    Raises
    ------
    FileFormatError
        Naming the file (and the line where the text stops being JSON): not JSON, nested too
        deeply for the parser, or not an object.
    FileNotFoundError
        When the file does not exist.
    """
    with open_text(path) as handle:
        text = handle.read()
    try:
        doc = json.loads(text)
    except json.JSONDecodeError as exc:
        raise FileFormatError(path, exc.lineno, f"not valid JSON: {exc.msg}") from None
    except RecursionError:
        raise FileFormatError(path, None, "not valid JSON: nested too deeply") from None
    except ValueError as exc:  # what json refuses beyond its syntax: a 5000-digit integer
        raise FileFormatError(path, None, f"not valid JSON: {exc}") from None
    if not isinstance(doc, dict):
        raise FileFormatError(path, None, f"expected a JSON object, got a {type(doc).__name__}")
    return doc, text
