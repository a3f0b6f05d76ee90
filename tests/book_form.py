"""How a chapter reads as a page: its code and prose lines, its longest code cell, its ``def``s.

``python tests/book_form.py`` prints the table for every chapter; ``tests/test_book_form.py``
holds the chapters to the targets. Lines are the non-blank source lines of the jupytext cells
(markdown cells for prose, code cells for code), so a line of prose is a line a reader reads.
"""

from __future__ import annotations

import re
import sys
from dataclasses import dataclass
from pathlib import Path

import jupytext

ROOT = Path(__file__).resolve().parents[1]
DEF = re.compile(r"^\s*(async\s+)?def\s")
CHAPTER_TARGETS = {"max_code_to_prose": 1.0, "max_cell_lines": 25, "max_defs": 2}


@dataclass(frozen=True)
class Form:
    """The measures of one chapter file."""

    chapter: str
    code: int
    prose: int
    longest_cell: int
    defs: int

    @property
    def ratio(self) -> float:
        return self.code / max(self.prose, 1)


def _lines(source: str) -> list[str]:
    return [line for line in source.splitlines() if line.strip()]


def measure(path: Path) -> Form:
    """The code and prose lines, longest code cell (lines) and ``def`` count of a chapter."""
    cells = jupytext.read(path).cells
    code = [_lines(c.source) for c in cells if c.cell_type == "code"]
    prose = [_lines(c.source) for c in cells if c.cell_type == "markdown"]
    return Form(
        chapter=path.stem,
        code=sum(map(len, code)),
        prose=sum(map(len, prose)),
        longest_cell=max(map(len, code), default=0),
        defs=sum(bool(DEF.match(line)) for cell in code for line in cell),
    )


def chapters() -> list[Path]:
    return sorted((ROOT / "book").glob("[0-9][0-9]_*.py"))


if __name__ == "__main__":
    paths = [Path(p) for p in sys.argv[1:]] or chapters()
    print(f"{'chapter':28} {'code':>5} {'prose':>5} {'ratio':>5} {'longest':>7} {'defs':>4}")
    for form in map(measure, paths):
        print(
            f"{form.chapter:28} {form.code:5d} {form.prose:5d} {form.ratio:5.1f} "
            f"{form.longest_cell:7d} {form.defs:4d}"
        )
