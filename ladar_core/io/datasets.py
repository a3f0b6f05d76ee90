"""Where the real laser logs live, and getting them.

The logs are never part of the repository. A data directory is resolved in this order:

1. the directory named by the environment variable ``LADAR_DATA``;
2. ``../shared/data`` beside the project (seen from the repository root, or from the current
   directory), when it exists;
3. a per-user cache (``~/.cache/ladar`` on Linux, via :func:`pooch.os_cache`).

Files are named relative to the data directory (``radish/intel.clf.bz2``) and listed in
:data:`REGISTRY` with their SHA-256. :func:`fetch` returns a verified local path; a file that
is missing is downloaded from its public home (the SLAM benchmarking pages of the University of
Freiburg's AIS lab) into the cache when the network allows, and otherwise a
:class:`DataNotFoundError` says where it was looked for and how to provide it.
"""

from __future__ import annotations

import bz2
import dataclasses
import hashlib
import os
import shutil
from pathlib import Path

__all__ = [
    "ENV_VAR",
    "REGISTRY",
    "DataFile",
    "DataIntegrityError",
    "DataNotFoundError",
    "data_dir",
    "fetch",
    "find",
    "search_dirs",
]

ENV_VAR = "LADAR_DATA"
REMOTE_BASE = "http://ais.informatik.uni-freiburg.de/slamevaluation/datasets/"
_CHUNK = 1 << 20


@dataclasses.dataclass(frozen=True)
class DataFile:
    """One registered file.

    Attributes
    ----------
    name : str
        Path relative to the data directory.
    sha256 : str
        Hash of the file as stored.
    remote : str or None
        File name at :data:`REMOTE_BASE`; an uncompressed ``.clf`` that is compressed on arrival
        when ``name`` ends in ``.bz2``.
    content_sha256 : str
        Hash of the content after decompression (equals ``sha256`` for uncompressed files); a
        local copy compressed differently is accepted when its content matches.
    description : str
    """

    name: str
    sha256: str
    remote: str | None
    content_sha256: str
    description: str


REGISTRY: dict[str, DataFile] = {
    f.name: f
    for f in (
        DataFile(
            "radish/intel.clf.bz2",
            "d9ce4addefc9405d5e78fd883d2214766552537d262009f8e6f0137885f9f72a",
            "intel.clf",
            "8db0ad6231b48bad4118e6a2dc78e83213b2c306be3b4ed80a90969891abfe7b",
            "Intel Research Lab (Seattle) CARMEN log: 13631 FLASER scans, 44.9 min",
        ),
        DataFile(
            "radish/intel.relations",
            "330378f153eeae652d6756c1746f335801f66c3e097d90611548e6c4f593c359",
            "intel.relations",
            "330378f153eeae652d6756c1746f335801f66c3e097d90611548e6c4f593c359",
            "Kümmerle et al. (2009) reference relations for the Intel log",
        ),
        DataFile(
            "radish/aces.clf.bz2",
            "b663e2976ed0621c2bec0cc20c4e7cc117b88db5bac6f921d3fbaa9685d2232a",
            "aces.clf",
            "1b6a069ebbfe261f2bae8bfe1ee91426932d2b964e8c2c0927b15663a4297390",
            "ACES building (UT Austin) CARMEN log: 7374 FLASER scans, 22.8 min",
        ),
        DataFile(
            "radish/aces.relations",
            "11a15800a751b6f9413078a021d49c7cda85a768c2a465433b4fae7ef57b03d5",
            "aces.relations",
            "11a15800a751b6f9413078a021d49c7cda85a768c2a465433b4fae7ef57b03d5",
            "Kümmerle et al. (2009) reference relations for the ACES log",
        ),
    )
}


class DataNotFoundError(FileNotFoundError):
    """A registered data file is not on this machine and could not be downloaded."""


class DataIntegrityError(ValueError):
    """A data file is present but its content is not what the registry says."""


def _project_root() -> Path:
    return Path(__file__).resolve().parent.parent.parent


