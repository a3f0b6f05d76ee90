"""Chapter results: the key numbers each chapter writes to ``build/<mode>/results/NN_topic.json``,
which the tests check and the book's summary collects."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np

__all__ = ["read_results", "write_results"]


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
