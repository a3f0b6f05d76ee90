"""Chapter results: the key numbers each chapter writes to ``build/<mode>/results/NN_topic.json``,
which the tests check and the book's front page collects.

Besides its own numbers, a chapter lists what it reproduces of the thesis under the key
``"reproduction"``: one :func:`reproduction_row` per figure, table or number of the thesis's
targets (``data/thesis_targets.md``), with the thesis's value, ours and a status. The front page
gathers them with :func:`collect_reproduction` into one table, and :func:`target_refs` says which
targets no chapter has answered.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np

__all__ = [
    "STATUSES",
    "collect_reproduction",
    "format_mean_sd",
    "read_results",
    "reproduction_row",
    "target_refs",
    "write_results",
]

STATUSES = ("reproduced", "differs", "stand-in", "not reproduced")
"""``reproduced``: ours agrees with the thesis's value or trend; ``differs``: it does not, and the
note says why; ``stand-in``: the thesis's item needs hardware, a building or data we do not have,
and the note says what stands in for it; ``not reproduced``: not attempted, with the reason."""


def _plain(value):
    if isinstance(value, dict):
        return {str(k): _plain(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_plain(v) for v in value]
    if isinstance(value, np.ndarray):
        return _plain(value.tolist())
    if isinstance(value, np.generic):
        return _plain(value.item())
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


def format_mean_sd(mean: float, sd: float | None, *, digits: int = 1, unit: str = "") -> str:
    """A mean and its σ as text: ``"1.2 ± 0.3 cm"``.

    Parameters
    ----------
    mean : float
        ``"n/a"`` when not finite.
    sd : float or None
        Left out (``"1.2 cm"``) when None or not finite: no spread to show (one trial).
    digits : int
        Decimals of both.
    unit : str
        Appended after a space when given.
    """
    if mean is None or not math.isfinite(mean):
        return "n/a"
    text = f"{mean:.{digits}f}"
    if sd is not None and math.isfinite(sd):
        text += f" ± {sd:.{digits}f}"
    return f"{text} {unit}" if unit else text


def write_results(directory, chapter: str, results: dict) -> Path:
    """Write a chapter's results as JSON (NumPy values converted, non-finite numbers as null).

    Parameters
    ----------
    directory : str or os.PathLike
        Created if missing.
    chapter : str
        File stem, such as ``"01_scanner_simulation"``.
    results : dict

    Returns
    -------
    pathlib.Path
        The file written.
    """
    path = Path(directory) / f"{chapter}.json"
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(_plain(results), indent=2, sort_keys=True) + "\n")
    return path


def read_results(directory, chapter: str) -> dict:
    """Read what :func:`write_results` wrote."""
    return json.loads((Path(directory) / f"{chapter}.json").read_text())


def reproduction_row(
    ref: str, what: str, thesis: str, ours: str, status: str, note: str = ""
) -> dict:
    """One row of the reproduction summary.

    Parameters
    ----------
    ref : str
        The thesis's reference as ``data/thesis_targets.md`` spells it (``"Fig 4.13"``,
        ``"Fig 3.11, eq 3.7"``).
    what : str
        What is compared, in a few words.
    thesis, ours : str
        The thesis's value and ours, with units (ours formatted from the computed numbers).
    status : str
        One of :data:`STATUSES`.
    note : str
        One sentence: why they differ, or what stands in for what.

    Raises
    ------
    ValueError
        On an unknown status, an empty ref, or a ``differs`` or ``stand-in`` row without a note.
    """
    if status not in STATUSES:
        raise ValueError(f"Expected a status among {', '.join(STATUSES)}, got {status!r}")
    if not str(ref).strip():
        raise ValueError("Expected a thesis reference, got an empty one")
    if status != "reproduced" and not note.strip():
        raise ValueError(f"a {status!r} row needs a note saying why ({ref})")
    return {
        "ref": str(ref).strip(),
        "what": what,
        "thesis": thesis,
        "ours": ours,
        "status": status,
        "note": note,
    }


def collect_reproduction(directory) -> list[dict]:
    """Every chapter's reproduction rows, in chapter order, each with its ``chapter`` stem.

    Parameters
    ----------
    directory : str or os.PathLike
        The results directory the chapters wrote to.

    Returns
    -------
    list of dict
        Rows as :func:`reproduction_row` made them, plus ``chapter``.
    """
    rows = []
    for path in sorted(Path(directory).glob("[0-9][0-9]_*.json")):
        results = json.loads(path.read_text())
        for row in results.get("reproduction", []):
            rows.append({"chapter": path.stem, **row})
    return rows


def target_refs(path) -> list[str]:
    """The refs (first column) of every table row of a targets file such as
    ``data/thesis_targets.md``, in order."""
    refs = []
    for line in Path(path).read_text().splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if not line.lstrip().startswith("|") or len(cells) < 3:
            continue
        if cells[0] in ("ref", "") or set(cells[0]) <= set("-: "):
            continue
        refs.append(cells[0])
    return refs