def _cache_dir() -> Path:
    import pooch

    return Path(pooch.os_cache("ladar"))


def search_dirs() -> list[Path]:
    """The candidate data directories, in the order they are tried."""
    dirs = []
    env = os.environ.get(ENV_VAR)
    if env:
        dirs.append(Path(env).expanduser())
    for base in (_project_root(), Path.cwd()):
        shared = (base.parent / "shared" / "data").resolve()
        if shared not in dirs:
            dirs.append(shared)
    dirs.append(_cache_dir())
    return dirs


def data_dir() -> Path:
    """The data directory in use: ``LADAR_DATA`` if set, else ``../shared/data`` if it exists,
    else the user cache."""
    env = os.environ.get(ENV_VAR)
    if env:
        return Path(env).expanduser()
    for candidate in search_dirs()[:-1]:
        if candidate.is_dir():
            return candidate
    return _cache_dir()


def _entry(name: str) -> DataFile:
    try:
        return REGISTRY[name]
    except KeyError:
        raise KeyError(f"unknown data file {name!r}; registered: {', '.join(REGISTRY)}") from None


def _sha256(path: Path, *, decompress: bool = False) -> str:
    digest = hashlib.sha256()
    opener = bz2.open if decompress else open
    with opener(path, "rb") as handle:
        while chunk := handle.read(_CHUNK):
            digest.update(chunk)
    return digest.hexdigest()


def _verify(path: Path, entry: DataFile) -> Path:
    if _sha256(path) == entry.sha256:
        return path
    if entry.name.endswith(".bz2"):
        try:
            if _sha256(path, decompress=True) == entry.content_sha256:
                return path
        except (OSError, EOFError):
            pass
    raise DataIntegrityError(
        f"{path}: content does not match the registered SHA-256 of {entry.name} "
        "(a truncated or altered copy?); remove it to download it again"
    )


def find(name: str) -> Path | None:
    """The first existing copy of a registered file among :func:`search_dirs`, unverified."""
    _entry(name)
    for directory in search_dirs():
        candidate = directory / name
        if candidate.is_file():
            return candidate
    return None


def fetch(name: str, *, download: bool = True) -> Path:
    """A verified local path to a registered data file.

    Parameters
    ----------
    name : str
        Registered name, such as ``"radish/intel.clf.bz2"``.
    download : bool
        Download a missing file from its public home into the user cache.

    Returns
    -------
    pathlib.Path

    Raises
    ------
    DataNotFoundError
        When the file is in none of the data directories and cannot be downloaded.
    DataIntegrityError
        When a local copy's content does not match the registry.
    """
    entry = _entry(name)
    local = find(name)
    if local is not None:
        return _verify(local, entry)
    problem = "downloading is switched off"
    if download and entry.remote:
        try:
            return _download(entry)
        except Exception as exc:  # any network or HTTP failure: report it, do not crash
            problem = f"downloading {REMOTE_BASE + entry.remote} failed: {exc}"
    looked = ", ".join(str(d) for d in search_dirs())
    raise DataNotFoundError(
        f"{name} not found (looked in {looked}) and {problem}. Set {ENV_VAR} to a directory "
        f"that holds {name}, or connect to the network to download it."
    )


def _download(entry: DataFile) -> Path:
    import pooch

    target = _cache_dir() / entry.name
    target.parent.mkdir(parents=True, exist_ok=True)
    raw = pooch.retrieve(
        REMOTE_BASE + entry.remote,
        known_hash=f"sha256:{entry.content_sha256}",
        fname=entry.remote,
        path=target.parent / "downloads",
        progressbar=False,
    )
    if entry.name.endswith(".bz2"):
        partial = target.with_suffix(".partial")
        with open(raw, "rb") as src, bz2.open(partial, "wb") as dst:
            shutil.copyfileobj(src, dst, _CHUNK)
        partial.replace(target)
    else:
        shutil.copyfile(raw, target)
    return _verify(target, entry)
