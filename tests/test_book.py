"""Every chapter of the book has its test module, which executes it in quick mode through
papermill (the ``executed`` fixture in conftest.py) and checks the numbers it records."""

from __future__ import annotations

from conftest import ROOT

CHAPTERS = sorted(p.stem for p in (ROOT / "book").glob("[0-9][0-9]_*.py"))


def test_every_chapter_has_a_test_module():
    missing = [c for c in CHAPTERS if not (ROOT / "tests" / f"test_book_{c}.py").is_file()]
    assert not missing, f"chapters without tests/test_book_<chapter>.py: {missing}"
