"""Prepare the executed chapters for Jupyter Book (a step of ``make book``).

``python book/prepare_notebooks.py NOTEBOOK...`` rewrites each notebook in place: the cells of
the chapter's parameters (tag ``parameters``) and the one papermill injects (tag
``injected-parameters``) get the tag ``remove-cell``, so the HTML page shows neither. Running it
again changes nothing.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

PARAMETER_TAGS = ("parameters", "injected-parameters")
REMOVE = "remove-cell"


def tag_parameter_cells(notebook: dict) -> int:
    """Add ``remove-cell`` to the parameter cells of a notebook (its JSON, changed in place).

    Parameters
    ----------
    notebook : dict
        The notebook as read by ``json.load``.

    Returns
    -------
    int
        How many cells were tagged now (0 when they already were).
    """
    tagged = 0
    for cell in notebook.get("cells", []):
        tags = cell.setdefault("metadata", {}).setdefault("tags", [])
        if any(tag in tags for tag in PARAMETER_TAGS) and REMOVE not in tags:
            tags.append(REMOVE)
            tagged += 1
    return tagged


def prepare(path: Path) -> int:
    """Tag the parameter cells of the notebook file ``path``; rewritten only when it changed."""
    notebook = json.loads(path.read_text(encoding="utf-8"))
    tagged = tag_parameter_cells(notebook)
    if tagged:
        text = json.dumps(notebook, indent=1, ensure_ascii=False) + "\n"
        path.write_text(text, encoding="utf-8")
    return tagged


if __name__ == "__main__":
    for name in sys.argv[1:]:
        prepare(Path(name))
