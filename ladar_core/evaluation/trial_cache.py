"""The on-disk cache of the experiments' trials: where it is, the key of a trial, and the files.

A sweep stores each trial's frame as ``<key>.pkl`` (pandas pickle: pyarrow is not a
dependency) in the cache directory and reuses it in later sweeps. The default directory
(:func:`default_cache_dir`, resolved each time a sweep uses it, not at import) is
``$LADAR_CACHE_DIR/experiments`` when the environment variable ``LADAR_CACHE_DIR`` names a
directory (the Makefile sets it to ``build/cache`` for the tests and the book), else
``experiments`` in the user cache directory (``platformdirs.user_cache_dir("ladar")``, e.g.
``~/.cache/ladar/experiments`` on Linux). The key (:func:`cache_key`) is a SHA-256 of the
trial's parameters (scene and trajectory objects by their contents),
``ladar_core.__version__`` and a hash of the package's sources and profile command files, so
that any change of the code invalidates the cache. Files are written to a temporary name and
renamed, so concurrent sweeps never see half a file; a file that cannot be read (another pandas
version, damage) is computed again.
"""

from __future__ import annotations

import functools
import hashlib
import os
import tempfile
from pathlib import Path

import pandas as pd

from .. import __version__
from ..vehicle import CACHE_ENV, PROFILE_NAMES, profile_file
from .trials import Trial, _digest

__all__ = [
    "CACHE_SUBDIR",
    "cache_key",
    "default_cache_dir",
    "resolve_cache_dir",
]


CACHE_SUBDIR = "experiments"
"""The directory of the trials under the cache root (``$LADAR_CACHE_DIR`` or the user cache)."""


def default_cache_dir() -> Path:
    """The default cache directory of the trials, resolved now.

    Returns
    -------
    pathlib.Path
        ``$LADAR_CACHE_DIR/experiments`` when the environment variable is set and not empty,
        else ``platformdirs.user_cache_dir("ladar") / "experiments"``. Not created here.
    """
    root = os.environ.get(CACHE_ENV)
    if not root:
        import platformdirs

        root = platformdirs.user_cache_dir("ladar")
    return Path(root).expanduser() / CACHE_SUBDIR


def resolve_cache_dir(cache_dir) -> Path | None:
    """The cache directory a sweep uses for its ``cache_dir`` argument.

    Parameters
    ----------
    cache_dir : str or os.PathLike or None or False
        A directory; None: :func:`default_cache_dir`; False: no cache.

    Returns
    -------
    pathlib.Path or None
        None for no cache.
    """
    if cache_dir is None:
        return default_cache_dir()
    if cache_dir is False:
        return None
    return Path(cache_dir)


_PACKAGE_DIR = Path(__file__).resolve().parent.parent


@functools.lru_cache(maxsize=1)
def _source_hash() -> str:
    """SHA-256 of the package's Python sources and the profile command files."""
    digest = hashlib.sha256()
    files = sorted(_PACKAGE_DIR.rglob("*.py")) + [profile_file(n) for n in sorted(PROFILE_NAMES)]
    for path in files:
        digest.update(path.name.encode())
        digest.update(path.read_bytes())
    return digest.hexdigest()


def cache_key(trial: Trial) -> str:
    """The cache key of a trial: SHA-256 (hex) of its parameters (seed included; label and
    replicate not), ``ladar_core.__version__`` and the hash of the package sources."""
    text = f"{_digest(trial)}:{__version__}:{_source_hash()}"
    return hashlib.sha256(text.encode()).hexdigest()


def _cache_path(cache_dir, key: str) -> Path | None:
    return None if cache_dir is None else Path(cache_dir) / f"{key}.pkl"


def _load(path: Path | None) -> pd.DataFrame | None:
    if path is None or not path.is_file():
        return None
    try:
        return pd.read_pickle(path)
    except Exception:  # a file from another pandas version, or damaged: compute it again
        return None


def _store(path: Path, frame: pd.DataFrame) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.stem}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as handle:
            frame.to_pickle(handle)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
