"""The error every reader raises, and opening (possibly compressed) text files."""

from __future__ import annotations

import bz2
import gzip
import os
from collections.abc import Iterator
from pathlib import Path

__all__ = ["FileFormatError", "numbered_lines", "open_text"]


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
        self.path = str(path)
        self.line = line
        self.reason = reason
        where = f"{self.path}:{line}" if line is not None else self.path
        super().__init__(f"{where}: {reason}")


def open_text(path, mode: str = "r"):
    """Open a text file, transparently (de)compressing ``.bz2`` and ``.gz``.

    Parameters
    ----------
    path : str or os.PathLike
    mode : {"r", "w"}

    Raises
    ------
    FileNotFoundError
        When reading a file that does not exist.
    """
    path = Path(os.fspath(path))
    kwargs = {"encoding": "utf-8", "errors": "replace"} if mode == "r" else {"encoding": "utf-8"}
    if path.suffix == ".bz2":
        return bz2.open(path, mode + "t", **kwargs)
    if path.suffix == ".gz":
        return gzip.open(path, mode + "t", **kwargs)
    return open(path, mode, newline="\n" if mode == "w" else None, **kwargs)


def numbered_lines(path, handle) -> Iterator[tuple[int, str]]:
    """Yield ``(line_number, line)`` from an open file, turning a truncated or corrupt
    compressed stream into a :class:`FileFormatError` at the line where it broke off."""
    number = 0
    try:
        for number, line in enumerate(handle, start=1):
            yield number, line
    except (EOFError, OSError) as exc:
        raise FileFormatError(
            path, number + 1, f"compressed data ends or is corrupt after line {number} ({exc})"
        ) from None
